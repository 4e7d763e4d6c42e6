"""Studies: ``proppack.sweep`` on process pools and Dask, its files, its resume and its statistics."""

import importlib
import importlib.util
import math
import os
import signal
import subprocess
import sys
import time
import warnings
from concurrent.futures import Executor, Future, ProcessPoolExecutor, ThreadPoolExecutor

import pytest

import proppack
from proppack._sweep import plan, stores
from proppack._sweep.cli import main as cli_main
from proppack._sweep.cli import parse_seeds

# Tiny packs (about a hundred to a thousand spheres, milliseconds each).
TINY = dict(width=[2.0, 3.0], grade=["20/40", "40/70"], height=3.0, length=3.0)
TINY_SEEDS = [4, 7, 9]
PACK_METRICS = [name for name, _ in plan.PACK_METRICS]


def serial_row(width, grade, height, length, seed):
    """The reference: simulate and analyze called directly, in this process."""
    pack = proppack.simulate(width=width, height=height, length=length, grade=grade, seed=seed)
    pack.check()
    report = proppack.analyze(pack)
    bulk = report["permeability"]["bulk"]
    return {
        "spheres": pack.n,
        "porosity_box": report["porosity"]["whole_box"],
        "porosity_pack": report["porosity"]["pack"],
        "porosity_bulk": report["porosity"]["bulk"],
        "coordination_mean": report["contacts"]["mean_coordination"],
        "coordination_bulk": report["contacts"]["bulk_mean_coordination"],
        "d32": report["diameters"]["sauter"],
        "k_kc_darcy": None if bulk is None else bulk["darcy"],
        "conductivity_kc_md_ft": None if bulk is None else bulk["conductivity_md_ft"],
    }


def bits(value):
    """A value with its floats as their exact bits, so that == means bitwise equal."""
    return value.hex() if isinstance(value, float) else value


def assert_rows_are_serial(rows, seeds=TINY_SEEDS):
    expected_inputs = [(w, g, s) for w in TINY["width"] for g in TINY["grade"] for s in seeds]
    assert [(r["width"], r["grade"], r["seed"]) for r in rows] == expected_inputs
    assert [r["task"] for r in rows] == list(range(len(expected_inputs)))
    for row in rows:
        assert row["error"] is None
        assert row["height"] == 3.0 and row["length"] == 3.0
        expected = serial_row(row["width"], row["grade"], 3.0, 3.0, row["seed"])
        assert {k: bits(row[k]) for k in PACK_METRICS} == {k: bits(v) for k, v in expected.items()}
        assert row["seconds"] > 0


# Summaries (and the command line, which prints one) need scipy, from the study extra.
needs_scipy = pytest.mark.skipif(
    importlib.util.find_spec("scipy") is None, reason="summaries need scipy: pip install 'proppack[study]'"
)


@pytest.fixture(scope="module")
def dask_client():
    distributed = pytest.importorskip("distributed")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the dashboard's port, when another cluster holds it
        cluster = distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=40
        )
        client = distributed.Client(cluster)
    yield client
    client.close()
    cluster.close()


# Realisations of a few hundredths to a tenth of a second, so that a kill lands mid-study.
SLOW = ["--width", "3,4", "--grade", "20/40", "--height", "16", "--length", "16", "--seeds", "1-6"]
SLOW_STUDY = dict(width=[3.0, 4.0], grade="20/40", height=16.0, length=16.0, seeds=range(1, 7))


@pytest.fixture(scope="module")
def slow_reference():
    return proppack.sweep(**SLOW_STUDY, workers=2)


# -- rows: the same bits as a serial run, whatever runs them ----------------


def test_process_pool_rows_are_those_of_a_serial_run(tmp_path):
    study = proppack.sweep(**TINY, seeds=TINY_SEEDS, workers=2, out=tmp_path / "study.csv")
    assert study.complete and len(study.rows) == 12
    assert_rows_are_serial(study.rows)
    # The file reads back to the same bits.
    assert [{k: bits(v) for k, v in r.items()} for r in proppack.Study.read(tmp_path / "study.csv").rows] == [
        {k: bits(v) for k, v in r.items()} for r in study.rows
    ]


