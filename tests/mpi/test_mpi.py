"""Distributed runs (``warpsph.parallel``) against the 1-rank run: each test launches
``mpiexec -n N python -m ...`` (or ``warpsph run --ranks N``) as a subprocess with a
timeout, so that a rank that hangs fails the test instead of the suite. Skipped without the
``mpi`` extra (``pip install -e ".[mpi]"``)."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("mpi4py", reason='needs the mpi extra: pip install -e ".[mpi]"')
from warpsph.parallel.mpi import MPIMissing, mpiexec  # noqa: E402

try:
    MPIEXEC = mpiexec()
except MPIMissing as e:  # pragma: no cover - the extra brings mpiexec
    pytest.skip(str(e), allow_module_level=True)

ROOT = Path(__file__).resolve().parents[2]
TIMEOUT = 240  # s: a run that takes longer hangs
STEPS = 30
DAM = ["dx=0.05"]  # 800 particles
TOLERANCE = 1e-4  # of each probe's range over the run: the sums in another order
MASS_DRIFT = 1e-7  # |M(t) − M(0)| / M(0): the round-off of float32 masses


def launch(args: list[str], ranks: int | None = None, **kw) -> subprocess.CompletedProcess:
    """``python ARGS`` (on ``ranks`` MPI ranks), in the repository, with a timeout."""
    cmd = [sys.executable, *args]
    if ranks is not None:
        cmd = [MPIEXEC, "-n", str(ranks), *cmd]
    env = {**os.environ, "PYTHONPATH": str(ROOT), **kw.pop("env", {})}
    return subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True,
                          timeout=TIMEOUT, **kw)


def steps(tmp_path: Path, scene: str, n: int, sets: list[str], ranks: int | None) -> dict:
    """The probes, fields and masses of ``n`` steps of ``scene`` (``tests.mpi.steps``)."""
    out = tmp_path / f"{scene}_{ranks or 1}.npz"
    done = launch(["-m", "tests.mpi.steps", scene, str(n), str(out), *sets], ranks)
    assert done.returncode == 0, done.stderr[-3000:]
    with np.load(out) as z:
        return dict(z)


@pytest.fixture(scope="module")
def dam_one(tmp_path_factory) -> dict:
    return steps(tmp_path_factory.mktemp("one"), "dam-break", STEPS, DAM, None)


def probe_deviation(one: dict, many: dict) -> np.ndarray:
    """Per probe, max |many − one| over the steps over the probe's range in the 1-rank run."""
    a, b = one["probes"], many["probes"]
    span = a.max(axis=0) - a.min(axis=0)
    return np.abs(b - a).max(axis=0) / np.where(span > 0.0, span, 1.0)


@pytest.mark.parametrize("ranks", [2, 3])
def test_dam_break_matches_one_rank(dam_one, tmp_path, ranks):
    many = steps(tmp_path, "dam-break", STEPS, DAM, ranks)
    assert list(many["keys"]) == list(dam_one["keys"])
    dev = probe_deviation(dam_one, many)
    assert (dev <= TOLERANCE).all(), dict(zip(many["keys"], dev, strict=True))
    assert np.array_equal(many["id"], dam_one["id"])
    assert np.abs(many["x"] - dam_one["x"]).max() <= TOLERANCE * 4.0  # the 4 m tank
    mass = many["total_mass"]
    assert np.abs(mass - mass[0]).max() <= MASS_DRIFT * mass[0]
    assert mass[0] == dam_one["total_mass"][0]


def test_particle_crossing_keeps_its_id_and_state():
    done = launch(["-m", "tests.mpi.crossing"], ranks=2)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    assert "crossing: ok" in done.stdout


def warpsph(*args: str, **kw) -> subprocess.CompletedProcess:
    return launch(["-m", "warpsph", *args], **kw)


def test_run_on_ranks_writes_one_folder(tmp_path):
    out = tmp_path / "run"
    done = warpsph("run", "dam-break", "--set", "dx=0.1", "t_end=0.02", "--ranks", "2",
                   "--threads", "1", "--quiet", "--out", str(out))
    assert done.returncode == 0, done.stderr[-3000:]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["ranks"] == 2
    assert summary["n_fluid"] == 200
    assert summary["status"] == "completed"
    assert done.stdout.count("dam-break:") == 1  # rank 0 reports


def test_a_failing_rank_stops_every_rank(tmp_path):
    done = warpsph("run", "tests/mpi/failing_scene.py", "--set", "dx=0.1", "t_end=0.5",
                   "--ranks", "2", "--threads", "1", "--quiet", "--out", str(tmp_path / "f"))
    assert done.returncode != 0
    assert "rank 1 fails on purpose" in done.stderr
    assert "rank 1 of 2 failed" in done.stderr


