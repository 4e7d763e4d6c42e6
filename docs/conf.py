"""Sphinx configuration of the proppack site.

Build (warnings are errors), from the repository root:

    sphinx-build -W --keep-going -b html docs target/docs-site

``scripts/test.sh`` does that in ``.venv`` (the wheel with its extras and
``docs/requirements.txt``) and copies the Rust API docs (``cargo doc``,
``target/doc``) to ``target/docs-site/rust/``, where the index links to
them.

The user guide is the Markdown of the repository: README.md's sections
included with MyST ``{include}`` (docs/guide/), docs/flow.md and
docs/lattices.md as they are. The API reference is autodoc + numpydoc of
every name in ``proppack.__all__`` (and ``proppack.dem.__all__``); a name
missing from docs/api/ fails the build. The gallery (sphinx-gallery,
docs/examples/plot_*.py) and the tutorial notebook (myst-nb) run at build
time.

The package is imported as installed (the wheel in .venv, or the editable
install of .venv-dev): this file puts nothing on ``sys.path``.
"""

import inspect
import pathlib
import re
import sys
import types

import proppack
import proppack.dem
from sphinx.errors import PycodeError
from sphinx.pycode import ModuleAnalyzer
from sphinx.util import logging

DOCS = pathlib.Path(__file__).resolve().parent
ROOT = DOCS.parent
logger = logging.getLogger("proppack.docs")


def _repository():
    """The ``repository`` of the workspace's Cargo.toml (one place for the URL)."""
    text = (ROOT / "Cargo.toml").read_text(encoding="utf-8")
    match = re.search(r'^repository\s*=\s*"([^"]+)"', text, re.MULTILINE)
    return match.group(1).rstrip("/") if match else None


REPOSITORY = _repository()

# -- Project -----------------------------------------------------------------

project = "proppack"
author = "the proppack developers"
copyright = "the proppack developers"
release = proppack.__version__
version = release

# -- Extensions --------------------------------------------------------------

extensions = [
    "myst_nb",  # MyST Markdown (myst-parser) and notebooks
    "numpydoc",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx_gallery.gen_gallery",
]

root_doc = "index"
exclude_patterns = [
    "_build",
    "examples",  # the gallery's sources; sphinx-gallery writes auto_examples/
    "auto_examples/*.ipynb",  # the gallery's notebooks, for download only
]
nitpicky = False

# -- MyST and myst-nb --------------------------------------------------------

myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist"]
myst_heading_anchors = 3
# The tutorial runs on every build (its outputs are not stored); a cell
# that raises fails the build.
nb_execution_mode = "force"
nb_execution_timeout = 600
nb_execution_raise_on_error = True
nb_execution_show_tb = True
nb_execution_in_temp = True  # the files it writes land in a temporary directory
nb_merge_streams = True

# -- autodoc, autosummary, numpydoc ------------------------------------------

# Members inherited from proppack's private bases (the measurements of a
# Packing, a Record's methods) are documented on each class; those of
# Result (its own entry) and of the Python bases are not (a name here
# stops at the members that class itself defines).
autodoc_default_options = {
    "members": True,
    "undoc-members": True,
    "inherited-members": "Result, Mapping, tuple, BaseException, OSError, object",
    "member-order": "bysource",
}
autodoc_typehints = "none"  # numpydoc's Parameters sections give the types
autosummary_generate = False  # the API pages are written by hand (docs/api/)
numpydoc_show_class_members = False  # autodoc lists the members: no second table
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False

# -- sphinx-gallery ----------------------------------------------------------


def _scrape_unpyplot_figures(block, block_vars, gallery_conf):
    """Scrape matplotlib figures made without pyplot (``plot_profiles``, ``ConductivityCurve.plot``).

    proppack's plot functions return a ``matplotlib.figure.Figure`` that
    pyplot does not manage (no window opens), which the stock matplotlib
    scraper does not see. This one saves every such figure bound to a name
    of the example, once (a figure of pyplot has a ``number``, even once
    closed: the matplotlib scraper has it).
    """
    from matplotlib.figure import Figure
    from sphinx_gallery.scrapers import figure_rst

    seen = _SCRAPERS.seen.setdefault(block_vars["src_file"], set())
    paths = []
    for value in list(block_vars["example_globals"].values()):
        if isinstance(value, Figure) and not hasattr(value, "number") and id(value) not in seen:
            seen.add(id(value))
            path = next(block_vars["image_path_iterator"])
            value.savefig(path, dpi=100)
            paths.append(path)
    return figure_rst(paths, gallery_conf["src_dir"])


