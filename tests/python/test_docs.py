"""The examples in the docstrings run and give what they show."""

import doctest
import importlib

import pytest

import proppack
from proppack import _analysis, _flow, _io, _lattice, _materials, _packing, _records, _results, _simulate, _sizes
from proppack._sweep import driver as _sweep_driver
from proppack._sweep import statistics as _sweep_statistics
from proppack._sweep import study as _sweep_study
from proppack.dem import _compact, _curve

MODULES = [
    proppack,
    _simulate,
    _packing,
    _sizes,
    _io,
    _analysis,
    _lattice,
    _materials,
    _records,
    _results,
    _flow,
    _compact,
    _curve,
    _sweep_driver,
    _sweep_study,
    _sweep_statistics,
]

#: What the examples of a docstring need beyond numpy, by the docstring's
#: name (a module, class or function; its members need it too). Where one is
#: missing, those examples are left out and the others still run.
NEEDS = {
    "proppack._analysis.plot_profiles": ("matplotlib",),
    "proppack.dem._compact": ("lammps",),
    "proppack.dem._curve": ("lammps",),
    "proppack.dem._curve.ConductivityCurve.plot": ("matplotlib",),
    "proppack._sweep.statistics": ("scipy",),
    "proppack._sweep.study.Study.to_frame": ("pandas",),
    "proppack._results.Result": ("pandas",),
    "proppack._sweep.study.Study.summary_rows": ("scipy",),
    "proppack._sweep.study.Study.summary": ("pandas", "scipy"),
    "proppack._sweep.study.Study.seeds_needed": ("pandas", "scipy"),
    "proppack._sweep.study.Study.plot": ("matplotlib", "scipy"),
}

_available = {}


def available(name):
    """Whether the optional dependency ``name`` can be used (LAMMPS: loads, with GRANULAR)."""
    if name not in _available:
        try:
            if name == "lammps":
                from proppack.dem._engine import require_lammps

                require_lammps()
            else:
                importlib.import_module(name)
        except ImportError:
            _available[name] = False
        else:
            _available[name] = True
    return _available[name]


def missing_for(test_name):
    return sorted(
        {
            need
            for prefix, needs in NEEDS.items()
            if test_name == prefix or test_name.startswith(prefix + ".")
            for need in needs
            if not available(need)
        }
    )


@pytest.mark.parametrize("module", MODULES, ids=lambda m: m.__name__)
def test_docstring_examples(module):
    # doctest.testmod, but leaving out the docstrings whose dependencies are missing.
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS)
    left_out = []
    for test in sorted(doctest.DocTestFinder().find(module), key=lambda t: t.name):
        if not test.examples:
            continue
        missing = missing_for(test.name)
        if missing:
            left_out.append(f"{test.name} (needs {', '.join(missing)})")
            continue
        runner.run(test)
    result = runner.summarize(verbose=False)
    if result.attempted == 0 and left_out:
        pytest.skip("every example needs what is not installed: " + "; ".join(left_out))
    assert result.attempted > 0
    assert result.failed == 0


def public_callables():
    """(name, callable) of every public function and public method of a public class of ``proppack`` and
    ``proppack.dem``, each once (methods under the class that defines them)."""
    import inspect

    import proppack.dem

    found = {}
    for module in (proppack, proppack.dem):
        for name in module.__all__:
            obj = getattr(module, name)
            if inspect.isfunction(obj):
                found[f"{module.__name__}.{name}"] = obj
            elif inspect.isclass(obj) and not issubclass(obj, (BaseException, tuple)):
                for member in dir(obj):
                    if member.startswith("_"):
                        continue
                    static = inspect.getattr_static(obj, member)
                    function = getattr(static, "__func__", static)
                    if inspect.isfunction(function) and function.__module__.startswith("proppack"):
                        found.setdefault(function.__qualname__, function)
    return sorted(found.items())


def test_every_public_callable_documents_its_parameters_returns_raises_and_examples():
    import inspect

    missing = []
    for name, function in public_callables():
        doc = function.__doc__ or ""
        signature = inspect.signature(function)
        parameters = [p for p in signature.parameters if p not in ("self", "cls")]
        returns_none = signature.return_annotation in (None, "None")
        needs = ["Examples"]
        if parameters:
            needs.append("Parameters")
        if not returns_none:
            needs.append("Returns|Yields")
        if "." not in function.__qualname__:  # module-level functions say what they raise
            needs.append("Raises")
        for section in needs:
            if not any(f"{s}\n" in doc for s in section.split("|")):
                missing.append(f"{name}: {section}")
    assert not missing, "docstring sections missing:\n" + "\n".join(missing)

