"""Compaction by LAMMPS, against Hertz's closed form (Johnson, *Contact Mechanics*, 1985, ch. 4).

A column of equal spheres between two faces carries the face force through
every contact, so the width it loses is two sphere-face approaches plus
(n - 1) sphere-sphere approaches, each ``delta = (3 F / (4 E* sqrt(R)))^(2/3)``
with ``R = d/2`` on a face and ``d/4`` between spheres; the rock's share of a
sphere-face approach is its compliance's share of ``1 / E*``. Each run takes
a fraction of a second.
"""

import math
import os
import pickle
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import proppack
from proppack import _proppack
from proppack.dem import Equilibrium, HERTZ_VALID_OVERLAP, _model

lammps = pytest.importorskip("lammps", reason='the dem extra: pip install "proppack[dem]"')

D = 0.6  # mm
CERAMIC = proppack.MATERIALS["lightweight_ceramic"]


def column(n, periodic=""):
    """n spheres of diameter D in a row along x, touching, in a box one grain across."""
    centers = [[D / 2 + i * D, D / 2, D / 2] for i in range(n)]
    height = 2 * D if periodic else D
    return proppack.Packing.from_arrays(centers, [D / 2] * n, (n * D, height, D), periodic=periodic)


def approach(force, e_star, r_eff):
    return (3 * force / (4 * e_star * math.sqrt(r_eff))) ** (2 / 3)


def compliance(m):
    return (1 - m.poisson_ratio**2) / m.youngs_modulus


@pytest.mark.parametrize("rock", ["sandstone", "shale"])
@pytest.mark.parametrize("psi", [2000.0, 8000.0])
def test_a_column_loses_the_hertz_approaches_and_sinks_by_the_rocks_share(psi, rock):
    n = 4
    face = proppack.MATERIALS[rock]
    result = proppack.compact(column(n), psi, proppant=CERAMIC, rock=face)
    assert result.converged
    assert abs(result.stress / psi - 1) <= 5e-3
    # The closed form at the stress the faces carry, in metres.
    force = _proppack.stress_to_si(result.stress, "psi") * (D * 1e-3) ** 2
    e_gg = 1 / (2 * compliance(CERAMIC))
    e_gr = 1 / (compliance(CERAMIC) + compliance(face))
    face_approach = approach(force, e_gr, D * 1e-3 / 2)
    expected_loss = 2 * face_approach + (n - 1) * approach(force, e_gg, D * 1e-3 / 4)
    loss = (n * D - result.width) * 1e-3
    assert loss == pytest.approx(expected_loss, rel=5e-3)
    share = compliance(face) / (compliance(CERAMIC) + compliance(face))
    for depth in result.embedment:
        assert depth * 1e-3 == pytest.approx(share * face_approach, rel=1e-2)
    # Every contact carries the face force.
    np.testing.assert_allclose(result.contacts["normal"], force, rtol=5e-3)
    assert result.contacts["pairs"].tolist() == [[0, 1], [1, 2], [2, 3]]
    assert result.strain == pytest.approx(1 - result.width / (n * D))


def test_a_block_carries_the_face_stress_through_its_contacts():
    # A frictionless simple-cubic block, 3 grains along x and 2 x 2 across:
    # the contacts between two layers carry the whole face force.
    pack = proppack.lattice("sc", box=(3 * D, 2 * D, 2 * D), diameter=D)
    grain = proppack.Material(CERAMIC.youngs_modulus, CERAMIC.poisson_ratio, 0.0, CERAMIC.density)
    rock = proppack.Material(15e9, 0.25, 0.0, 2120.0)
    result = proppack.compact(pack, 5000, proppant=grain, rock=rock)
    assert result.converged
    pairs = result.contacts["pairs"]
    x = result.pack.centers[:, 0]
    across = (x[pairs].min(axis=1) < D) & (x[pairs].max(axis=1) > D)  # layer 0 to layer 1
    assert np.count_nonzero(across) == 4
    stress = result.contacts["normal"][across].sum() / (2 * D * 1e-3) ** 2
    assert _proppack.stress_from_si(stress, "psi") == pytest.approx(result.stress, rel=5e-3)