@pytest.mark.parametrize(
    "args, message",
    [
        (["--ranks", "0"], "--ranks must be >= 1, got 0"),
        (["--ranks", "3", "--set", "dx=1.0"], "3 ranks for 2 particles"),
    ],
)
def test_bad_rank_counts_exit_2(tmp_path, args, message):
    done = warpsph("run", "dam-break", "--threads", "1", "--quiet", "--out",
                   str(tmp_path / "bad"), *args)
    assert done.returncode == 2, done.stderr[-3000:]
    assert message in done.stderr



def test_the_memory_budget_is_shared_by_the_ranks(tmp_path):
    """Each rank builds the whole scene before it keeps its share: --max-memory, the run's,
    holds 1.5 of the 100 particles' estimate, which one rank takes and two ranks do not."""
    from warpsph.app.preflight import bytes_per_particle

    limit = str(int(1.5 * 100 * bytes_per_particle(1.5)))
    tiny = ["hydrostatic", "--set", "dx=0.05", "t_end=0.01", "--threads", "1", "--quiet",
            "--max-memory", limit]
    one = warpsph("run", *tiny, "--out", str(tmp_path / "one"))
    assert one.returncode == 0, one.stderr[-3000:]
    two = warpsph("run", *tiny, "--ranks", "2", "--out", str(tmp_path / "two"))
    assert two.returncode == 2, two.stderr[-3000:]
    assert "that --max-memory allows each of 2 ranks" in two.stderr
    assert "Traceback" not in two.stderr and not (tmp_path / "two" / "series.csv").exists()

def test_mpi_missing_exits_2_with_the_install_line(tmp_path):
    fake = tmp_path / "mpi4py"
    fake.mkdir()
    (fake / "__init__.py").write_text("raise ImportError('no MPI here')\n")
    env = {"PYTHONPATH": f"{tmp_path}{os.pathsep}{ROOT}"}
    done = warpsph("run", "dam-break", "--ranks", "2", "--out", str(tmp_path / "m"), env=env)
    assert done.returncode == 2
    assert 'pip install -e ".[mpi]"' in done.stderr


WEDGE = ["dx=0.01", "c0=2000"]  # 30 steps of about 7 µs: 0.2 ms of entry, the sensors wet
WEDGE_STEPS = 30
SENSORS = ("p_A", "p_B", "p_C", "p_D")
SENSOR_TOLERANCE = 1e-3  # of the range: see test_elastic_wedge_matches_one_rank


@pytest.fixture(scope="module")
def wedge_one(tmp_path_factory) -> dict:
    return steps(tmp_path_factory.mktemp("wedge"), "elastic-wedge", WEDGE_STEPS, WEDGE, None)


@pytest.mark.parametrize("ranks", [2, 3])
def test_elastic_wedge_matches_one_rank(wedge_one, tmp_path, ranks):
    """The coupled wedge on 2 and 3 ranks (the structure on rank 0, its wet surface
    broadcast) against 1 rank: the forces, the load, the energies and the deflection within 1e-4 of
    their range. The point sensors (the mean of the 6 particles nearest to a point, eq 18)
    jump where a particle enters or leaves the sample at a sensor that is getting wet,
    by up to a sixth of a particle's pressure: for them 1e-3."""
    one, many = wedge_one, steps(tmp_path, "elastic-wedge", WEDGE_STEPS, WEDGE, ranks)
    dev = dict(zip(many["keys"], probe_deviation(one, many), strict=True))
    assert max(v for k, v in dev.items() if k not in SENSORS) <= TOLERANCE, dev
    assert max(dev[k] for k in SENSORS) <= SENSOR_TOLERANCE, dev
    assert np.ptp(one["probes"][:, list(one["keys"]).index("F_y")]) > 0.0  # it hit the water
    mass = many["total_mass"]
    assert np.abs(mass - mass[0]).max() <= MASS_DRIFT * mass[0]


def series(path: Path) -> np.ndarray:
    return np.loadtxt(path / "series.csv", delimiter=",", skiprows=1)


