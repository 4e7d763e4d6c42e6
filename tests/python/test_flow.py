"""proppack.permeability: the flow solver from Python (small lattices only)."""

import _thread
import json
import math
import pickle
import sys
import threading
import time

import numpy as np
import pytest

import proppack


def slit(gap=1.0, side=0.25):
    """Plates at x = 0 and x = gap, periodic along y and z."""
    return proppack.Packing.from_arrays(np.zeros((0, 3)), np.zeros(0), (gap, side, side), periodic="yz")


def test_slit_halfway_is_the_parabola():
    # Nodal velocities are the exact parabola; their mean is its midpoint
    # rule: k = w^2/12 + dx^2/24 (8 nodes across the unit gap).
    result = proppack.permeability(slit(), axis="z", resolution=8, boundary="halfway", tolerance=1e-13)
    assert result.converged and result.status == "converged"
    dx = result.spacing
    assert result.nodes == (8, 2, 2)
    assert result.k == pytest.approx(1 / 12 + dx * dx / 24, rel=1e-9)
    assert result.k_m2 == pytest.approx(result.k * 1e-6, rel=1e-12)  # the pack is in mm
    assert result.darcy == pytest.approx(result.k_m2 / 9.869233e-13, rel=1e-12)
    assert result.conductivity_md_ft == pytest.approx(result.k_m2 * 1e-3 / (9.869233e-16 * 0.3048), rel=1e-12)


def test_axis_accepts_numbers_and_the_defaults_come_from_the_core():
    by_name = proppack.permeability(slit(side=0.5), axis="y", resolution=6)
    by_number = proppack.permeability(slit(side=0.5), axis=1, resolution=6)
    assert by_name.k == by_number.k and by_name.axis == "y"
    assert proppack.FLOW_DEFAULTS["boundary"] == by_name.boundary == "interpolated"
    assert proppack.FLOW_DEFAULTS["tolerance"] > 0
    with pytest.raises(proppack.InvalidInputError, match="axis 3 is invalid"):
        proppack.permeability(slit(), axis=3)
    with pytest.raises(proppack.InvalidInputError, match="axis 'w' is invalid"):
        proppack.permeability(slit(), axis="w")


def test_simple_cubic_cell_against_zick_and_homsy():
    cell = proppack.lattice("sc", solid_fraction=0.216)
    result = proppack.permeability(cell, resolution=12)
    d = 2 * cell.radii[0]
    expected = d * d / (18 * 0.216 * 7.442)  # Zick & Homsy (1982), Table 2
    assert result.converged
    assert abs(result.k / expected - 1) < 0.015
    assert result.conductivity_md_ft is None  # a periodic cell has no fracture width
    assert "k=" in repr(result) and "D" in repr(result)


def test_tau_is_chosen_from_the_geometry_unless_given():
    # A single periodic cell settles fastest at the top of the range, a pack
    # sampled over many grains at the bottom (the pressure evens out faster);
    # the steady k does not depend on it.
    assert proppack.FLOW_DEFAULTS["tau"] is None
    cell = proppack.lattice("sc", solid_fraction=0.216)
    assert proppack.permeability(cell, resolution=8).tau == 1.5
    pack = proppack.simulate(width=3, height=3, length=6, diameter=1, seed=1)
    chosen = proppack.permeability(pack, resolution=4)
    fixed = proppack.permeability(pack, resolution=4, tau=1.0)
    assert (chosen.tau, fixed.tau) == (0.6, 1.0)
    assert chosen.steps < fixed.steps
    assert chosen.k == pytest.approx(fixed.k, rel=1e-4)
    assert chosen.closed_nodes > 0 and chosen.fluid_nodes > 0