def test_the_state_at_rest_does_not_depend_on_the_damping():
    pack = column(3)
    one = proppack.compact(pack, 4000, proppant=CERAMIC, rock="sandstone")
    four = proppack.compact(pack, 4000, proppant=CERAMIC, rock="sandstone", equilibrium=Equilibrium(damping=4.0))
    # Both at rest within the stress tolerance, at slightly different
    # stresses: the losses agree once scaled by Hertz's F^(2/3).
    assert four.steps != one.steps
    loss_one, loss_four = 3 * D - one.width, 3 * D - four.width
    assert loss_four == pytest.approx(loss_one * (four.stress / one.stress) ** (2 / 3), rel=2e-3)


def test_the_compacted_pack_says_so_and_keeps_its_unit_and_periodicity():
    pack = column(3, periodic="y")
    result = proppack.compact(pack, 3000, proppant="lightweight_ceramic", rock="sandstone")
    compacted = result.pack
    assert compacted.periodic == "y" and compacted.unit == "mm"
    assert compacted.box[0] == pytest.approx(result.width) and compacted.box[1:] == pack.box[1:]
    assert compacted.compaction["target"] == 3000.0 and compacted.compaction["stress_unit"] == "psi"
    assert compacted.compaction["rock"] == proppack.MATERIALS["sandstone"].to_dict()
    assert "compacted at" in repr(compacted)
    assert pickle.loads(pickle.dumps(compacted)).compaction == compacted.compaction
    assert pack.compaction is None
    assert result.to_dict()["contacts"] == 2
    assert "psi" in repr(result) and "mm" in repr(result)


def test_a_stress_beyond_hertz_validity_is_flagged():
    result = proppack.compact(column(2), 100.0, proppant=CERAMIC, rock="sandstone", stress_unit="MPa")
    assert result.max_overlap > HERTZ_VALID_OVERLAP
    assert not result.hertz_valid
    assert "BEYOND HERTZ VALIDITY" in repr(result)
    low = proppack.compact(column(2), 1000.0, proppant=CERAMIC, rock="sandstone")
    assert low.hertz_valid and "HERTZ" not in repr(low)


@pytest.mark.parametrize(
    "kwargs, error, message",
    [
        (dict(stress=0.0), proppack.InvalidInputError, "stress 0 is invalid: must be greater than 0"),
        (dict(stress=-5.0), proppack.InvalidInputError, "stress -5 is invalid"),
        (dict(stress=1.0, stress_unit="bar"), proppack.InvalidInputError, "must be one of psi, Pa, kPa, MPa"),
        (dict(stress=1.0, rock="granite"), proppack.InvalidInputError, "rock 'granite' is invalid"),
        (dict(stress=1.0, rock=3.0), TypeError, "rock must be a proppack.Material"),
    ],
)
def test_bad_input_is_refused_before_lammps_starts(kwargs, error, message):
    args = dict(proppant=CERAMIC, rock="sandstone")
    args.update(kwargs)
    stress = args.pop("stress")
    with pytest.raises(error, match=message):
        proppack.compact(column(2), stress, **args)


def test_a_pack_without_faces_along_x_is_refused():
    cell = proppack.lattice("sc", diameter=D, cells=(2, 2, 2))
    assert "x" in cell.periodic
    with pytest.raises(proppack.InvalidInputError, match="has none along x"):
        proppack.compact(cell, 1000, proppant=CERAMIC, rock="sandstone")


def test_progress_reports_the_stress_and_an_exception_stops_the_run():
    seen = []
    proppack.compact(column(3), 2000, proppant=CERAMIC, rock="sandstone", progress=lambda s, t: seen.append((s, t)))
    assert seen and all(t == 2000.0 for _, t in seen)
    assert abs(seen[-1][0] / 2000 - 1) <= 5e-3

    def stop(stress, target):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        proppack.compact(column(3), 2000, proppant=CERAMIC, rock="sandstone", progress=stop)


def test_ctrl_c_stops_a_long_compaction_quickly():
    pack = proppack.simulate(4.0, 4.0, 4.0, 0.6, seed=1)
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    started = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            proppack.compact(pack, 8000, proppant=CERAMIC, rock="sandstone", equilibrium=Equilibrium(hold=10**6))
    finally:
        timer.cancel()
    assert time.monotonic() - started < 5.0


