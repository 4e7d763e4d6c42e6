"""Every result type shares one shape (proppack.Result): frozen, to_dict, rows, to_frame, a repr with units."""

import dataclasses

import numpy as np
import pytest

import proppack


def tiny_pack():
    return proppack.simulate(width=3.0, height=3.0, length=3.0, diameter=0.6, seed=1)


def results():
    """(name, result) of every result type that runs in a second or two without optional dependencies."""
    pack = tiny_pack()
    flow = proppack.permeability(proppack.lattice("sc"), resolution=6, progress=False)
    return [
        ("Report", proppack.analyze(pack)),
        ("CheckReport", pack.inspect()),
        ("SizeClasses", proppack.size_classes(grade="20/40")),
        ("FlowResult", flow),
    ]


@pytest.fixture(scope="module")
def every_result():
    return results()


def test_every_result_type_is_a_result(every_result):
    for name, result in every_result:
        assert isinstance(result, proppack.Result), name
        assert type(result).__name__ == name


def test_to_dict_is_a_plain_copy(every_result):
    for name, result in every_result:
        plain = result.to_dict()
        assert type(plain) is dict, name
        plain.clear()
        assert result.to_dict(), f"{name}.to_dict() must return a copy"


def test_rows_are_flat_scalars(every_result):
    for name, result in every_result:
        rows = result.rows
        assert rows and all(type(row) is dict for row in rows), name
        for row in rows:
            for key, value in row.items():
                assert not isinstance(value, (dict, list, np.ndarray)), (name, key)


def test_nested_sections_flatten_to_dotted_names(every_result):
    report = dict(every_result)["Report"]
    row = report.rows[0]
    assert row["porosity.bulk"] == report.porosity.bulk
    assert "count" in row


def test_tabular_results_have_a_row_per_entry(every_result):
    classes = dict(every_result)["SizeClasses"]
    assert len(classes.rows) == len(classes.diameters) > 1
    assert [row["diameter"] for row in classes.rows] == list(classes.diameters)


def test_to_frame_holds_the_rows(every_result):
    pandas = pytest.importorskip("pandas")
    for name, result in every_result:
        frame = result.to_frame()
        assert isinstance(frame, pandas.DataFrame), name
        assert len(frame) == len(result.rows), name
    classes = dict(every_result)["SizeClasses"]
    assert list(classes.to_frame().columns) == ["diameter", "number_fraction", "mass_fraction"]


def test_results_are_frozen(every_result):
    for name, result in every_result:
        with pytest.raises((AttributeError, dataclasses.FrozenInstanceError)):
            result.converged = False
        assert not hasattr(result, "__dict__") or dataclasses.is_dataclass(result), name


def test_repr_names_the_type_and_the_units(every_result):
    for name, result in every_result:
        assert repr(result).startswith(f"{name}("), name
    shown = dict(every_result)
    assert " D, k w=" in repr(shown["Report"]) and "kozeny_carman=(k=" in repr(shown["Report"])
    assert "mm" in repr(shown["Report"]) and "mm^2" in repr(shown["FlowResult"])
    assert "max_overlap=" in repr(shown["CheckReport"]) and " d" in repr(shown["CheckReport"])


def test_an_unconverged_flow_says_so_in_capitals():
    result = proppack.permeability(proppack.lattice("sc"), resolution=6, max_steps=10, progress=False)
    assert not result.converged
    assert "NO PERMEABILITY" in repr(result)
    assert result.rows[0]["converged"] is False


def test_a_study_is_a_result():
    study = proppack.sweep(width=[3.0], height=3.0, length=3.0, diameter=0.6, seeds=2, workers=1)
    assert isinstance(study, proppack.Result)
    assert study.to_dict()["seed"] == [0, 1]
    assert len(study.rows) == 2 and repr(study).startswith("Study(rows=2/2")
    with pytest.raises(AttributeError):
        study.rows = []
    pandas = pytest.importorskip("pandas")
    assert isinstance(study.to_frame(), pandas.DataFrame) and study.to_frame().index.name == "task"


def test_the_compaction_results_are_results_too():
    # Their instances need LAMMPS (tests/python/test_dem.py runs them); the shape is the class's.
    for kind in (proppack.CompactionResult, proppack.ConductivityCurve):
        assert issubclass(kind, proppack.Result) and dataclasses.is_dataclass(kind)
        assert kind.__dataclass_params__.frozen