def test_dask_client_rows_are_those_of_a_serial_run(tmp_path, dask_client):
    pytest.importorskip("pyarrow")
    study = proppack.sweep(**TINY, seeds=TINY_SEEDS, executor=dask_client, out=tmp_path / "study.parquet")
    assert study.complete
    assert_rows_are_serial(study.rows)
    assert not os.path.exists(tmp_path / "study.parquet.journal.csv")
    again = proppack.Study.read(tmp_path / "study.parquet")
    assert [{k: bits(v) for k, v in r.items()} for r in again.rows] == [
        {k: bits(v) for k, v in r.items()} for r in study.rows
    ]
    # The realisations ran in both worker processes, not in the driver.
    assert len(dask_client.scheduler_info()["workers"]) == 2


def test_any_executor_works_and_is_not_shut_down():
    with ThreadPoolExecutor(2) as pool:
        study = proppack.sweep(**TINY, seeds=TINY_SEEDS, executor=pool)
        assert pool.submit(int, 3).result() == 3
    assert_rows_are_serial(study.rows)


@needs_scipy
def test_table_summary_and_packs_folder(tmp_path):
    pd = pytest.importorskip("pandas")
    study = proppack.sweep(
        width=[2.0, 3.0], diameter=0.6, height=3.0, length=3.0, seeds=3, workers=2, packs_dir=tmp_path / "packs"
    )
    table = study.to_frame()
    assert list(table.index) == list(range(6))
    assert table["seed"].tolist() == [0, 1, 2] * 2 and table["diameter"].eq(0.6).all()
    assert table["spheres"].dtype == "int64" and table["porosity_bulk"].dtype == "float64"
    for task, row in table.iterrows():
        assert row["pack_file"] == f"realisation-{task:06d}.vtp"
        pack = proppack.read(tmp_path / "packs" / row["pack_file"])
        pack.check()
        assert pack.porosity() == row["porosity_box"]
    summary = study.summary()
    assert list(summary.index) == [2.0, 3.0] and summary.index.name == "width"
    group = table[table["width"] == 3.0]["porosity_box"]
    assert summary.loc[3.0, "n"] == 3 and summary.loc[3.0, "failed"] == 0
    assert summary.loc[3.0, "porosity_box_mean"] == pytest.approx(group.mean(), rel=1e-14)
    assert summary.loc[3.0, "porosity_box_std"] == pytest.approx(group.std(ddof=1), rel=1e-12)
    half = 0.95 / math.sqrt(2 * 0.975 * 0.025) * group.std(ddof=1) / math.sqrt(3)  # t(0.975, 2), closed form
    assert summary.loc[3.0, "porosity_box_ci95"] == pytest.approx(half, rel=1e-9)
    assert isinstance(summary, pd.DataFrame)


# -- failures ---------------------------------------------------------------


@needs_scipy
def test_a_failing_realisation_gives_an_error_row_and_the_study_goes_on(tmp_path):
    study = proppack.sweep(
        width=[0.3, 2.0], grade="20/40", height=3.0, length=3.0, seeds=[1, 2], workers=2, out=tmp_path / "s.csv"
    )
    assert study.complete and len(study.rows) == 4
    failed, good = study.rows[:2], study.rows[2:]
    for row in failed:
        assert row["error"].startswith("InvalidInputError: width 0.3 is smaller than the particle diameter")
        assert row["spheres"] is None and row["porosity_bulk"] is None
    assert study.failed == failed
    assert all(row["error"] is None and row["spheres"] > 0 for row in good)
    (entry_narrow, entry_ok) = study.summary_rows()
    assert (entry_narrow["n"], entry_narrow["failed"]) == (0, 2) and math.isnan(entry_narrow["porosity_box_mean"])
    assert (entry_ok["n"], entry_ok["failed"]) == (2, 0)
    # Error rows are results: a second run computes nothing.
    assert proppack.Study.read(tmp_path / "s.csv").rows == study.rows


class _LosingExecutor(Executor):
    """Runs tasks inline but fails the futures of some tasks, as a dying worker does."""

    def __init__(self, lose):
        self.lose = set(lose)
        self.submitted = []

    def submit(self, fn, *args, **kwargs):
        future = Future()
        task = args[0]["case"]  # without stress, a case is one task
        self.submitted.append(task)
        if task in self.lose:
            future.set_exception(RuntimeError(f"worker running task {task} died"))
        else:
            future.set_result(fn(*args, **kwargs))
        return future


