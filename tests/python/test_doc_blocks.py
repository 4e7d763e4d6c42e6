"""Every Python and shell code block of README.md and docs/*.md runs as written.

Each fenced ``python`` block runs on its own (a fresh namespace: a block
that uses a name it does not define fails), in a temporary directory, so
that files it writes land there. The ``sh`` blocks of a document run in
order, line by line, in one temporary directory (as a reader follows
them): ``proppack ...``, ``cargo run --release --bin proppack -- ...`` and
``python -m proppack ...`` through the installed package's command; the
install and test commands, which scripts/test.sh itself runs to get here,
are listed in :data:`SETUP_COMMANDS`, and any other command fails.

A comment line just above a block can say what it needs:
``<!-- test: needs pyvista, lammps -->`` skips it where one of those
modules is missing, ``<!-- test: given pack.vtp -->`` first writes a small
pack (a 3 x 4 x 7 d box, long enough for a bulk window along z) to each file named, for a block that reads a pack
the reader made before, and ``<!-- test: skip: REASON -->`` never runs it
(for a block that needs a cluster).
"""

import importlib.util
import os
import pathlib
import re
import shlex
import shutil
import subprocess
import sys
import textwrap

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
DOCUMENTS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
FENCE = re.compile(r"^(?P<indent> *)```(?P<lang>\w*)\s*$")
MARKER = re.compile(r"^\s*<!-- test: (?P<what>.*?) -->\s*$")


def python_blocks(path):
    """(line number, code, marker or None) of each ``python`` block of ``path``."""
    return code_blocks(path, "python")


def code_blocks(path, lang):
    """(line number, code, marker or None) of each ``lang`` block of ``path``."""
    lines = path.read_text(encoding="utf-8").splitlines()
    blocks = []
    i = 0
    while i < len(lines):
        fence = FENCE.match(lines[i])
        if not fence:
            i += 1
            continue
        start, indent = i, fence["indent"]
        i += 1
        while i < len(lines) and lines[i].strip() != "```":
            i += 1
        if fence["lang"] == lang:
            above = next((line for line in reversed(lines[:start]) if line.strip()), "")
            marker = MARKER.match(above)
            code = textwrap.dedent("\n".join(line[len(indent) :] if line.startswith(indent) else line for line in lines[start + 1 : i]))
            blocks.append((start + 1, code, marker["what"] if marker else None))
        i += 1
    return blocks


BLOCKS = [(path, line, code, what) for path in DOCUMENTS for line, code, what in python_blocks(path)]


def test_the_documents_have_python_blocks():
    names = {path.name for path, *_ in BLOCKS}
    assert {"README.md", "flow.md", "lattices.md"} <= names, names


@pytest.mark.parametrize(
    "path, line, code, what", BLOCKS, ids=[f"{path.name}:{line}" for path, line, _, _ in BLOCKS]
)
def test_block_runs(path, line, code, what, tmp_path, monkeypatch):
    if what is not None:
        if what.startswith("skip:"):
            pytest.skip(what[len("skip:") :].strip())
        assert what.startswith("needs "), f"{path.name}:{line}: unknown marker {what!r}"
        for module in (name.strip() for name in what[len("needs ") :].split(",")):
            if importlib.util.find_spec(module) is None:
                pytest.skip(f"needs {module}")
    monkeypatch.chdir(tmp_path)
    exec(compile(code, f"{path.name}:{line}", "exec"), {"__name__": "__doc_block__"})


def test_the_reader_finds_indented_blocks_and_markers(tmp_path):
    doc = tmp_path / "doc.md"
    doc.write_text(
        "text\n\n```python\nx = 1\n```\n\n- item\n\n  <!-- test: needs numpy -->\n  ```python\n  y = 2\n  ```\n"
        "\n```sh\nls\n```\n",
        encoding="utf-8",
    )
    assert python_blocks(doc) == [(3, "x = 1", None), (10, "y = 2", "needs numpy")]


# -- shell blocks ----------------------------------------------------------------