def test_velocity_field_and_dict():
    result = proppack.permeability(slit(), resolution=6, velocity=True)
    assert result.velocity.shape == result.nodes + (3,)
    # In units of the superficial velocity: the mean flow component is 1.
    assert result.velocity[..., 2].mean() == pytest.approx(1.0, rel=1e-9)
    assert np.all(result.velocity[..., :2] == pytest.approx(0.0, abs=1e-9))
    # Indexed [i, j, k]: the parabola across the plates (x), uniform along y and z.
    u = result.velocity[:, 0, 0, 2]
    assert u[0] < u[len(u) // 2] and u == pytest.approx(u[::-1], rel=1e-9)
    assert np.array_equal(result.velocity[..., 2], np.broadcast_to(u[:, None, None], result.nodes))
    data = result.to_dict()
    assert "velocity" not in data and json.loads(json.dumps(data))["k"] == result.k


def test_bad_input_is_refused_with_the_value_and_the_limit():
    with pytest.raises(proppack.InvalidInputError, match="resolution 3 is invalid: must be at least 4"):
        proppack.permeability(slit(), resolution=3)
    with pytest.raises(proppack.InvalidInputError, match="boundary 'staircase' is invalid"):
        proppack.permeability(slit(), boundary="staircase")
    with pytest.raises(proppack.InvalidInputError, match="limit of 10 nodes"):
        proppack.permeability(slit(), node_limit=10)
    with pytest.raises(TypeError):
        proppack.permeability(slit(), progress="yes")


def test_a_lattice_too_large_for_the_machine_raises_instead_of_aborting(small_pack):
    # About 1e12 nodes and 1e14 bytes: refused from the lattice's plan, before
    # anything of its size is allocated, as an exception the caller can catch.
    start = time.monotonic()
    with pytest.raises(proppack.ProppackError) as info:
        proppack.permeability(small_pack, resolution=3000, node_limit=10**13)
    assert time.monotonic() - start < 10
    message = str(info.value)
    if sys.platform.startswith("linux"):
        # Linux says how much memory is available.
        assert info.type is proppack.OutOfMemoryError and isinstance(info.value, MemoryError), info.type
        assert message.startswith("the flow lattice needs about "), message
        assert "fluid nodes" in message and "bytes are available" in message, message
    else:
        assert info.type is proppack.InvalidInputError, info.type
        assert "32-bit indices" in message, message
    # The interpreter lives on, and runs the next lattice.
    assert proppack.permeability(slit(), resolution=6).converged


def test_a_step_cap_gives_no_permeability():
    result = proppack.permeability(slit(), resolution=8, max_steps=60, tolerance=1e-13)
    assert not result.converged and result.status == "step_limit"
    assert result.k is None and result.darcy is None and result.k_last > 0
    assert "NO PERMEABILITY" in repr(result)


def test_progress_callback_and_exceptions_stop_the_run():
    calls = []
    proppack.permeability(slit(), resolution=8, progress=lambda *args: calls.append(args))
    assert calls and all(len(c) == 5 for c in calls)
    assert all(c[4] is None or c[0] <= c[4] <= c[1] for c in calls), calls

    def fail(*args):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        proppack.permeability(slit(), resolution=8, progress=fail)


def test_ctrl_c_stops_a_long_run():
    # Interrupt once the time loop runs (the set-up is not interruptible),
    # as Ctrl-C does: SIGINT's handler in the main thread.
    # The interrupt is repeated every 0.3 s until the run stops, and the step
    # cap ends the run if every one were lost: the suite cannot hang here.
    cell = proppack.lattice("sc", solid_fraction=0.2, cells=(2, 2, 2))
    # Promptness is counted in work, not seconds: signals are looked at before
    # each progress report (about every 10 ms of work), so after the first
    # Ctrl-C at most the report already under way may come.
    started = threading.Event()
    stopped = threading.Event()
    reports = []
    reports_before = []
    lock = threading.Lock()

    def progress(*args):
        with lock:  # counts and interrupts do not interleave
            reports.append(args[0])
        started.set()

    def interrupt_soon():
        started.wait(60)
        time.sleep(0.2)
        for _ in range(10):
            if stopped.is_set():
                return
            with lock:
                reports_before.append(len(reports))
                _thread.interrupt_main()
            time.sleep(0.3)

    timer = threading.Thread(target=interrupt_soon, daemon=True)
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            proppack.permeability(
                cell, resolution=16, tolerance=1e-14, max_steps=20_000, progress=progress
            )
    finally:
        stopped.set()
        timer.join()
    assert reports_before, "the run ended before it was interrupted"
    assert len(reports) - reports_before[0] <= 1, (len(reports), reports_before)


def test_fracture_pack_bulk_window_and_conductivity():
    pack = proppack.simulate(width=3.0, height=3.0, length=6.0, diameter=0.6, seed=1)
    result = proppack.permeability(pack, axis="z", resolution=4)
    assert result.converged
    (x0, x1), _, (z0, z1) = result.window
    assert (x0, x1) == (0.0, 3.0)  # the fracture faces are walls, whole width
    top = max(pack.centers[:, 2] + pack.radii)
    assert z0 == pytest.approx(1.2) and z1 <= top - 1.2  # 2 d from floor and top of the pack
    # Same order as Kozeny-Carman at the window porosity.
    eps = result.porosity
    kc = 0.36 * eps**3 / (180 * (1 - eps) ** 2)
    assert 0.5 < result.k / kc < 2.0
    assert result.conductivity_md_ft == pytest.approx(result.k_m2 * 3e-3 / (9.869233e-16 * 0.3048), rel=1e-12)
    assert pickle.loads(pickle.dumps(result)).k == result.k
    assert math.isfinite(result.mlups) and result.reynolds < 0.1


def test_analyze_reports_the_lbm_permeability_beside_kozeny_carman():
    pack = proppack.simulate(width=3.0, height=3.0, length=6.0, diameter=0.6, seed=1)
    report = proppack.analyze(pack, flow=dict(resolution=4))
    lbm = report.permeability.lbm
    direct = proppack.permeability(pack, resolution=4)
    assert lbm.converged and lbm.darcy == direct.darcy  # deterministic: the same bits
    assert report.permeability.bulk.darcy > 0
    text = repr(report)
    assert "kozeny_carman=(k=" in text and f"lbm=(k={lbm.darcy:.4g} D, k w=" in text, text
    assert "lbm" not in proppack.analyze(pack).permeability


def _child_run(_):
    return proppack.permeability(slit(), resolution=6).k


def test_runs_in_processes_forked_after_a_run():
    # A forked child inherits no threads: a solver on a process-wide thread
    # pool would hang here. Each run has a pool of its own.
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    parent = proppack.permeability(slit(), resolution=6).k
    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("fork")) as pool:
        children = list(pool.map(_child_run, range(2), timeout=120))
    assert children == [parent, parent]


