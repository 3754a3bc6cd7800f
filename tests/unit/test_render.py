"""Unit tests for phasefront.viz.render: off-screen PNG and GIF renders of frames/collections."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")

from phasefront.io import PvdWriter, write_frame  # noqa: E402
from phasefront.viz.render import render_collection, render_frame  # noqa: E402

pytest.importorskip("pyvista")
iio = pytest.importorskip("imageio.v3")

SIZE = (320, 240)  # small windows keep the suite fast


def quad_frame(t: float, nx: int = 12, ny: int = 18) -> dict:
    """A 2D die section with a tanh front at height 3 - 2t cm and a ram displacement, SI units."""
    X, Y = np.meshgrid(np.linspace(0, 0.02, nx + 1), np.linspace(0, 0.03, ny + 1), indexing="ij")
    idx = np.arange((nx + 1) * (ny + 1)).reshape(nx + 1, ny + 1)
    quads = np.c_[idx[:-1, :-1].ravel(), idx[1:, :-1].ravel(), idx[1:, 1:].ravel(),
                  idx[:-1, 1:].ravel()]
    y = Y.ravel()
    phase = 0.5 * (1 + np.tanh((y - (0.03 - 0.02 * t)) / 0.002))
    return {"points": np.c_[X.ravel(), y], "cells": [("quad", quads)],
            "point_data": {"density": 1000 + 600 * phase, "phase": phase,
                           "displacement": np.c_[np.zeros_like(y), -0.2 * t * y]}}


def line_frame(n: int = 41) -> dict:
    x = np.linspace(0.0, 0.3, n)
    phase = 0.5 * (1 + np.tanh((x - 0.2) / 0.01))
    return {"points": x[:, None], "cells": [("line", np.c_[np.arange(n - 1), np.arange(1, n)])],
            "point_data": {"density": 1000 + 500 * phase, "displacement": -0.1 * x[:, None]}}


def assert_real_image(path: Path, size: tuple[int, int]) -> np.ndarray:
    img = iio.imread(path)
    assert img.shape[:2] == (size[1], size[0])
    colours = np.unique(img.reshape(-1, img.shape[-1]), axis=0)
    assert len(colours) > 20, "image is (nearly) a single flat colour"
    return img


def test_render_quad_frame_png(tmp_path: Path) -> None:
    f = quad_frame(0.5)
    vtu = write_frame(tmp_path / "q.vtu", **f)
    png = render_frame(vtu, tmp_path / "q.png", window_size=SIZE)
    img = assert_real_image(png, SIZE)
    red = (img[..., 0] > 200) & (img[..., 1] < 60) & (img[..., 2] < 60)
    assert red.sum() > 20, "the front (red phase = 0.5 contour) is missing"


def test_render_line_frame_png_without_phase_uses_mid_density(tmp_path: Path) -> None:
    vtu = write_frame(tmp_path / "l.vtu", **line_frame())
    png = render_frame(vtu, tmp_path / "l.png", window_size=SIZE, title="column")
    img = assert_real_image(png, SIZE)
    red = (img[..., 0] > 200) & (img[..., 1] < 60) & (img[..., 2] < 60)
    assert red.sum() > 3, "the front (mid-density contour) is missing"


def test_column_is_drawn_upright_with_the_ram_on_top(tmp_path: Path) -> None:
    """A column along X (ram at X = 0) is drawn along y in mm, ram face on top (y = L − X − u),
    as a strip across x; a 2D frame keeps its coordinates (mm)."""
    from phasefront.viz.render import _prepare

    f = line_frame()
    vtu = write_frame(tmp_path / "l.vtu", **f)
    mesh = _prepare(vtu, warp=True, displacement="displacement")
    pts = np.asarray(mesh.points)
    b = mesh.bounds
    assert b[3] - b[2] > 10 * (b[1] - b[0])  # tall and narrow
    top = pts[:, 1] == pts[:, 1].max()
    rho = np.asarray(mesh.point_data["density"])
    # the ram end (X = 0, u = 0) is on top at y = L = 300 mm; the dense end (X = L) at the bottom
    assert pts[top, 1].max() == pytest.approx(300.0)
    assert np.all(rho[top] < 1100) and rho[np.argmin(pts[:, 1])] > 1400
    quad = _prepare(write_frame(tmp_path / "q.vtu", **quad_frame(0.0)), False, "displacement")
    assert quad.bounds[1] == pytest.approx(20.0) and quad.bounds[3] == pytest.approx(30.0)


def test_render_frame_accepts_meshio_mesh_and_rejects_unknown_field(tmp_path: Path) -> None:
    from phasefront.io import read_frame

    vtu = write_frame(tmp_path / "q.vtu", **quad_frame(0.2))
    render_frame(read_frame(vtu), tmp_path / "m.png", warp=False, show_front=False,
                 window_size=SIZE)
    assert_real_image(tmp_path / "m.png", SIZE)
    with pytest.raises(ValueError, match="no field 'pressure'"):
        render_frame(vtu, tmp_path / "x.png", field="pressure", window_size=SIZE)
    assert not (tmp_path / "x.png").exists()


def test_render_collection_gif(tmp_path: Path) -> None:
    w = PvdWriter(tmp_path / "run", "die")
    for t in (0.0, 0.4, 0.8):
        w.add(t, **quad_frame(t))
    out = render_collection(w.pvd_path, tmp_path / "figs", window_size=SIZE)
    assert set(out) == {"png", "gif"}
    assert_real_image(out["png"], SIZE)
    frames = iio.imread(out["gif"], index=None)
    assert frames.shape[:3] == (3, SIZE[1], SIZE[0])
    assert not np.array_equal(frames[0], frames[-1])  # the front moves
    only = render_collection(w.pvd_path, tmp_path / "figs2", gif=False, window_size=SIZE)
    assert set(only) == {"png"}


def test_importing_render_loads_no_pyvista() -> None:
    code = ("import sys, phasefront.viz.render; "
            "print(sorted(m for m in ('pyvista', 'vtk', 'vtkmodules', 'imageio', 'meshio') "
            "if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "[]"
