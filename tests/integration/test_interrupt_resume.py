"""Interrupt a real run (SIGINT, SIGTERM, SIGKILL) and resume it: nothing is lost, and the resumed
run ends *exactly* where an uninterrupted run ends (issue 7's acceptance criterion).

The interrupted runs are separate processes started through the CLI
(``phasefront run SCENE.toml --out DIR``, see :func:`_cli`); the reference is an uninterrupted run of
the same scene file. Histories are compared bit-for-bit (``history.csv`` stores ``repr`` floats),
and so are the frame lists of the ``.pvd`` collections and the frames' field arrays.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from phasefront.io.checkpoint import load_checkpoint
from phasefront.io.history import read_history
from phasefront.io.pvd import read_pvd
from phasefront.result import HISTORY_COLUMNS

pytestmark = pytest.mark.timeout(300)

ROOT = Path(__file__).resolve().parents[2]

#: A 1D frictionless column with a little heterogeneity, VTK frames and periodic checkpoints:
#: about 4–8 s on this machine, long enough to be interrupted in the middle.
SCENE = """\
[geometry]
height = 0.05
elements = 500

[ram]
velocity = 0.001

[heterogeneity]
amplitude = 20.0
seed = 7

[numerics]
checkpoint_every = 40

[output]
vtk = true
every = 2.0
"""


#: How to start the CLI in a fresh interpreter: ``python -m phasefront.cli`` once the package has
#: a ``cli/__main__.py``; until then the entry point ``phasefront.cli:main`` (what the
#: ``phasefront`` console script runs) called the same way.
_MAIN = "import sys; from phasefront.cli import main; sys.exit(main())"


def _cli() -> list[str]:
    if (ROOT / "src" / "phasefront" / "cli" / "__main__.py").exists():
        return [sys.executable, "-m", "phasefront.cli"]
    return [sys.executable, "-c", _MAIN]


def _cli_available() -> bool:
    proc = subprocess.run([*_cli(), "run", "--help"], capture_output=True, text=True, cwd=ROOT,
                          env=_env(), timeout=60)
    return proc.returncode == 0


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT / "src") + os.pathsep + env.get("PYTHONPATH", "")
    return env


def _start(scene: Path, out: Path, resume: bool = False) -> subprocess.Popen[str]:
    cmd = [*_cli(), "run", str(scene), "--out", str(out), "--no-progress"]
    if resume:
        cmd.append("--resume")
    return subprocess.Popen(cmd, cwd=ROOT, env=_env(), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


def _wait_for_rows(out: Path, proc: subprocess.Popen[str], seconds: float) -> None:
    """Wait until the run is stepping (history.csv exists), then ``seconds`` more."""
    deadline = time.monotonic() + 60.0
    while not (out / "history.csv").exists():
        assert proc.poll() is None, f"run ended before it started stepping: {proc.communicate()}"
        assert time.monotonic() < deadline, "the run never wrote history.csv"
        time.sleep(0.05)
    time.sleep(seconds)
    assert proc.poll() is None, "the run finished before it could be interrupted: make it longer"


def _frames(out: Path) -> list[tuple[float, str]]:
    listed = read_pvd(out / "frames.pvd")
    for t, p in listed:
        assert p.is_file(), f"{out / 'frames.pvd'} lists a missing frame {p.name} (t = {t})"
    times = [t for t, _ in listed]
    assert all(b > a for a, b in zip(times, times[1:])), "frame times must increase"
    return [(t, p.name) for t, p in listed]


def _assert_valid_prefix(out: Path, reference: dict[str, np.ndarray], killed: bool = False) -> int:
    """The partial run's files are valid and its history is a bit-exact prefix of the
    reference; returns the number of rows. After a signal the history holds every step up to
    the last frame; after SIGKILL it may lag the frames by its flush interval (≈ 2 s)."""
    h = read_history(out / "history.csv")
    assert list(h) == list(HISTORY_COLUMNS)
    n = h["time"].size
    assert n >= 2, "the interrupted run should have completed some steps"
    assert n < reference["time"].size
    for k in h:
        assert np.all(np.isfinite(h[k])), f"history column {k} holds non-finite values"
        assert np.array_equal(h[k], reference[k][:n]), f"history column {k} differs from the " \
                                                       f"uninterrupted run before the interruption"
    frames = _frames(out)
    if not killed:
        assert frames[-1][0] <= h["time"][-1]
    return n


@pytest.fixture(scope="module")
def cli() -> None:
    if not _cli_available():
        pytest.skip("'phasefront run' is not available yet")


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory, cli: None) -> tuple[Path, Path]:
    """The scene file and the directory of its uninterrupted run (also a CLI process)."""
    base = tmp_path_factory.mktemp("resume")
    scene = base / "scene.toml"
    scene.write_text(SCENE)
    out = base / "reference"
    proc = _start(scene, out)
    stdout, stderr = proc.communicate(timeout=200)
    assert proc.returncode == 0, stderr
    assert json.loads((out / "summary.json").read_text())["stop_reason"] == "completed"
    return scene, out


def _assert_resumed_equals_reference(out: Path, ref: Path) -> None:
    a, b = read_history(ref / "history.csv"), read_history(out / "history.csv")
    assert list(a) == list(b)
    for k in a:
        assert np.array_equal(a[k], b[k]), f"history column {k} differs after resume"
    assert _frames(out) == _frames(ref)
    import meshio

    for (_, name_a), (_, name_b) in zip(_frames(ref)[-3:], _frames(out)[-3:]):
        ma, mb = meshio.read(ref / name_a), meshio.read(out / name_b)
        for field in ma.point_data:
            assert np.array_equal(ma.point_data[field], mb.point_data[field]), field
    sa = json.loads((ref / "summary.json").read_text())
    sb = json.loads((out / "summary.json").read_text())
    for key in ("stop_reason", "final_alpha", "final_ram_pressure", "plateau_pressure",
                "steps_accepted", "steps_rejected", "steps_failures", "nucleation_events"):
        assert sa[key] == sb[key], key


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_interrupt_then_resume_ends_exactly_where_an_uninterrupted_run_ends(
        tmp_path: Path, reference: tuple[Path, Path], signum: int) -> None:
    scene, ref = reference
    ref_history = read_history(ref / "history.csv")
    out = tmp_path / "run"
    proc = _start(scene, out)
    _wait_for_rows(out, proc, 1.0)
    sent = time.monotonic()
    proc.send_signal(signum)
    _, stderr = proc.communicate(timeout=60)
    latency = time.monotonic() - sent
    assert proc.returncode == 130, f"an interrupted run exits with 130; got {proc.returncode}: " \
                                   f"{stderr}"
    assert "Traceback" not in stderr
    assert latency < 10.0, f"took {latency:.1f} s to stop after the signal"

    n = _assert_valid_prefix(out, ref_history)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["stop_reason"] == "interrupted"
    # The checkpoint is written at the interruption, not only every checkpoint_every steps.
    _, meta = load_checkpoint(out / "checkpoint.npz")
    assert meta["step"] == n - 1
    assert len(meta["history_columns"]) == len(HISTORY_COLUMNS)

    proc = _start(scene, out, resume=True)
    _, stderr = proc.communicate(timeout=200)
    assert proc.returncode == 0, stderr
    _assert_resumed_equals_reference(out, ref)


def test_killed_run_resumes_exactly_from_an_older_checkpoint(
        tmp_path: Path, reference: tuple[Path, Path]) -> None:
    """SIGKILL gives no chance to write anything: the files on disk are whatever the last atomic
    writes left — still valid — and the last periodic checkpoint is older than the kill."""
    scene, ref = reference
    ref_history = read_history(ref / "history.csv")
    out = tmp_path / "run"
    proc = _start(scene, out)
    deadline = time.monotonic() + 120.0
    while not (out / "checkpoint.npz").exists():  # the first periodic checkpoint (40 steps)
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline
        time.sleep(0.05)
    time.sleep(0.5)
    assert proc.poll() is None, "the run finished before it could be killed"
    proc.kill()
    proc.communicate(timeout=60)
    assert proc.returncode == -signal.SIGKILL

    _assert_valid_prefix(out, ref_history, killed=True)
    _, meta = load_checkpoint(out / "checkpoint.npz")
    assert meta["step"] % 40 == 0 and meta["step"] > 0

    proc = _start(scene, out, resume=True)
    _, stderr = proc.communicate(timeout=200)
    assert proc.returncode == 0, stderr
    _assert_resumed_equals_reference(out, ref)


def test_resume_refuses_a_different_scene(tmp_path: Path, reference: tuple[Path, Path]) -> None:
    import phasefront as pf
    from phasefront.errors import SceneError
    from phasefront.scenes import Scene

    _, ref = reference
    out = tmp_path / "run"
    out.mkdir()
    for name in ("checkpoint.npz", "history.csv", "scene.toml"):
        (out / name).write_bytes((ref / name).read_bytes())
    other = Scene.from_toml(ref / "scene.toml").replace({"heterogeneity.seed": 8})
    with pytest.raises(SceneError, match=r"^output\.directory: .*different scene"):
        pf.run(other, resume=True, directory=out)
    with pytest.raises(SceneError, match=r"^output\.directory: nothing to resume"):
        pf.run(other, resume=True, directory=tmp_path / "empty")