def test_richardson_estimate():
    # Halfway walls on the node boundaries at 16 and 11 nodes across: k =
    # w^2/12 + dx^2/24 exactly, an error of pure second order, which the
    # extrapolation removes.
    result = proppack.permeability(slit(side=1.0), resolution=16, boundary="halfway", tolerance=1e-12, richardson=True)
    assert (result.resolution, result.coarse_resolution) == pytest.approx((16, 11), rel=1e-12)
    exact = 1 / 12
    assert result.k == pytest.approx(exact + 1 / (24 * 16**2), rel=1e-9)
    assert result.k_extrapolated == pytest.approx(exact, rel=1e-9)
    assert result.error_estimate == pytest.approx(abs(result.k - result.k_extrapolated) / result.k_extrapolated)
    assert proppack.permeability(slit(), resolution=8).k_extrapolated is None


def test_buffers_instead_of_the_mirror():
    # A slit walled along the flow (z): with buffers of free fluid before and
    # after the window it is still the same slit, so k is the parabola's
    # node average, as with the mirror; the buffers lengthen the lattice.
    walled = proppack.Packing.from_arrays(np.zeros((0, 3)), np.zeros(0), (1.0, 0.25, 2.0), periodic="y")
    mirror = proppack.permeability(walled, resolution=8, boundary="halfway", tolerance=1e-13)
    buffers = proppack.permeability(walled, resolution=8, boundary="halfway", tolerance=1e-13, sample="buffers")
    dx = buffers.spacing
    assert mirror.sample == "mirror" and buffers.sample == "buffers"
    assert buffers.k == pytest.approx(1 / 12 + dx * dx / 24, rel=1e-9)
    assert mirror.k == pytest.approx(buffers.k, rel=1e-9)
    assert mirror.nodes == (8, 2, 32) and buffers.nodes == (8, 2, 48)  # 16 + 2 x 16 (2 gaps each side)
    shorter = proppack.permeability(walled, resolution=8, boundary="halfway", sample="buffers", buffer=0.5)
    assert shorter.nodes == (8, 2, 24)
    assert proppack.FLOW_DEFAULTS["sample"] == "mirror" and proppack.FLOW_DEFAULTS["buffer"] == 2.0
    assert proppack.permeability(slit(), resolution=6).sample is None  # periodic along the flow
    with pytest.raises(proppack.InvalidInputError, match="sample 'reservoir' is invalid: must be one of 'mirror', 'buffers'"):
        proppack.permeability(walled, sample="reservoir")
    with pytest.raises(proppack.InvalidInputError, match="buffer -1 is invalid"):
        proppack.permeability(walled, sample="buffers", buffer=-1)


def test_both_runs_of_richardson_report_progress_and_stop_on_an_exception():
    calls = []
    result = proppack.permeability(proppack.lattice("sc"), resolution=9, richardson=True, progress=lambda *a: calls.append(a))
    assert result.converged and result.error_estimate is not None
    # Two runs, one after the other: the step count starts again.
    restarts = sum(1 for before, after in zip(calls, calls[1:]) if after[0] < before[0])
    assert restarts == 1, [c[0] for c in calls]
    seen = []

    def stop_in_the_first_run(step, *rest):
        seen.append(step)
        if step >= 20:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        proppack.permeability(proppack.lattice("sc"), resolution=9, richardson=True, progress=stop_in_the_first_run)
    assert seen[-1] >= 20 and all(b <= a for b, a in zip(seen, seen[1:])), "the second run never started"


def test_the_flow_bar_shows_the_time_left_from_the_trend(capsys):
    from proppack._progress import FlowBar

    bar = FlowBar()
    bar(0, 1000, 1.0, 1e-5, None)
    assert "no estimate yet (at most 1,000 steps)" in capsys.readouterr().err
    bar._last_draw = -1.0
    bar(400, 1000, 1e-4, 1e-5, 600)
    assert "s left (step ~600)" in capsys.readouterr().err