def test_without_the_extra_compact_names_the_install_command():
    # A fresh interpreter in which `import lammps` fails.
    code = (
        "import sys; sys.modules['lammps'] = None\n"
        "import proppack\n"
        "pack = proppack.Packing.from_arrays([[0.3, 0.3, 0.3]], [0.3], (0.6, 0.6, 0.6))\n"
        "try:\n"
        "    proppack.compact(pack, 1000, proppant='quartz_sand', rock='sandstone')\n"
        "except ImportError as e:\n"
        "    print(e)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert 'pip install "proppack[dem]"' in out.stdout, out.stdout + out.stderr


def test_a_conductivity_curve_loads_in_stages_and_falls_with_stress(tmp_path):
    pack = proppack.simulate(3.0, 3.0, 3.0, 0.6, seed=1)
    curve = proppack.conductivity_curve(
        pack, [2000, 8000], proppant=CERAMIC, rock="sandstone", flow=dict(resolution=6, margin=1.0)
    )
    table = curve.to_dict()
    assert list(table) == list(proppack.dem._curve.COLUMNS)
    assert all(table["converged"])
    # Each stage starts from the one before: the pack only gets narrower.
    assert table["width"][0] < 3.0 and table["width"][1] < table["width"][0]
    assert table["strain"][1] > table["strain"][0] > 0
    assert table["conductivity_md_ft"][1] < table["conductivity_md_ft"][0]
    for (compaction, flow), stress in zip(curve.stages, [2000, 8000]):
        assert abs(compaction.stress / stress - 1) <= 5e-3
        # The conductivity is k times the compacted width.
        assert flow.width == pytest.approx(compaction.width)
    assert "psi" in repr(curve) and "mD.ft" in repr(curve)
    pandas = pytest.importorskip("pandas")
    frame = curve.to_frame()
    assert isinstance(frame, pandas.DataFrame) and list(frame.columns) == list(table)
    pytest.importorskip("matplotlib")
    figure = curve.plot(reference={2000: 1e4, 8000: 4e3}, path=str(tmp_path / "curve.png"))
    assert (tmp_path / "curve.png").stat().st_size > 0
    assert figure.axes[0].get_yscale() == "log"


def test_the_command_line_compacts_a_file_and_writes_the_curve(tmp_path):
    src = tmp_path / "pack.csv"
    column(3).write(str(src))
    base = [sys.executable, "-m", "proppack"]
    run = subprocess.run(
        base + ["compact", str(src), "--stress", "3000", "--proppant", "lightweight_ceramic", "--rock", "sandstone",
                "-o", str(tmp_path / "compacted.vtp"), "--json"],
        capture_output=True, text=True, timeout=120,
    )
    assert run.returncode == 0, run.stderr
    summary = __import__("json").loads(run.stdout)
    assert summary["converged"] and summary["unit"] == "mm" and summary["stress_unit"] == "psi"
    back = proppack.read(str(tmp_path / "compacted.vtp"))
    assert back.box[0] == pytest.approx(summary["width"])
    bad = subprocess.run(
        base + ["compact", str(src), "--stress", "-3", "--proppant", "lightweight_ceramic", "--rock", "sandstone"],
        capture_output=True, text=True, timeout=120,
    )
    assert bad.returncode == 2 and "stress -3 is invalid" in bad.stderr
    table = tmp_path / "curve.csv"
    pack = proppack.simulate(3.0, 3.0, 3.0, 0.6, seed=1)
    pack.write(str(tmp_path / "random.csv"))
    run = subprocess.run(
        base + ["conductivity", str(tmp_path / "random.csv"), "--stresses", "2000,6000", "--proppant",
                "lightweight_ceramic", "--rock", "sandstone", "--resolution", "6", "-o", str(table)],
        capture_output=True, text=True, timeout=300,
    )
    assert run.returncode == 0, run.stderr
    lines = table.read_text().splitlines()
    assert lines[0] == ",".join(proppack.dem._curve.COLUMNS) and len(lines) == 3


def test_two_mpi_ranks_give_the_same_pack():
    pack = proppack.simulate(3.0, 3.0, 3.0, 0.6, seed=1)
    one = proppack.compact(pack, 4000, proppant=CERAMIC, rock="sandstone")
    two = proppack.compact(pack, 4000, proppant=CERAMIC, rock="sandstone", ranks=2)
    assert two.converged and two.steps == one.steps
    # The same physics; sums over the grains may add in another order.
    assert two.width == pytest.approx(one.width, rel=1e-9)
    np.testing.assert_allclose(two.pack.centers, one.pack.centers, rtol=0, atol=1e-9)
    assert two.contacts["pairs"].tolist() == one.contacts["pairs"].tolist()
    for bad in (0, 1.5, True):
        with pytest.raises(proppack.InvalidInputError, match="ranks"):
            proppack.compact(pack, 4000, proppant=CERAMIC, rock="sandstone", ranks=bad)
