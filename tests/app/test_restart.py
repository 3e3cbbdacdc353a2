"""A run resumed from its checkpoint ends bit for bit where
the uninterrupted run ends (coupled cases: fluid, structure with its Newmark history and the
coupling buffers); SIGINT and SIGTERM finish the step, write a checkpoint and exit 130/143
with the command that continues; a killed run (SIGTERM or SIGKILL) leaves only whole files
and resumes to the same result; the thread count does not change a coupled run."""

import json
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from run_checks import assert_same_run, assert_whole_files

from scenes import elastic_wedge, hydrostatic_plate
from warpsph.app.checkpoint import (
    CHECKPOINT_FILE,
    Checkpoint,
    CheckpointError,
    load_checkpoint,
    save_checkpoint,
)
from warpsph.app.cli import main
from warpsph.app.output import read_series
from warpsph.app.output.atomic import TEMP_PREFIX
from warpsph.app.params import scene_params
from warpsph.app.runner import run_case

HYDRO = ["dx=0.05", "t_end=0.3", "frame_dt=0.05", "series_dt=0.01"]  # 100 particles, 106 steps
EVERY = "0.02"
RUN_HYDRO = ["hydrostatic", "--quiet", "--threads", "1", "--checkpoint-every", EVERY]

SIGINT_AT_7 = """
import signal

from scenes import hydrostatic
from warpsph.app.params import defaults

NAME = "sigint-at-7"
PARAMS = dict(defaults(hydrostatic), dx=0.05, t_end=0.3, frame_dt=0.05, series_dt=0.01)


def build(params, device="cpu", threads=1):
    case = hydrostatic.build(params, device, threads)
    sim, step = case.sim, case.sim.step

    def step_then_signal():
        dt = step()
        if sim.step_count == 7:
            signal.raise_signal(signal.SIGINT)
        return dt

    sim.step = step_then_signal
    return case
"""


@pytest.fixture(scope="module")
def continuous(tmp_path_factory):
    """The tiny hydrostatic run, uninterrupted (final checkpoint at its end)."""
    out = tmp_path_factory.mktemp("continuous")
    assert main(["run", *RUN_HYDRO, "--out", str(out), "--set", *HYDRO]) == 0
    return out


class Killed(BaseException):
    """Stands for SIGKILL: the runner does nothing more (but its finally)."""


