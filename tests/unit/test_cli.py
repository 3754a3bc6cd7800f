"""``phasefront run / validate / render / demo`` and the top-level parser."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import phasefront as pf
from phasefront.cli import build_parser, command_modules, main
from phasefront.scenes.docs import key_rows

SCENES = Path(__file__).resolve().parents[2] / "scenes"

SMALL = """\
[geometry]
height = 0.2
elements = 150
diameter = 0.05
[walls]
friction = 0.15
[ram]
velocity = 0.001
stroke = 0.006
[output]
every = 1.0
"""


@pytest.fixture
def small_scene(tmp_path: Path) -> Path:
    p = tmp_path / "small.toml"
    p.write_text(SMALL)
    return p


def _subcommands() -> list[str]:
    parser = build_parser()
    action = next(a for a in parser._actions if a.dest == "command")
    return list(action.choices)  # type: ignore[arg-type]


def test_top_level_help_lists_commands(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    for name in ("run", "validate", "render", "maxwell", "demo"):
        assert f"    {name}" in out
    assert "examples:" in out


@pytest.mark.parametrize("name", ["run", "validate", "render", "demo"])
def test_each_subcommand_help_has_description_and_example(
        name: str, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        main([name, "--help"])
    out = capsys.readouterr().out
    assert "examples:" in out and f"phasefront {name}" in out.split("examples:")[1]


def test_sweep_registered_only_if_present() -> None:
    import importlib.util

    present = importlib.util.find_spec("phasefront.cli.sweep_cmd") is not None
    assert ("sweep_cmd" in command_modules()) == present
    assert ("sweep" in _subcommands()) == present


def test_run_writes_the_run_directory(small_scene: Path, tmp_path: Path,
                                      capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "run"
    assert main(["run", str(small_scene), "--out", str(out), "--no-progress", "--vtk",
                 "--plots"]) == 0
    std = capsys.readouterr()
    for name in ("scene.toml", "history.csv", "summary.json", "checkpoint.npz", "frames.pvd",
                 "pressure_displacement.png", "spacetime.png", "front.png", "profiles.png"):
        assert (out / name).exists(), name
        assert str(out / name) in std.out
    summary = json.loads((out / "summary.json").read_text())
    assert summary["stop_reason"] == "completed" and "stop reason: completed" in std.out
    assert f"{summary['p_t']:.6g}" in std.out
    assert "phasefront: nucleation at t = " in std.err  # the logger, at INFO, on stderr
    assert "phasefront: stopped: completed" in std.err
    assert pf.Scene.from_toml(out / "scene.toml") == pf.Scene.from_toml(small_scene).replace(
        {"output.vtk": True, "output.plots": True})

    # render the frames: PNG of the last one and a GIF
    assert main(["render", str(out), "--max-frames", "3", "--size", "160", "120"]) == 0
    png, gif = out / "frames_density.png", out / "frames_density.gif"
    assert png.read_bytes()[:4] == b"\x89PNG" and gif.read_bytes()[:3] == b"GIF"


def test_run_default_directory_is_out_scene_stem(small_scene: Path, monkeypatch: pytest.MonkeyPatch,
                                                 tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.chdir(tmp_path)
    assert main(["-q", "run", str(small_scene)]) == 0
    assert (tmp_path / "out" / "small" / "history.csv").exists()
    assert "nucleation" not in capsys.readouterr().err  # --quiet


def test_validate_ok_prints_resolved_scene(small_scene: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["validate", str(small_scene)]) == 0
    out = capsys.readouterr().out
    assert out.startswith(f"OK: {small_scene}\n")
    import tomllib

    resolved = tomllib.loads(out.split("\n", 1)[1])
    assert pf.Scene.from_dict(resolved) == pf.Scene.from_toml(small_scene)
    assert resolved["material"]["viscosity"] == 200.0  # defaults filled in


def test_validate_keys_lists_every_key(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["validate", "--keys"]) == 0
    out = capsys.readouterr().out
    rows = key_rows()
    assert len(out.strip().splitlines()) == len(rows)
    for key, default, unit, _ in rows:
        assert key in out
    assert "material.viscosity" in out and "Pa·s" in out
    assert main(["validate", "--keys", "--markdown"]) == 0
    md = capsys.readouterr().out
    assert md.startswith("| key | default | unit | meaning |") and "`walls.friction`" in md


@pytest.mark.parametrize("content, argv_tail, match", [
    ("[material]\nviscosity = -1\n", ["validate"], "material.viscosity: must be > 0, got -1"),
    ("[materal]\n", ["validate"], "materal: unknown section"),
    ("[walls]\nfriction = 0.2\n", ["run"], "walls.friction: wall friction needs the cross-section"),
    ("[geometry\n", ["validate"], "not valid TOML"),
    (None, ["validate"], "scene file not found"),
    (None, ["run"], "scene file not found"),
    (None, ["render"], "frames.pvd not found"),
])
def test_user_errors_one_line_exit_2(content: str | None, argv_tail: list[str], match: str,
                                     tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    target = tmp_path / "s.toml"
    if content is not None:
        target.write_text(content)
    arg = str(tmp_path) if argv_tail == ["render"] else str(target)
    assert main([*argv_tail, arg]) == 2
    err = capsys.readouterr().err
    assert err.startswith("phasefront: error: ") and match in err
    assert err.count("\n") == 1 and "Traceback" not in err


def test_no_command_prints_help_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert main([]) == 2
    assert "COMMAND" in capsys.readouterr().err