def test_tasks_lost_by_the_executor_are_missing_and_a_rerun_computes_only_them(tmp_path):
    out = tmp_path / "s.csv"
    with pytest.warns(RuntimeWarning, match=r"2 of 12 realisations have no row .*worker running task 3 died"):
        study = proppack.sweep(**TINY, seeds=TINY_SEEDS, executor=_LosingExecutor({3, 8}), out=out)
    assert study.missing == [3, 8] and not study.complete and len(study.rows) == 10
    assert proppack.Study.read(out).missing == [3, 8]
    rerun = _LosingExecutor(set())
    study = proppack.sweep(**TINY, seeds=TINY_SEEDS, executor=rerun, out=out)
    assert rerun.submitted == [3, 8]
    assert study.complete
    assert_rows_are_serial(study.rows)


def killer_of(pid):
    """A progress callback that kills process ``pid`` when the first row arrives."""

    def progress(done, total):
        if done == 1:
            os.kill(pid, signal.SIGKILL)

    return progress


def test_a_dask_worker_dying_mid_study_loses_nothing(dask_client, slow_reference):
    # Dask restarts the worker and runs its tasks again elsewhere.
    pids = sorted(dask_client.run(os.getpid).values())
    study = proppack.sweep(**SLOW_STUDY, executor=dask_client, progress=killer_of(pids[0]))
    assert study.complete
    assert sorted(dask_client.run(os.getpid).values()) != pids  # the worker did die
    columns = ["task", "width", "seed", *PACK_METRICS]
    assert [{k: bits(r[k]) for k in columns} for r in study.rows] == [
        {k: bits(r[k]) for k in columns} for r in slow_reference.rows
    ]


def test_a_process_pool_breaking_mid_study_leaves_missing_rows_for_a_rerun(tmp_path, slow_reference):
    out = tmp_path / "s.csv"
    with ProcessPoolExecutor(1) as pool, pytest.warns(RuntimeWarning, match="BrokenProcessPool"):
        pid = pool.submit(os.getpid).result()
        study = proppack.sweep(**SLOW_STUDY, executor=pool, out=out, progress=killer_of(pid))
    assert study.missing and len(study.rows) + len(study.missing) == 12
    study = proppack.sweep(**SLOW_STUDY, workers=2, out=out)
    assert study.complete and [r["task"] for r in study.rows] == list(range(12))
    columns = ["task", "width", "seed", *PACK_METRICS]
    assert [{k: bits(r[k]) for k in columns} for r in study.rows] == [
        {k: bits(r[k]) for k in columns} for r in slow_reference.rows
    ]


# -- resume -----------------------------------------------------------------


