"""Unit tests for phasefront.io: atomic writes, histories, VTU/PVD, checkpoints, summaries."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from phasefront.io import (
    HistoryWriter,
    PvdWriter,
    atomic_path,
    atomic_write_bytes,
    atomic_write_text,
    load_checkpoint,
    pad3,
    read_frame,
    read_history,
    read_pvd,
    save_checkpoint,
    write_frame,
    write_summary,
)

os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")


# ---------------------------------------------------------------- meshes used below
def line_mesh(n: int = 6) -> tuple[np.ndarray, list]:
    x = np.linspace(0.0, 0.3, n)[:, None]  # (n, 1): a column, m
    return x, [("line", np.c_[np.arange(n - 1), np.arange(1, n)])]


def quad_mesh(nx: int = 4, ny: int = 3) -> tuple[np.ndarray, list]:
    X, Y = np.meshgrid(np.linspace(0, 1, nx + 1), np.linspace(0, 2, ny + 1), indexing="ij")
    idx = np.arange((nx + 1) * (ny + 1)).reshape(nx + 1, ny + 1)
    quads = np.c_[idx[:-1, :-1].ravel(), idx[1:, :-1].ravel(), idx[1:, 1:].ravel(),
                  idx[:-1, 1:].ravel()]
    return np.c_[X.ravel(), Y.ravel()], [("quad", quads)]


def triangle_mesh() -> tuple[np.ndarray, list]:
    pts = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    return pts, [("triangle", np.array([[0, 1, 2], [0, 2, 3]]))]


MESHES = {"line": line_mesh, "quad": quad_mesh, "triangle": triangle_mesh}


# ---------------------------------------------------------------- atomic
class Boom(RuntimeError):
    pass


def test_atomic_write_replaces_content(tmp_path: Path) -> None:
    p = tmp_path / "sub" / "a.txt"
    atomic_write_text(p, "one\n")
    atomic_write_bytes(p, b"two\n")
    assert p.read_bytes() == b"two\n"
    assert [f.name for f in p.parent.iterdir()] == ["a.txt"]


def test_atomic_path_keeps_old_file_when_writer_raises_midway(tmp_path: Path) -> None:
    p = tmp_path / "frame.vtu"
    p.write_text("old content")
    with pytest.raises(Boom):
        with atomic_path(p) as tmp:
            assert tmp.parent == p.parent and tmp.suffix == ".vtu" and tmp != p
            with open(tmp, "w") as fh:
                fh.write("half of the new cont")
                fh.flush()
                raise Boom
    assert p.read_text() == "old content"
    assert sorted(f.name for f in tmp_path.iterdir()) == ["frame.vtu"]  # temporary removed


def test_atomic_path_without_writing_raises_and_keeps_old(tmp_path: Path) -> None:
    p = tmp_path / "x.txt"
    p.write_text("old")
    with pytest.raises(FileNotFoundError, match="nothing was written"):
        with atomic_path(p):
            pass
    assert p.read_text() == "old"


# ---------------------------------------------------------------- history
def test_history_round_trip_is_exact(tmp_path: Path) -> None:
    rng = np.random.default_rng(7)
    values = rng.standard_normal((50, 3)) * 10.0 ** rng.integers(-300, 300, (50, 3))
    values[0] = [np.nan, np.inf, -np.inf]
    values[1] = [5e-324, -0.0, 1 / 3]
    h = HistoryWriter(tmp_path / "h.csv", ["t", "front", "energy"])
    for i, row in enumerate(values):
        h.append(dict(zip(h.columns, row)) if i % 2 else row)
    h.flush()
    data = read_history(tmp_path / "h.csv")
    assert list(data) == ["t", "front", "energy"]
    for j, name in enumerate(data):
        got, want = data[name], values[:, j]
        assert got.dtype == np.float64
        assert got.tobytes() == want.tobytes(), name  # bit-exact, incl. -0.0 and subnormals
    assert (tmp_path / "h.csv").read_text().splitlines()[0] == "t,front,energy"


def test_history_rejects_bad_rows(tmp_path: Path) -> None:
    h = HistoryWriter(tmp_path / "h.csv", ["a", "b"])
    with pytest.raises(ValueError, match="expected 2 values"):
        h.append([1.0])
    with pytest.raises(ValueError, match=r"missing columns \['b'\]"):
        h.append({"a": 1.0})
    with pytest.raises(ValueError, match="unique"):
        HistoryWriter(tmp_path / "x.csv", ["a", "a"])


def test_history_flush_is_whole_file_and_resume_drops_later_rows(tmp_path: Path) -> None:
    p = tmp_path / "h.csv"
    h = HistoryWriter(p, ["t", "x"])
    h.flush()
    assert read_history(p)["t"].shape == (0,)
    for k in range(5):
        h.append([0.1 * k, k])
        h.flush()
    r = HistoryWriter.resume(p, time_column="t", after_time=0.2)
    assert len(r) == 2
    r.append([0.25, 9.0])
    r.flush()
    np.testing.assert_array_equal(read_history(p)["x"], [0.0, 1.0, 9.0])


# ---------------------------------------------------------------- vtu / pvd
def test_pad3() -> None:
    assert pad3(np.ones(4)).shape == (4, 3)
    np.testing.assert_array_equal(pad3(np.array([[1.0, 2.0]])), [[1.0, 2.0, 0.0]])
    with pytest.raises(ValueError):
        pad3(np.ones((2, 4)))


@pytest.mark.parametrize("kind", list(MESHES))
def test_write_frame_pads_points_and_vectors(tmp_path: Path, kind: str) -> None:
    import pyvista as pv

    pts, cells = MESHES[kind]()
    n = len(pts)
    n_cells = len(cells[0][1])
    vec = np.c_[pts[:, 0], -pts[:, 0]]
    p = write_frame(tmp_path / f"{kind}.vtu", pts, cells,
                    point_data={"density": pts[:, 0] + 1.0, "velocity": vec},
                    cell_data={"phase": np.linspace(0, 1, n_cells)})
    m = read_frame(p)
    assert m.points.shape == (n, 3)
    np.testing.assert_array_equal(m.points[:, : pts.shape[1]], pts)
    assert np.all(m.points[:, pts.shape[1]:] == 0.0)
    assert m.point_data["velocity"].shape == (n, 3)
    grid = pv.read(p)
    assert grid.n_points == n and grid.n_cells == n_cells
    assert grid.points.shape == (n, 3)
    np.testing.assert_allclose(grid.point_data["density"], pts[:, 0] + 1.0)
    assert grid.cell_data["phase"].shape == (n_cells,)


def test_write_frame_validates_cells(tmp_path: Path) -> None:
    pts, _ = quad_mesh()
    with pytest.raises(ValueError, match="point indices"):
        write_frame(tmp_path / "bad.vtu", pts, [("triangle", np.array([[0, 1, 999]]))])
    with pytest.raises(ValueError, match="has 4 nodes"):
        write_frame(tmp_path / "bad.vtu", pts, [("quad", np.array([[0, 1, 2]]))])
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize("kind", list(MESHES))
def test_pvd_lists_existing_frames_readable_by_meshio_and_pyvista(tmp_path: Path,
                                                                  kind: str) -> None:
    import meshio
    import pyvista as pv

    pts, cells = MESHES[kind]()
    w = PvdWriter(tmp_path / "out", "frames")
    times = [0.0, 0.1, 0.25]
    for t in times:
        path = w.add(t, pts, cells, point_data={"density": np.full(len(pts), 1.0 + t)})
        listed = read_pvd(w.pvd_path)
        assert listed[-1] == (t, path)  # the .pvd is current after every add
        assert all(f.is_file() for _, f in listed)
    frames = read_pvd(w.pvd_path)
    assert [t for t, _ in frames] == times
    assert [f.name for _, f in frames] == [f"frames_{k:05d}.vtu" for k in range(3)]
    for t, f in frames:
        m = meshio.read(f)
        assert m.points.shape == (len(pts), 3)
        g = pv.read(f)
        assert g.n_points == len(pts) > 0 and g.points.shape[1] == 3
        np.testing.assert_allclose(g.point_data["density"], 1.0 + t)
    collection = pv.read(w.pvd_path)  # ParaView's own reader path
    assert collection[0].n_points == len(pts)


def test_pvd_times_must_increase(tmp_path: Path) -> None:
    pts, cells = line_mesh()
    w = PvdWriter(tmp_path, "c")
    w.add(1.0, pts, cells)
    for bad in (1.0, 0.5, float("nan")):
        with pytest.raises(ValueError, match="time"):
            w.add(bad, pts, cells)
    assert len(read_pvd(w.pvd_path)) == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.pvd", "c_00000.vtu"]


def test_pvd_resume_drops_missing_and_later_frames(tmp_path: Path) -> None:
    pts, cells = line_mesh()
    w = PvdWriter(tmp_path, "c")
    for k in range(5):
        w.add(float(k), pts, cells, {"density": np.full(len(pts), float(k))})
    (tmp_path / "c_00001.vtu").unlink()
    r = PvdWriter.resume(tmp_path, "c", after_time=3.0)
    assert [t for t, _ in r.frames] == [0.0, 2.0]
    assert [t for t, _ in read_pvd(r.pvd_path)] == [0.0, 2.0]  # rewritten at once
    with pytest.raises(ValueError):
        r.add(2.0, pts, cells)
    new = r.add(3.0, pts, cells)
    assert new.name == "c_00003.vtu"
    assert [t for t, _ in read_pvd(r.pvd_path)] == [0.0, 2.0, 3.0]
    assert all(f.is_file() for _, f in read_pvd(r.pvd_path))
    # resume without dropping anything continues the numbering
    r2 = PvdWriter.resume(tmp_path, "c")
    assert r2.last_time == 3.0 and r2.add(4.5, pts, cells).name == "c_00004.vtu"


def test_pvd_resume_missing(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError):
        PvdWriter.resume(tmp_path, "none")
    assert len(PvdWriter.resume(tmp_path, "none", missing_ok=True)) == 0


def test_read_pvd_rejects_garbage(tmp_path: Path) -> None:
    p = tmp_path / "x.pvd"
    p.write_text("<VTKFile><Coll")
    with pytest.raises(ValueError, match=str(p)):
        read_pvd(p)


# ---------------------------------------------------------------- checkpoint
def test_checkpoint_round_trip_bit_exact(tmp_path: Path) -> None:
    rng = np.random.default_rng(3)
    weird_nan = np.array([0x7FF8DEADBEEF0001], dtype=np.uint64).view(np.float64)
    state = {
        "u": rng.standard_normal((7, 2)),
        "lam": np.concatenate([weird_nan, [-0.0, np.inf, 5e-324]]),
        "f32": rng.standard_normal(5).astype(np.float32),
        "ids": np.arange(4, dtype=np.int32),
        "flags": np.array([True, False]),
        "empty": np.zeros((0, 3)),
        "t": 0.1 + 0.2,
        "step": 12,
        "scheme": "bdf2",
        "done": False,
        "file": np.ones(2),  # a name np.savez itself uses must still work
    }
    meta = {"version": "0.1.0", "scene": {"name": "column", "dt": np.float64(1e-3)}}
    p = save_checkpoint(tmp_path / "ckpt.npz", state, meta)
    got, got_meta = load_checkpoint(p)
    assert got.keys() == state.keys()
    for k, v in state.items():
        if isinstance(v, np.ndarray):
            assert isinstance(got[k], np.ndarray)
            assert got[k].dtype == v.dtype and got[k].shape == v.shape
            assert got[k].tobytes() == v.tobytes(), k
        else:
            assert type(got[k]) is type(v) and got[k] == v, k
    assert got_meta == {"version": "0.1.0", "scene": {"name": "column", "dt": 1e-3}}


def test_checkpoint_without_npz_suffix(tmp_path: Path) -> None:
    p = save_checkpoint(tmp_path / "ckpt", {"a": np.ones(2)}, {})
    assert p.is_file() and not (tmp_path / "ckpt.npz").exists()
    assert load_checkpoint(p)[0]["a"].tolist() == [1.0, 1.0]


@pytest.mark.parametrize("damage", ["truncate", "flip", "text"])
def test_checkpoint_corrupt_file_raises_value_error_naming_path(tmp_path: Path,
                                                                damage: str) -> None:
    p = save_checkpoint(tmp_path / "c.npz", {"u": np.arange(1000.0)}, {"step": 1})
    raw = bytearray(p.read_bytes())
    if damage == "truncate":
        raw = raw[: len(raw) // 2]
    elif damage == "flip":
        raw[len(raw) // 3] ^= 0xFF  # inside the data of member "u": CRC mismatch
    else:
        raw = bytearray(b"not a checkpoint")
    p.write_bytes(bytes(raw))
    with pytest.raises(ValueError, match="corrupt or truncated checkpoint") as info:
        load_checkpoint(p)
    assert str(p) in str(info.value)


def test_checkpoint_refuses_objects_and_missing(tmp_path: Path) -> None:
    with pytest.raises(TypeError, match="object array"):
        save_checkpoint(tmp_path / "c.npz", {"x": np.array([None, 1])}, {})
    with pytest.raises(FileNotFoundError):
        load_checkpoint(tmp_path / "nope.npz")


# ---------------------------------------------------------------- summary
def test_summary_converts_numpy_and_lists_nonfinite(tmp_path: Path) -> None:
    data = {"front_speed": np.float64(np.nan), "steps": np.int64(40),
            "pressure": np.array([1.0, np.inf]), "nested": {"ok": np.bool_(True),
                                                            "low": -np.inf},
            "path": tmp_path, "tuple": (1, 2.5)}
    p = write_summary(tmp_path / "summary.json", data)
    text = p.read_text()
    assert "NaN" not in text and "Infinity" not in text
    out = json.loads(text)  # strict JSON
    assert out["front_speed"] is None and out["steps"] == 40
    assert out["pressure"] == [1.0, None] and out["nested"] == {"ok": True, "low": None}
    assert out["path"] == str(tmp_path) and out["tuple"] == [1, 2.5]
    assert out["_nonfinite"] == {"front_speed": "nan", "pressure[1]": "inf",
                                 "nested.low": "-inf"}


def test_summary_without_nonfinite_has_no_extra_key(tmp_path: Path) -> None:
    out = json.loads(write_summary(tmp_path / "s.json", {"a": 1.5}).read_text())
    assert out == {"a": 1.5}
    with pytest.raises(TypeError, match="z"):
        write_summary(tmp_path / "s.json", {"z": 1j})
    assert json.loads((tmp_path / "s.json").read_text()) == {"a": 1.5}  # old file intact


# ---------------------------------------------------------------- import hygiene
def test_import_io_loads_no_heavy_modules() -> None:
    code = ("import sys, phasefront.io; "
            "print(sorted(m for m in ('meshio', 'pyvista', 'vtk', 'vtkmodules', 'matplotlib', "
            "'imageio') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "[]"