@pytest.mark.parametrize("scene,t_end", [(hydrostatic_plate, 0.02), (elastic_wedge, 0.00012)])
def test_resume_equals_continuous_coupled(scene, t_end, tmp_path):
    """Run A to t_end; run B, checkpointing at t_end/2, killed at 0.7 t_end (rows written
    after its checkpoint), resumed with another thread count: B ends as A, bit for bit."""
    params = scene_params(
        scene, [], {**scene.QUICK, "t_end": t_end, "frame_dt": t_end / 4, "series_dt": t_end / 20}
    )
    a, b = tmp_path / "a", tmp_path / "b"
    case = scene.build(params, threads=1)
    run_case(case, a, quiet=True, checkpoint_every=t_end / 2)
    case.stepper.close()

    case = scene.build(params, threads=1)
    stepper, step = case.stepper, case.stepper.step

    def step_or_die():
        if case.t > 0.7 * t_end:
            raise Killed
        return step()

    stepper.step = step_or_die
    with pytest.raises(Killed):
        run_case(case, b, quiet=True, checkpoint_every=t_end / 2)
    stepper.close()
    ckpt = load_checkpoint(b / CHECKPOINT_FILE)
    assert ckpt.t >= t_end / 2 and ckpt.runner["reason"] == "periodic"
    assert read_series(b)["t"][-1] > ckpt.t  # output after the checkpoint, to be dropped
    assert main(["run", "--resume", str(b), "--quiet", "--threads", "2"]) == 0
    assert_same_run(a, b)
    summary = json.loads((b / "summary.json").read_text())
    assert summary["status"] == "completed" and summary["resumed_from_t"] == ckpt.t


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGKILL])
def test_killed_run_leaves_whole_files_and_resumes_to_the_same_result(sig, continuous, tmp_path):
    out = tmp_path / "run"
    cmd = [sys.executable, "-m", "warpsph", "run", *RUN_HYDRO, "--out", str(out), "--set", *HYDRO]
    proc = subprocess.Popen(cmd, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while not (out / CHECKPOINT_FILE).exists():  # published whole by a rename
        assert proc.poll() is None and time.monotonic() < deadline, proc.stderr.read()
        time.sleep(0.005)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == (143 if sig == signal.SIGTERM else -signal.SIGKILL), err
    assert_whole_files(out)
    ckpt = load_checkpoint(out / CHECKPOINT_FILE)
    assert 0.0 < ckpt.t < 0.3
    if sig == signal.SIGTERM:
        assert "Traceback" not in err
        assert err.strip().splitlines()[-1] == (
            f"warpsph: interrupted (SIGTERM) at t = {ckpt.t:.6g} s; results and checkpoint "
            f"in {out}; continue with: warpsph run --resume {out}"
        )
        assert ckpt.runner["reason"] == "interrupted"
        assert not list(out.rglob(TEMP_PREFIX + "*"))
        summary = json.loads((out / "summary.json").read_text())
        assert summary["status"] == "interrupted" and summary["checkpoint"]["t"] == ckpt.t
    assert main(["run", "--resume", str(out), "--quiet", "--threads", "2"]) == 0
    assert_same_run(continuous, out)


def test_sigint_finishes_the_step_and_resumes_to_the_same_result(continuous, tmp_path, capsys):
    path = tmp_path / "sigint_at_7.py"
    path.write_text(SIGINT_AT_7)
    out = tmp_path / "run"
    rc = main(["run", str(path), "--out", str(out), "--quiet", "--checkpoint-every", EVERY])
    assert rc == 130
    ckpt = load_checkpoint(out / CHECKPOINT_FILE)
    assert ckpt.step == 7 and ckpt.runner["reason"] == "interrupted"  # the step finished
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [
        f"warpsph: interrupted (SIGINT) at t = {ckpt.t:.6g} s; results and checkpoint in "
        f"{out}; continue with: warpsph run --resume {out}"
    ]
    assert json.loads((out / "summary.json").read_text())["status"] == "interrupted"
    assert main(["run", "--resume", str(out), "--quiet"]) == 0
    assert_same_run(continuous, out)


def test_resume_changes_only_time_parameters(continuous, tmp_path, capsys):
    out = tmp_path / "run"
    shutil.copytree(continuous, out)
    end = load_checkpoint(out / CHECKPOINT_FILE)
    for args, needle in (
        (["--set", "dx=0.1"], "--resume cannot change dx (the state is the checkpoint's)"),
        ([], f"the checkpoint is at t = {end.t:.6g} s, t_end = 0.3 s: nothing to run"),
        (["--set", "t_end=0.2"], "nothing to run; valid: --set t_end=T with T > "),
        (["--out", str(tmp_path / "x")], "--out does not go with --resume"),
        (["dam-break"], "holds a run of 'hydrostatic', not 'dam-break'"),
    ):
        assert main(["run", "--resume", str(out), "--quiet", *args]) == 2
        err = capsys.readouterr().err.splitlines()
        assert len(err) == 1 and needle in err[0], err
    assert main(["run", "--resume", str(tmp_path / "none"), "--quiet"]) == 2
    assert "no checkpoint" in capsys.readouterr().err
    # extending the run: the rows up to the old end stay, the run goes on to the new one
    before = read_series(out)
    assert main(["run", "--resume", str(out), "--quiet", "--set", "t_end=0.35"]) == 0
    after = read_series(out)
    n = len(before["t"])
    assert np.array_equal(after["t"][:n], before["t"]) and after["t"][-1] >= 0.35 - 1e-12
    assert load_checkpoint(out / CHECKPOINT_FILE).step > end.step


def test_a_run_killed_after_its_last_checkpoint_resumes_to_its_end(continuous, tmp_path):
    """Killed after the checkpoint at its end time but before its summary (here: the summary
    and report removed), the run resumes, takes no step and writes what it had left."""
    out = tmp_path / "run"
    shutil.copytree(continuous, out)
    (out / "summary.json").unlink()
    shutil.rmtree(out / "plots", ignore_errors=True)
    end = load_checkpoint(out / CHECKPOINT_FILE)
    assert main(["run", "--resume", str(out), "--quiet"]) == 0
    assert_same_run(continuous, out)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "completed" and summary["n_steps"] == end.step
    assert summary["metrics"] == json.loads((continuous / "summary.json").read_text())["metrics"]
    assert main(["run", "--resume", str(out), "--quiet"]) == 2  # now it has completed


def test_resume_names_the_parameters_the_checkpoint_predates(continuous, tmp_path, capsys):
    """A checkpoint written before a scene gained a parameter resumes with the scene's
    default for it, and says so."""
    out = tmp_path / "run"
    shutil.copytree(continuous, out)
    ckpt = load_checkpoint(out / CHECKPOINT_FILE)
    del ckpt.params["limiter"]
    save_checkpoint(out / CHECKPOINT_FILE, ckpt)
    assert main(["run", "--resume", str(out), "--quiet", "--set", "t_end=0.35"]) == 0
    err = capsys.readouterr().err
    assert "the checkpoint predates limiter; resuming with the scene's limiter = 'vanleer'" in err


def test_coupled_run_is_thread_count_invariant():
    states = []
    for threads in (1, 2):
        case = elastic_wedge.build(
            scene_params(elastic_wedge, [], elastic_wedge.QUICK), threads=threads
        )
        for _ in range(4):
            case.stepper.step()
        states.append(case.stepper.get_state())
        case.stepper.close()
    one, two = states
    assert one.keys() == two.keys()
    for k in one:
        assert np.array_equal(one[k], two[k]), k


def test_checkpoint_file_round_trip_and_bad_files(tmp_path):
    state = {
        "p_x": np.arange(6, dtype=np.float32).reshape(2, 3),
        "p_pid": np.arange(2, dtype=np.int32),
        "t": 0.1 + 0.2,
        "step_count": 7,
    }
    ckpt = Checkpoint(
        "hydrostatic",
        {"dx": 0.05, "riemann": "exact"},
        state,
        {"next_row": 0.1 + 0.2},
        0.1 + 0.2,
        7,
    )
    back = load_checkpoint(save_checkpoint(tmp_path / CHECKPOINT_FILE, ckpt))
    assert (back.scene, back.params, back.runner, back.t, back.step) == (
        ckpt.scene,
        ckpt.params,
        ckpt.runner,
        ckpt.t,
        ckpt.step,
    )
    for k, v in state.items():
        assert np.array_equal(back.state[k], v) and back.state[k].dtype == np.asarray(v).dtype
    assert not list(tmp_path.glob(TEMP_PREFIX + "*"))
    (tmp_path / "bad.npz").write_bytes(b"not a checkpoint")
    with pytest.raises(CheckpointError, match="not a readable checkpoint"):
        load_checkpoint(tmp_path / "bad.npz")
    with pytest.raises(CheckpointError, match="no checkpoint"):
        load_checkpoint(tmp_path / "missing.npz")