@needs_scipy
@pytest.mark.parametrize(
    "name, stop",
    [("study.csv", signal.SIGKILL), ("study.parquet", signal.SIGKILL), ("study.csv", signal.SIGINT)],
    ids=["csv-kill", "parquet-kill", "csv-ctrl-c"],
)
def test_a_study_stopped_mid_run_resumes_with_no_duplicate_and_no_missing_row(tmp_path, name, stop, slow_reference):
    if name.endswith(".parquet"):
        pytest.importorskip("pyarrow")
    out = tmp_path / name
    rows_file = out if name.endswith(".csv") else tmp_path / (name + ".journal.csv")
    command = [sys.executable, "-m", "proppack", "sweep", *SLOW, "--workers", "2", "--out", str(out), "--quiet"]
    # Its own process group, so that the signal reaches the driver and its workers (as Ctrl-C does).
    # SIGINT's default action restored for the child, in case this process
    # was started with SIGINT ignored (it would be inherited).
    driver = subprocess.Popen(
        command,
        start_new_session=True,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    deadline = time.monotonic() + 60
    lines = 0
    while lines < 4 and time.monotonic() < deadline and driver.poll() is None:
        time.sleep(0.01)
        if rows_file.exists():
            lines = rows_file.read_bytes().count(b"\n")  # header + rows
    os.killpg(driver.pid, stop)
    _, stderr = driver.communicate(timeout=60)
    if stop == signal.SIGKILL:
        assert driver.returncode == -signal.SIGKILL, stderr.decode()
    else:
        assert driver.returncode == 130, stderr.decode()
        assert "run the same command again to resume" in stderr.decode()
    before = proppack.Study.read(out)
    assert 3 <= len(before.rows) < 12, "the signal should land mid-study"
    # A torn last line, as a kill during a write leaves it: dropped on resume.
    with open(rows_file, "ab") as handle:
        handle.write(b"11,4.0,16.0,16.0,20/40,6,41")

    assert cli_main([*SLOW, "--workers", "2", "--out", str(out), "--quiet"]) == 0
    study = proppack.Study.read(out)
    assert [r["task"] for r in study.rows] == list(range(12))  # each task once
    if name.endswith(".csv"):
        assert out.read_bytes().count(b"\n") == 13 and out.read_bytes().endswith(b"\n")
    else:
        assert not rows_file.exists()
    # Rows computed before the stop were kept, not computed again.
    kept = {r["task"]: r["seconds"] for r in before.rows}
    assert all(study.rows[task]["seconds"] == seconds for task, seconds in kept.items())
    columns = ["task", "width", "seed", *PACK_METRICS]
    assert [{k: bits(r[k]) for k in columns} for r in study.rows] == [
        {k: bits(r[k]) for k in columns} for r in slow_reference.rows
    ]


def test_a_rerun_of_a_finished_study_computes_nothing(tmp_path):
    out = tmp_path / "s.csv"
    first = proppack.sweep(**TINY, seeds=TINY_SEEDS, executor=_LosingExecutor(()), out=out)
    again = _LosingExecutor(())
    calls = []
    second = proppack.sweep(**TINY, seeds=TINY_SEEDS, executor=again, out=out, progress=lambda *a: calls.append(a))
    assert again.submitted == [] and calls == [(12, 12)]
    assert second.rows == first.rows


def test_other_arguments_against_an_existing_out_are_refused(tmp_path):
    out = tmp_path / "s.csv"
    proppack.sweep(**TINY, seeds=TINY_SEEDS, executor=_LosingExecutor(()), out=out)
    changed = dict(TINY, width=[2.0, 5.0])
    with pytest.raises(proppack.InvalidInputError, match=r"holds another study \(swept .*\[2.0, 3.0\].* there"):
        proppack.sweep(**changed, seeds=TINY_SEEDS, executor=_LosingExecutor(()), out=out)
    with pytest.raises(proppack.InvalidInputError, match=r"seeds \[4, 7, 9\] there, \[4, 7\] here"):
        proppack.sweep(**TINY, seeds=[4, 7], executor=_LosingExecutor(()), out=out)
    with pytest.raises(proppack.InvalidInputError, match="bulk_margin"):
        proppack.sweep(**TINY, seeds=TINY_SEEDS, bulk_margin=1.0, executor=_LosingExecutor(()), out=out)
    foreign = tmp_path / "foreign.csv"
    foreign.write_text("a,b\n1,2\n")
    with pytest.raises(proppack.InvalidInputError, match="foreign.csv.meta.json does not"):
        proppack.sweep(**TINY, seeds=TINY_SEEDS, executor=_LosingExecutor(()), out=foreign)
    assert foreign.read_text() == "a,b\n1,2\n"


def test_a_second_driver_on_the_same_out_is_refused(tmp_path):
    out = tmp_path / "s.csv"
    meta = plan.define(TINY, TINY_SEEDS, None, 2.0, "mm", None, "vtp")
    first = stores.open_out(str(out), meta)  # as a running study holds it
    try:
        with pytest.raises(proppack.FileError, match="s.csv is being written by another running study"):
            proppack.sweep(**TINY, seeds=TINY_SEEDS, executor=_LosingExecutor(()), out=out)
    finally:
        first.close()
    assert len(proppack.sweep(**TINY, seeds=TINY_SEEDS, executor=_LosingExecutor(()), out=out).rows) == 12


def test_a_corrupt_line_in_the_middle_is_a_format_error(tmp_path):
    out = tmp_path / "s.csv"
    proppack.sweep(**TINY, seeds=TINY_SEEDS, executor=_LosingExecutor(()), out=out)
    lines = out.read_text().splitlines(keepends=True)
    lines[3] = "3,2.0,oops\n"
    out.write_text("".join(lines))
    with pytest.raises(proppack.FormatError, match=r"s.csv:4: 3 fields, expected 17"):
        proppack.sweep(**TINY, seeds=TINY_SEEDS, executor=_LosingExecutor(()), out=out)


# -- input ------------------------------------------------------------------


@pytest.mark.parametrize(
    "kwargs, error, match",
    [
        (dict(width=[3.0], colour="red"), TypeError, "unexpected keyword 'colour'"),
        (dict(width=[]), proppack.InvalidInputError, "width is an empty list"),
        (dict(width=[3.0, 3.0]), proppack.InvalidInputError, "width lists a value twice"),
        (dict(width="3"), TypeError, "width values must be float, not str"),
        (dict(grade=[20]), TypeError, "grade values must be str"),
        (dict(seeds=[1, 1]), proppack.InvalidInputError, "seed 1 is given twice"),
        (dict(seeds=[]), proppack.InvalidInputError, "seeds is empty"),
        (dict(seeds=[1.5]), TypeError, "seeds must be integers"),
        (dict(unit="furlong"), proppack.InvalidInputError, "unit 'furlong' is unknown"),
        (dict(out="study.xlsx"), proppack.InvalidInputError, "must end in .csv or .parquet"),
        (dict(workers=0), proppack.InvalidInputError, "workers 0 is invalid"),
        (dict(workers=2, executor=ThreadPoolExecutor(1)), proppack.InvalidInputError, "workers only"),
        (dict(executor="dask"), TypeError, "executor must be"),
    ],
)
def test_bad_arguments_are_refused_before_any_work(kwargs, error, match):
    with pytest.raises(error, match=match):
        proppack.sweep(**{"seeds": 1, **kwargs})


@pytest.mark.skipif(hasattr(proppack, "permeability"), reason="this build has the flow solver")
def test_flow_without_a_solver_is_refused():
    with pytest.raises(proppack.InvalidInputError, match="flow needs proppack.permeability"):
        proppack.sweep(width=3.0, seeds=1, flow=dict(axis="z"))


@needs_scipy
def test_flow_columns_come_from_proppack_permeability(monkeypatch, tmp_path):
    # The plumbing only, with a stand-in solver in this process: the keywords go through, the numbers come back.
    calls = []

    class Result:
        def __init__(self, pack, axis, resolution):
            self.darcy = pack.porosity() * resolution
            self.conductivity_md_ft = 1000.0 * self.darcy * pack.box[0]
            self.converged = axis == "z"
            self.steps = pack.n

    def permeability(pack, **flow):
        calls.append(flow)
        return Result(pack, **flow)

    monkeypatch.setattr(proppack, "permeability", permeability, raising=False)
    flow = {"axis": "z", "resolution": 8}
    study = proppack.sweep(**TINY, seeds=TINY_SEEDS, flow=flow, executor=_LosingExecutor(()), out=tmp_path / "s.csv")
    assert calls == [{"axis": "z", "resolution": 8}] * 12
    for row in study.rows:
        assert row["k_lbm_darcy"] == row["porosity_box"] * 8
        assert row["conductivity_md_ft"] == 1000.0 * row["k_lbm_darcy"] * row["width"]
        assert row["flow_converged"] is True and row["flow_steps"] == row["spheres"]
    entry = study.summary_rows()[0]
    assert entry["conductivity_md_ft_mean"] > 0 and entry["k_lbm_darcy_ci95"] >= 0
    assert entry["flow_unconverged"] == 0
    assert study.meta["flow"] == flow
    assert proppack.Study.read(tmp_path / "s.csv").rows == study.rows  # the bool and int columns read back


@needs_scipy
@pytest.mark.skipif(not hasattr(proppack, "permeability"), reason="proppack.permeability is not in this build")
def test_flow_rows_are_those_of_a_direct_permeability_call():
    flow = dict(axis="z", resolution=8)
    study = proppack.sweep(width=[2.0, 3.0], diameter=0.6, height=3.0, length=3.0, seeds=[1, 2], flow=flow, workers=2)
    assert study.complete and not study.failed
    for row in study.rows:
        pack = proppack.simulate(width=row["width"], height=3.0, length=3.0, diameter=0.6, seed=row["seed"])
        result = proppack.permeability(pack, **flow)
        assert row["k_lbm_darcy"] == pytest.approx(result.darcy, rel=1e-9) and row["k_lbm_darcy"] > 0
        assert row["conductivity_md_ft"] == pytest.approx(result.conductivity_md_ft, rel=1e-9)
        assert row["flow_converged"] is bool(result.converged) and row["flow_steps"] == result.steps
    assert "conductivity_md_ft_ci95" in study.summary_rows()[0]


# -- closure stress ---------------------------------------------------------

# One tiny pack (about a hundred grains) loaded through two stresses: a couple of seconds.
STRESSED = dict(width=3.0, height=3.0, length=3.0, diameter=0.6, seeds=[1])
LOADING = dict(stress=[2000, 6000], stress_unit="psi", proppant="lightweight_ceramic", rock="sandstone")


def test_a_stress_sweep_has_a_row_per_stage_of_one_loading(tmp_path):
    pytest.importorskip("lammps", reason='the dem extra: pip install "proppack[dem]"')
    from proppack.dem import compact_stages

    out = tmp_path / "s.csv"
    study = proppack.sweep(**STRESSED, **LOADING, executor=_LosingExecutor(()), out=out)
    assert study.complete and not study.failed and study.swept == ["stress"]
    assert [(r["task"], r["seed"], r["stress"], r["stress_unit"]) for r in study.rows] == [
        (0, 1, 2000.0, "psi"),
        (1, 1, 6000.0, "psi"),
    ]
    # The reference: the same pack through the same stages, called directly.
    pack = proppack.simulate(width=3.0, height=3.0, length=3.0, diameter=0.6, seed=1)
    stages = list(compact_stages(pack, [2000, 6000], proppant="lightweight_ceramic", rock="sandstone"))
    for row, stage in zip(study.rows, stages):
        report = proppack.analyze(stage.pack)
        assert bits(row["width_compacted"]) == bits(stage.width) and row["width_compacted"] < 3.0
        assert bits(row["strain"]) == bits(stage.strain) and row["strain"] > 0
        assert row["embedment"] == pytest.approx(0.5 * sum(stage.embedment), rel=1e-15) and row["embedment"] > 0
        assert row["compaction_converged"] is stage.converged is True
        # The analysis is of the compacted pack, not of the pack as deposited.
        assert bits(row["porosity_box"]) == bits(report["porosity"]["whole_box"])
        assert bits(row["porosity_bulk"]) == bits(report["porosity"]["bulk"])
    assert study.rows[1]["width_compacted"] < study.rows[0]["width_compacted"]
    assert proppack.Study.read(out).rows == study.rows  # the bool column reads back

    # A case cut short after its first stage is loaded again from the start; only the missing row is added.
    lines = out.read_text().splitlines(keepends=True)
    out.write_text("".join(lines[:-1]))
    rerun = _LosingExecutor(())
    again = proppack.sweep(**STRESSED, **LOADING, executor=rerun, out=out)
    assert rerun.submitted == [0] and out.read_text().count("\n") == 3
    assert [{k: bits(v) for k, v in r.items() if k != "seconds"} for r in again.rows] == [
        {k: bits(v) for k, v in r.items() if k != "seconds"} for r in study.rows
    ]
    assert again.rows[0]["seconds"] == study.rows[0]["seconds"]  # kept, not computed again


@pytest.mark.parametrize(
    "kwargs, error, match",
    [
        (dict(stress=2000), TypeError, "stress needs proppant and rock"),
        (dict(stress=2000, proppant="quartz_sand"), TypeError, "stress needs proppant and rock"),
        (dict(rock="shale"), TypeError, "proppant and rock are the materials of a compaction"),
        (dict(LOADING, stress=[]), proppack.InvalidInputError, "stress is an empty list"),
        (dict(LOADING, stress=[2000, 2000]), proppack.InvalidInputError, "stress lists a value twice"),
        (dict(LOADING, stress=[2000, -1]), proppack.InvalidInputError, "stress -1 is invalid"),
        (dict(LOADING, stress="2000"), TypeError, "stress values must be float"),
        (dict(LOADING, stress_unit="bar"), proppack.InvalidInputError, 'stress_unit "bar" is invalid'),
        (dict(LOADING, rock="granite"), proppack.InvalidInputError, "rock 'granite' is invalid"),
    ],
)
def test_bad_loadings_are_refused_before_any_work(kwargs, error, match):
    with pytest.raises(error, match=match):
        proppack.sweep(width=3.0, seeds=1, executor=_LosingExecutor(()), **kwargs)


def test_without_the_dem_extra_a_stress_sweep_raises_the_import_error_of_compact():
    # A fresh interpreter in which `import lammps` fails.
    code = (
        "import sys; sys.modules['lammps'] = None\n"
        "import proppack\n"
        "pack = proppack.simulate(3.0, 3.0, 3.0, 0.6, seed=1)\n"
        "loading = dict(proppant='quartz_sand', rock='sandstone')\n"
        "for run in (lambda: proppack.compact(pack, 2000, **loading),\n"
        "            lambda: proppack.sweep(width=3.0, seeds=1, stress=2000, **loading)):\n"
        "    try:\n"
        "        run()\n"
        "    except ImportError as e:\n"
        "        print(e)\n"
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    compact_error, sweep_error = run.stdout.splitlines()
    assert 'pip install "proppack[dem]"' in compact_error and sweep_error == compact_error, run.stderr


# -- statistics, against closed forms and published tables ------------------


def made_study(values):
    """A study of one width over len(values) seeds, whose bulk porosities are ``values``."""
    meta = plan.define({"width": [3.0]}, range(len(values)), None, 2.0, "mm", None, "csv")
    rows = [dict(task["row"], task=task["task"], porosity_bulk=v) for task, v in zip(plan.tasks_of(meta), values)]
    names = [name for name, _ in meta["columns"]]
    return proppack.Study([{n: r.get(n) for n in names} for r in rows], meta, None, [])


def t_factor_of_summary(n):
    """The summary's 95 % half-width of a sample of ``n`` values, in standard errors."""
    values = [float(i * i % 7) for i in range(n)]
    (entry,) = made_study(values).summary_rows()
    return entry["porosity_bulk_ci95"] / (entry["porosity_bulk_std"] / math.sqrt(n))


@needs_scipy
@pytest.mark.parametrize(
    "dof, expected",
    [
        # Closed forms: dof 1 is Cauchy, tan(pi (p - 1/2)); dof 2 is (2p - 1) / sqrt(2 p (1 - p)).
        (1, math.tan(math.pi * 0.475)),
        (2, 0.95 / math.sqrt(2 * 0.975 * 0.025)),
    ],
)
def test_the_interval_has_the_closed_form_t_factor(dof, expected):
    assert t_factor_of_summary(dof + 1) == pytest.approx(expected, rel=1e-12)


@needs_scipy
@pytest.mark.parametrize(
    # The two-sided 95 % column of the t table (NIST/SEMATECH e-Handbook, table 1.3.6.7.2).
    "dof, table",
    [(1, 12.706), (2, 4.303), (3, 3.182), (5, 2.571), (10, 2.228), (19, 2.093), (30, 2.042), (100, 1.984)],
)
def test_the_interval_has_the_published_t_factor_of_n_minus_1_dof(dof, table):
    assert t_factor_of_summary(dof + 1) == pytest.approx(table, abs=5e-4)


@needs_scipy
def test_summary_is_mean_std_and_t_interval():
    from scipy import stats

    sample = [1.0, 2.0, 3.0, 4.0]
    (entry,) = made_study(sample).summary_rows()
    assert entry["n"] == 4 and entry["porosity_bulk_mean"] == 2.5
    assert entry["porosity_bulk_std"] == pytest.approx(math.sqrt(5 / 3), rel=1e-15)
    assert entry["porosity_bulk_ci95"] == pytest.approx(3.182446305284263 * math.sqrt(5 / 3) / 2, rel=1e-12)
    low, high = stats.t.interval(0.95, 3, loc=2.5, scale=stats.sem(sample))
    assert entry["porosity_bulk_ci95"] == pytest.approx((high - low) / 2, rel=1e-12)
    (single,) = made_study([0.4]).summary_rows()
    assert single["porosity_bulk_mean"] == 0.4 and math.isnan(single["porosity_bulk_ci95"])


@needs_scipy
def test_seeds_needed_is_the_smallest_n_meeting_the_interval():
    pytest.importorskip("pandas")
    from scipy import stats

    study = made_study([0.36, 0.37, 0.38, 0.37])  # mean 0.37, s = 0.008165
    (needed,) = study.seeds_needed("porosity_bulk", relative=0.01).tolist()
    s = math.sqrt(2e-4 / 3)
    assert stats.t.ppf(0.975, needed - 1) * s / math.sqrt(needed) <= 0.0037
    assert stats.t.ppf(0.975, needed - 2) * s / math.sqrt(needed - 1) > 0.0037
    assert needed == 22  # (1.96 s / 0.0037)^2 = 18.7, and t > 1.96 adds a few


@needs_scipy
def test_plot_draws_one_line_per_grade(tmp_path):
    pytest.importorskip("matplotlib")
    study = proppack.sweep(**TINY, seeds=TINY_SEEDS, executor=_LosingExecutor(()))
    figure = study.plot("conductivity_kc_md_ft", x="width", hue="grade", path=tmp_path / "chart.png")
    (ax,) = figure.axes
    assert [text.get_text() for text in ax.get_legend().get_texts()] == ["20/40", "40/70"]
    assert ax.get_xlabel() == "width [mm]" and "Kozeny-Carman" in ax.get_ylabel()
    assert (tmp_path / "chart.png").stat().st_size > 0
    with pytest.raises(proppack.InvalidInputError, match="not a metric"):
        study.plot("colour")


# -- command line -----------------------------------------------------------


def test_parse_seeds():
    assert parse_seeds("1-4") == [1, 2, 3, 4]
    assert parse_seeds("0-2,7,9") == [0, 1, 2, 7, 9]
    with pytest.raises(Exception, match="inclusive range"):
        parse_seeds("5-1")


@needs_scipy
def test_cli_runs_a_study_and_prints_the_summary(tmp_path, capsys):
    out = tmp_path / "study.csv"
    argv = ["--width", "0.3,2,3", "--grade", "20/40,40/70", "--height", "3", "--length", "3", "--seeds", "4,7,9"]
    assert cli_main([*argv, "--workers", "2", "--out", str(out)]) == 0
    printed = capsys.readouterr().out.splitlines()
    assert printed[0].split()[:4] == ["width", "grade", "n", "failed"]
    assert printed[1].split()[:4] == ["0.3", "20/40", "0", "3"]
    assert printed[3].split()[:4] == ["2.0", "20/40", "3", "0"]
    assert printed[-1].startswith("18 of 18 realisations, 6 failed (first: InvalidInputError: width 0.3")
    study = proppack.Study.read(out)
    assert study.complete and study.swept == ["width", "grade"]
    assert_rows_are_serial([dict(r, task=r["task"] - 6) for r in study.rows if r["width"] != 0.3])
    assert cli_main([*argv[:-1], "4,7", "--out", str(out)]) == 2
    assert "holds another study" in capsys.readouterr().err


@needs_scipy
def test_periodic_is_an_input_like_the_others(capsys):
    """periodic="y" reaches simulate, in the API and the CLI, and can be swept."""
    study = proppack.sweep(width=2.0, height=3.0, length=3.0, periodic=["none", "y"], seeds=[4], workers=1)
    assert [(r["periodic"], r["error"]) for r in study.rows] == [("none", None), ("y", None)]
    for row in study.rows:
        pack = proppack.simulate(width=2.0, height=3.0, length=3.0, periodic=row["periodic"], seed=4)
        assert row["spheres"] == pack.n
        assert bits(row["porosity_pack"]) == bits(proppack.analyze(pack)["porosity"]["pack"])
    # The two differ (the walls at y = 0 and 3 are gone), so the keyword arrived.
    assert study.rows[0]["porosity_pack"] != study.rows[1]["porosity_pack"]
    bad = proppack.sweep(width=2.0, height=3.0, length=3.0, periodic="xy", seeds=[4], workers=1)
    assert bad.rows[0]["error"].startswith("InvalidInputError: periodic \"xy\" is invalid")
    argv = ["--width", "2", "--height", "3", "--length", "3", "--periodic", "y", "--seeds", "4", "--workers", "1"]
    assert cli_main(argv) == 0
    assert "1 of 1 realisations" in capsys.readouterr().out


def test_without_scipy_the_summary_and_the_cli_name_the_install():
    # A fresh interpreter in which `import scipy` fails.
    code = (
        "import sys; sys.modules['scipy'] = None\n"
        "import proppack\n"
        "from proppack._sweep.cli import main\n"
        "study = proppack.sweep(width=2.0, height=3.0, length=3.0, seeds=2, workers=1)\n"
        "print(len(study.rows))\n"
        "try:\n"
        "    study.summary_rows()\n"
        "except ImportError as e:\n"
        "    print(e)\n"
        "print(main(['--width', '2', '--height', '3', '--length', '3', '--seeds', '1', '--workers', '1']))\n"
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    printed = run.stdout.splitlines()
    assert printed[0] == "2", run.stdout + run.stderr  # the rows need no scipy
    assert printed[1].startswith("a study's confidence intervals need scipy: pip install scipy")
    assert printed[2] == "2" and "error: a study's confidence intervals need scipy" in run.stderr



@needs_scipy
def test_cli_runs_on_a_dask_scheduler(tmp_path, dask_client, capsys):
    out = tmp_path / "study.csv"
    argv = ["--width", "2,3", "--grade", "20/40,40/70", "--height", "3", "--length", "3", "--seeds", "4,7,9"]
    assert cli_main([*argv, "--scheduler", dask_client.scheduler.address, "--out", str(out)]) == 0
    assert_rows_are_serial(proppack.Study.read(out).rows)
    assert cli_main([*argv, "--scheduler", dask_client.scheduler.address, "--workers", "2"]) == 2
    assert "--workers is for local processes" in capsys.readouterr().err
