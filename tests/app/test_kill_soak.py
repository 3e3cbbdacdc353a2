"""Runs killed with SIGKILL and resumed with ``warpsph run --resume``: a kill halfway
through a checkpoint write leaves the previous checkpoint, which the resume finds; in the
slow suite the elastic wedge and the elastic gate, each killed at random moments (seeded)
and resumed every time, end as the uninterrupted run, bit for bit, every output file whole
after every kill.

A run on ranks killed and resumed on ranks: ``tests/mpi/test_mpi.py``.
"""

import signal
import time
from pathlib import Path

import numpy as np
import pytest
from run_checks import (
    assert_same_run,
    assert_whole_files,
    start_run,
    temporary_files,
)

from warpsph.app.checkpoint import CHECKPOINT_FILE, CheckpointError, load_checkpoint
from warpsph.app.cli import main

OPTIONS = ["--quiet", "--threads", "1"]
HYDRO = ["dx=0.05", "t_end=0.2", "frame_dt=0.05", "series_dt=0.01"]  # 100 particles
WAIT_S = 180.0  # the longest wait for a child's next checkpoint


def wait_for(what, proc, deadline: float) -> None:
    """Poll until ``what()`` holds; the child must still run."""
    while not what():
        if proc.poll() is not None:
            raise AssertionError(f"the run ended ({proc.returncode}): {proc.stderr.read()}")
        assert time.monotonic() < deadline, "no progress"
        time.sleep(0.005)


def kill(proc) -> None:
    proc.send_signal(signal.SIGKILL)
    proc.communicate(timeout=60)
    assert proc.returncode == -signal.SIGKILL


def kill_in_checkpoint_write(args: list[str], out: Path, at: int) -> float:
    """Start ``warpsph run ARGS``, kill it halfway through its ``at``-th checkpoint write:
    the half-written temporary file is left, not a checkpoint, and ``checkpoint.npz`` is the
    one before it, whole. Returns that checkpoint's time."""
    marker = out.parent / f"{out.name}.writing"
    proc = start_run(args, hang_at=at, marker=marker)
    wait_for(marker.exists, proc, time.monotonic() + WAIT_S)
    kill(proc)
    marker.unlink()
    (tmp,) = temporary_files(out)
    assert tmp.name.endswith(CHECKPOINT_FILE)
    with pytest.raises(CheckpointError, match="not a readable checkpoint"):
        load_checkpoint(tmp)
    assert_whole_files(out)
    return load_checkpoint(out / CHECKPOINT_FILE).t


def test_kill_in_a_checkpoint_write_resumes_from_the_one_before(tmp_path):
    """Hydrostatic, checkpoints every 0.02 s: killed halfway through the third, the run
    resumes from the second (t = 0.04 s) and ends as the uninterrupted one."""
    ref, out = tmp_path / "ref", tmp_path / "run"
    every = ["--checkpoint-every", "0.02"]
    assert main(["run", "hydrostatic", *OPTIONS, *every, "--out", str(ref), "--set", *HYDRO]) == 0
    args = ["run", "hydrostatic", *OPTIONS, *every, "--out", str(out), "--set", *HYDRO]
    t = kill_in_checkpoint_write(args, out, at=3)
    assert t == pytest.approx(0.04, abs=0.01)
    assert main(["run", "--resume", str(out), *OPTIONS]) == 0
    assert_same_run(ref, out)
    assert not temporary_files(out)


SOAK = {  # coarse runs of 125–170 steps, a checkpoint every few steps
    "elastic-wedge": (
        [
            "dx=0.01",
            "c0=2000",
            "tank_width=0.9",
            "tank_depth=0.6",
            "t_end=0.0012",
            "frame_dt=0.0001",
            "series_dt=0.00001",
        ],
        "0.00002",
    ),
    "elastic-gate": (
        ["dx=0.0024", "n_elements=10", "t_end=0.015", "frame_dt=0.0025", "series_dt=0.0005"],
        "0.0004",
    ),
}
KILLS = 6  # at random moments, after the kill in a checkpoint write
LONGEST_DELAY_S = 1.0  # a kill comes this long at most after the child's first checkpoint


@pytest.mark.slow
@pytest.mark.parametrize("scene", SOAK)
def test_random_kills_resume_to_the_uninterrupted_run(scene, tmp_path):
    """The run is killed halfway through its third checkpoint write, then, resumed each
    time, KILLS times at a random delay after the resumed run's first new checkpoint;
    after every kill every file is whole and the checkpoint loads; the last resume runs to
    the end, and the run equals the uninterrupted one bit for bit."""
    params, every = SOAK[scene]
    ref, out = tmp_path / "ref", tmp_path / "run"
    run = ["run", scene, *OPTIONS, "--checkpoint-every", every, "--set", *params]
    assert main([*run, "--out", str(ref)]) == 0
    t0 = kill_in_checkpoint_write([*run, "--out", str(out)], out, at=3)
    points = [f"in checkpoint write 3 (resumes from t = {t0:.4g} s)"]
    rng = np.random.default_rng(20240)
    in_write = 0
    for _ in range(KILLS):
        before = load_checkpoint(out / CHECKPOINT_FILE)
        inode = (out / CHECKPOINT_FILE).stat().st_ino
        proc = start_run(["run", "--resume", str(out), *OPTIONS])
        wait_for(
            lambda: (out / CHECKPOINT_FILE).stat().st_ino != inode,  # noqa: B023
            proc,
            time.monotonic() + WAIT_S,
        )
        delay = float(rng.uniform(0.0, LONGEST_DELAY_S))
        time.sleep(delay)
        assert proc.poll() is None, "the run ended before its kill: shorten the delays"
        kill(proc)
        t_end = float(next(p for p in params if p.startswith("t_end=")).partition("=")[2])
        assert load_checkpoint(out / CHECKPOINT_FILE).t < t_end, "the kills reach the end"
        in_write += bool(temporary_files(out))
        assert_whole_files(out)
        after = load_checkpoint(out / CHECKPOINT_FILE)
        assert after.step > before.step
        points.append(
            f"{delay:.2f} s after the first new checkpoint: steps {before.step} -> {after.step}"
            f", t = {after.t:.4g} s" + (", a temporary file left" if temporary_files(out) else "")
        )
    assert main(["run", "--resume", str(out), *OPTIONS]) == 0
    assert_same_run(ref, out)
    assert_whole_files(out)
    assert not temporary_files(out)
    left = f"{in_write} of the random kills left a temporary file"
    print(f"{scene}: killed {len(points)} times ({left}):", *points, sep="\n  ")