# sphinx-gallery takes a scraper by its qualified name, which keeps the
# configuration a plain (picklable, cacheable) value: the scraper lives in a
# module of its own, made here.
_SCRAPERS = types.ModuleType("proppack_docs_scrapers")
_SCRAPERS.seen = {}
_SCRAPERS.unpyplot_figures = _scrape_unpyplot_figures
_scrape_unpyplot_figures.__module__ = _SCRAPERS.__name__
sys.modules[_SCRAPERS.__name__] = _SCRAPERS

sphinx_gallery_conf = {
    "examples_dirs": "examples",
    "gallery_dirs": "auto_examples",  # git-ignored
    "filename_pattern": r"/plot_",
    "within_subsection_order": "FileNameSortKey",
    "image_scrapers": ("matplotlib", "proppack_docs_scrapers.unpyplot_figures"),
    "abort_on_example_error": True,
    "write_computation_times": False,  # no sg_execution_times.rst in the sources
    "download_all_examples": False,
    "remove_config_comments": True,
    "show_signature": False,
    "min_reported_time": 1,
}

# -- HTML ----------------------------------------------------------------------

html_theme = "pydata_sphinx_theme"
html_title = f"proppack {release}"
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "icon_links": (
        [{"name": "GitHub", "url": REPOSITORY, "icon": "fa-brands fa-github", "type": "fontawesome"}]
        if REPOSITORY
        else []
    ),
}
html_static_path = []
html_show_sourcelink = False


# -- Hooks -------------------------------------------------------------------

# Relative links of README.md that point outside the site (BENCHMARKS.md,
# DESIGN.md, ...): to the file in the repository. Links into docs/ are made
# relative to the including page by ``:relative-docs: docs/``.
_REPO_LINK = re.compile(r"\]\((?!docs/|[a-z][a-z0-9+.-]*:|#|/)([^)\s]+)\)")


def _link_repository_files(app, relative_path, parent_docname, content):
    if pathlib.PurePath(relative_path).name != "README.md" or not REPOSITORY:
        return
    content[0] = _REPO_LINK.sub(lambda m: f"]({REPOSITORY}/blob/main/{m.group(1)})", content[0])


def _check_api_is_complete(app):
    """Every public name of ``proppack`` and ``proppack.dem`` has its entry in docs/api/."""
    documented = set()
    for page in sorted((DOCS / "api").glob("*.rst")):
        text = page.read_text(encoding="utf-8")
        documented.update(re.findall(r"^\.\. auto(?:function|class|exception|data)::\s+(\S+)", text, re.MULTILINE))
    public = {f"proppack.{name}" for name in proppack.__all__}
    dem = {f"proppack.dem.{name}" for name in proppack.dem.__all__}
    # A name in both is documented once, as proppack.NAME.
    dem = {name for name in dem if f"proppack.{name.rsplit('.', 1)[1]}" not in public}
    for name in sorted((public | dem) - documented):
        logger.warning("docs/api/ does not document %s (it is public)", name)
    for name in sorted(documented - public - dem):
        logger.warning("docs/api/ documents %s, which is not public", name)


def _data_doc_comments(app, what, name, obj, options, lines):
    """The ``#:`` doc comment of a constant, from the module that defines it.

    The public constants (``proppack.GRADES``, ``proppack.FLOW_DEFAULTS``,
    ``proppack.dem.HERTZ_VALID_OVERLAP``, ...) are documented by ``#:``
    comments where they are defined, in private modules; autodoc looks for
    them in the module it is told (``proppack``) and otherwise shows the
    docstring of the value's type (``tuple``, ``str``, ``float``). This
    takes the comment of the defining module, and leaves a type's docstring
    out where there is no comment (``__version__``, from the extension).
    """
    if what != "data":
        return
    attr = name.rpartition(".")[2]
    for module_name in sorted(n for n in sys.modules if n == "proppack" or n.startswith("proppack.")):
        if getattr(sys.modules[module_name], attr, None) is not obj:
            continue
        try:
            comment = ModuleAnalyzer.for_module(module_name).find_attr_docs().get(("", attr))
        except PycodeError:  # an extension module has no source to read
            continue
        if comment:
            lines[:] = list(comment)
            return
    type_doc = inspect.getdoc(type(obj)) or ""
    if [line.strip() for line in lines if line.strip()] == [line.strip() for line in type_doc.splitlines() if line.strip()]:
        lines[:] = []


def setup(app):
    # Before numpydoc (priority 500), which then renders the comment.
    app.connect("autodoc-process-docstring", _data_doc_comments, priority=400)
    app.connect("include-read", _link_repository_files)
    app.connect("builder-inited", _check_api_is_complete)