@pytest.mark.parametrize("first, then", [(2, 1), (1, 3)])
def test_resume_on_another_rank_count(tmp_path, first, then):
    """A checkpoint written on ``first`` ranks continues on ``then`` ranks, within the
    1-vs-N tolerance of the uninterrupted 1-rank run."""
    run = ["run", "dam-break", "--threads", "1", "--quiet", "--set", "dx=0.1"]
    whole, cut = tmp_path / "whole", tmp_path / "cut"
    done = warpsph(*run, "t_end=0.04", "--out", str(whole))
    assert done.returncode == 0, done.stderr[-3000:]
    done = warpsph(*run, "t_end=0.02", "--checkpoint-every", "0.01", "--out", str(cut),
                   "--ranks", str(first))
    assert done.returncode == 0, done.stderr[-3000:]
    done = warpsph("run", "--resume", str(cut), "--set", "t_end=0.04", "--threads", "1",
                   "--quiet", "--ranks", str(then))
    assert done.returncode == 0, done.stderr[-3000:]
    a, b = series(whole), series(cut)
    assert a.shape == b.shape
    span = np.ptp(a, axis=0)
    assert (np.abs(b - a).max(axis=0) <= TOLERANCE * np.where(span > 0, span, 1.0)).all()
    summary = json.loads((cut / "summary.json").read_text())
    assert summary["ranks"] == then and summary["resumed_from_t"] > 0.0


def test_a_run_on_ranks_killed_resumes_on_ranks(tmp_path):
    """``mpiexec`` and its 2 ranks killed with SIGKILL once a second checkpoint is written:
    every file whole, and the run resumed on 2 ranks ends within the 1-vs-N tolerance of the
    uninterrupted 1-rank run, with no temporary file left."""
    import signal
    import time

    sys.path.insert(0, str(ROOT / "tests" / "app"))
    from run_checks import assert_whole_files, temporary_files

    from warpsph.app.checkpoint import CHECKPOINT_FILE, load_checkpoint

    run = ["run", "dam-break", "--threads", "1", "--quiet", "--set", "dx=0.1", "t_end=0.5"]
    whole, cut = tmp_path / "whole", tmp_path / "cut"
    done = warpsph(*run, "--out", str(whole))
    assert done.returncode == 0, done.stderr[-3000:]
    cmd = [MPIEXEC, "-n", "2", sys.executable, "-m", "warpsph", *run, "--checkpoint-every",
           "0.01", "--out", str(cut)]
    proc = subprocess.Popen(cmd, cwd=ROOT, env={**os.environ, "PYTHONPATH": str(ROOT)},
                            start_new_session=True, stderr=subprocess.DEVNULL)
    ckpt, deadline = cut / CHECKPOINT_FILE, time.monotonic() + TIMEOUT
    while not (ckpt.exists() and load_checkpoint(ckpt).t >= 0.02 - 1e-9):
        assert proc.poll() is None and time.monotonic() < deadline, "no second checkpoint"
        time.sleep(0.01)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait(timeout=60)
    assert proc.returncode == -signal.SIGKILL and load_checkpoint(ckpt).t < 0.5
    assert_whole_files(cut)
    done = warpsph("run", "--resume", str(cut), "--threads", "1", "--quiet", "--ranks", "2")
    assert done.returncode == 0, done.stderr[-3000:]
    assert not temporary_files(cut)
    a, b = series(whole), series(cut)
    assert a.shape == b.shape
    span = np.ptp(a, axis=0)
    assert (np.abs(b - a).max(axis=0) <= TOLERANCE * np.where(span > 0, span, 1.0)).all()


def test_frames_in_pieces_are_the_gathered_frames(tmp_path):
    """``pieces=true`` on 2 ranks: each frame a ``.pvtp`` over one piece a rank, each piece
    that rank's own particles (ids apart), which VTK's parallel reader opens as the frame
    that the gathered run writes, to the bit once ordered by id."""
    from warpsph.app.output import read_pvd
    from warpsph.app.output.pieces import pieces_of, read_frame

    run = ["run", "dam-break", "--threads", "1", "--quiet", "--ranks", "2", "--set", "dx=0.1",
           "t_end=0.04", "frame_dt=0.01"]
    gathered, pieces = tmp_path / "gathered", tmp_path / "pieces"
    for out, sets in ((gathered, []), (pieces, ["pieces=true"])):
        done = warpsph(*run, *sets, "--out", str(out))
        assert done.returncode == 0, done.stderr[-3000:]
    frames, whole = read_pvd(pieces / "fluid.pvd"), read_pvd(gathered / "fluid.pvd")
    assert len(frames) == len(whole) == 5 and all(f.endswith(".pvtp") for _, f in frames)
    for (t, frame), (t_whole, file) in zip(frames, whole, strict=True):
        parts = [read_frame(p) for p in pieces_of(pieces / frame)]
        ids = np.concatenate([np.asarray(p["id"]) for p in parts])
        assert len(parts) == 2 and min(p.n_points for p in parts) > 0
        assert np.array_equal(np.sort(ids), np.arange(len(ids)))
        a, b = read_frame(pieces / frame), read_frame(gathered / file)
        order = np.argsort(np.asarray(a["id"]))
        assert t == t_whole and np.array_equal(np.asarray(a.points)[order], b.points)
        for name in b.point_data.keys():
            assert np.array_equal(np.asarray(a[name])[order], b[name]), name