#: Lines of the documents' shell blocks that install the package or run the
#: tests: what scripts/test.sh does before this suite runs (it builds the
#: wheel with maturin and pip-installs it with its extras), so they are not
#: run again here. A new install line fails until it is listed.
SETUP_COMMANDS = {
    "./scripts/test.sh",
    'pip install ".[plot]"',
    'pip install ".[dem,plot]"',
    "pip install maturin && maturin build --release -o dist && pip install dist/proppack-*.whl",
    "pip install '.[study]'",
}

#: The small pack a ``given`` marker writes: 3 x 4 x 7 d of d = 0.6 mm.
GIVEN_PACK = ["simulate", "--width", "1.8", "--height", "2.4", "--length", "4.2", "--diameter", "0.6", "--seed", "1"]


def proppack_command():
    """The ``proppack`` console command of the package under test (beside its interpreter)."""
    command = pathlib.Path(sys.executable).with_name("proppack.exe" if os.name == "nt" else "proppack")
    found = str(command) if command.exists() else shutil.which("proppack")
    assert found, "the package's `proppack` command is not installed beside the interpreter"
    return found


def shell_lines(code):
    """The commands of a shell block: continuation lines joined, comments dropped."""
    commands, pending = [], ""
    for line in code.splitlines():
        pending += line
        if pending.rstrip().endswith("\\"):
            pending = pending.rstrip()[:-1] + " "
            continue
        words = shlex.split(pending, comments=True)
        text = re.sub(r"\s+", " ", pending.split("  #")[0]).strip()
        if words:
            commands.append((text, words))
        pending = ""
    return commands


def argv_of(text, words):
    """The argv that runs a documented command here, or None for a setup command."""
    if text in SETUP_COMMANDS:
        return None
    if words[0] == "proppack":
        return [proppack_command(), *words[1:]]
    if words[:4] == ["cargo", "run", "--release", "--bin"] and words[4] == "proppack":
        rest = words[5:]
        return [proppack_command(), *(rest[1:] if rest[:1] == ["--"] else rest)]
    if words[:3] == ["python", "-m", "proppack"]:
        return [sys.executable, "-m", "proppack", *words[3:]]
    raise AssertionError(f"unknown command in a shell block: {text!r} (run it here, or list it in SETUP_COMMANDS)")


SHELL_DOCUMENTS = [path for path in DOCUMENTS if code_blocks(path, "sh")]


def test_the_documents_have_shell_blocks():
    assert {"README.md", "flow.md", "lattices.md"} <= {path.name for path in SHELL_DOCUMENTS}


@pytest.mark.parametrize("path", SHELL_DOCUMENTS, ids=[path.name for path in SHELL_DOCUMENTS])
def test_shell_blocks_run(path, tmp_path):
    env = dict(os.environ, PROPPACK_PYTHON=sys.executable)
    ran = 0
    for line, code, what in code_blocks(path, "sh"):
        if what is not None and what.startswith("skip:"):
            continue
        if what is not None and what.startswith("needs "):
            missing = [m.strip() for m in what[len("needs ") :].split(",") if importlib.util.find_spec(m.strip()) is None]
            if missing:
                continue
        elif what is not None:
            assert what.startswith("given "), f"{path.name}:{line}: unknown marker {what!r}"
            for name in what[len("given ") :].split():
                subprocess.run([proppack_command(), *GIVEN_PACK, "--out", name], cwd=tmp_path, env=env, check=True,
                               capture_output=True)
        for text, words in shell_lines(code):
            argv = argv_of(text, words)
            if argv is None:
                continue
            done = subprocess.run(argv, cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600)
            assert done.returncode == 0, f"{path.name}:{line}: {text}\n{done.stderr[-2000:]}"
            ran += 1
    assert ran > 0, f"no command of {path.name} ran"


def test_shell_lines_join_continuations_and_drop_comments():
    code = "proppack a --x 1 \\\n    --y 2   # note\n\n# only a comment\npip install '.[study]'   # extras\n"
    assert shell_lines(code) == [
        ("proppack a --x 1 --y 2", ["proppack", "a", "--x", "1", "--y", "2"]),
        ("pip install '.[study]'", ["pip", "install", ".[study]"]),
    ]
    assert argv_of("pip install '.[study]'", ["pip", "install", ".[study]"]) is None
    with pytest.raises(AssertionError, match="unknown command"):
        argv_of("rm -rf x", ["rm", "-rf", "x"])
