"""viz.plots: what each figure draws, checked against the theory it overlays."""

from __future__ import annotations

import warnings

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest
from matplotlib.figure import Figure

import phasefront as pf
from phasefront import theory
from phasefront.viz import plots


def _ax() -> object:
    return Figure().add_subplot()


@pytest.fixture(scope="module")
def frictionless() -> pf.Result:
    sc = pf.Scene.from_dict({"geometry": {"elements": 160}, "initial": {"state": "maxwell",
                             "seed": 0.01}, "ram": {"stroke": 0.02}, "output": {"every": 1.0}})
    return pf.run(sc, progress=False)


@pytest.fixture(scope="module")
def friction() -> pf.Result:
    sc = pf.Scene.from_dict({"geometry": {"elements": 160, "diameter": 0.05},
                             "walls": {"friction": 0.15}, "ram": {"stroke": 0.025},
                             "output": {"every": 1.0}})
    return pf.run(sc, progress=False)


def _line(ax: object, label_start: str) -> object:
    lines = [ln for ln in ax.get_lines() if ln.get_label().startswith(label_start)]  # type: ignore[attr-defined]
    assert len(lines) == 1, [ln.get_label() for ln in ax.get_lines()]  # type: ignore[attr-defined]
    return lines[0]


def test_pressure_displacement_frictionless_overlays(frictionless: pf.Result) -> None:
    ax = plots.plot_pressure_displacement(frictionless, ax=_ax())
    sc, mx = frictionless.scene, frictionless.maxwell
    assert _line(ax, "Maxwell").get_ydata()[0] == pytest.approx(mx.p_t)
    plateau = float(theory.plateau_pressure(sc.material.energy, mx, sc.material.viscosity,
                                            sc.material.capillarity, sc.ram.DEFAULT_VELOCITY))
    assert sc.ram.velocity is None  # the default speed is the one used
    assert _line(ax, "plateau").get_ydata()[0] == pytest.approx(plateau)
    x = _line(ax, "ram pressure").get_xdata()
    assert np.allclose(x, 1e3 * frictionless.history["ram_displacement"])  # mm


def test_pressure_displacement_friction_reference_follows_the_run(friction: pf.Result) -> None:
    ax = plots.plot_pressure_displacement(friction, ax=_ax())
    ref = _line(ax, "sharp-interface")
    d_ref, p_ref = np.asarray(ref.get_xdata()), np.asarray(ref.get_ydata())
    h = friction.history
    # once the front is established (x_f > 2 δ) the run follows the sharp-interface reference
    # with the monotone-resistance energy: measured 1.3 % at 160 elements
    sel = h["front_position"] > 0.012
    assert sel.sum() > 5
    p_at = np.interp(1e3 * h["ram_displacement"][sel], d_ref, p_ref)
    assert np.max(np.abs(p_at / h["ram_pressure"][sel] - 1)) < 0.03
    # the same reference with the full energy (φ_f as stored energy: the L region would expand
    # where p < p_f) either cannot be integrated or is off by > 10 %
    sc = friction.scene
    c = plots.friction_coefficient_of(sc)
    try:
        full = theory.sharp_interface_reference(sc.material.energy, friction.maxwell, c,
                                                sc.geometry.height, h["ram_displacement"][sel])
    except ValueError:
        return
    assert np.nanmax(np.abs(full.p_ram / h["ram_pressure"][sel] - 1)) > 0.1


def test_friction_coefficient_of_matches_theory() -> None:
    sc = pf.Scene.from_dict({"geometry": {"width": 0.2, "thickness": 0.0019},
                             "walls": {"friction": 0.01}})
    assert plots.friction_coefficient_of(sc) == pytest.approx(float(
        theory.friction_coefficient(0.01, 0.4, width=0.2, thickness=0.0019)))


def test_spacetime_and_profiles(frictionless: pf.Result) -> None:
    ax = plots.plot_spacetime(frictionless, ax=_ax())
    mesh = ax.collections[0]
    rho = np.asarray(mesh.get_array())
    n_t = len(frictionless.snapshots)
    n_x = frictionless.snapshots[0]["X"].size
    assert rho.size == n_t * n_x
    mx, rho0 = frictionless.maxwell, frictionless.scene.material.density
    # the map spans the two phase densities (H at the ram, L below)
    assert rho.max() > 0.99 * rho0 / mx.lam_H and rho.min() < 1.01 * rho0 / mx.lam_L
    ax = plots.plot_profiles(frictionless, times=[0.0, 1e9], ax=_ax())
    labels = [ln.get_label() for ln in ax.get_lines()]
    assert labels[0] == "t = 0 s" and labels[1] == f"t = {frictionless.snapshots[-1].time:.3g} s"


def test_front_kinematic_slope(frictionless: pf.Result) -> None:
    ax = plots.plot_front(frictionless, ax=_ax())
    line = _line(ax, "kinematic")
    t, z = np.asarray(line.get_xdata()), np.asarray(line.get_ydata())
    mx = frictionless.maxwell
    v = frictionless.scene.ram.velocity or 1e-3
    assert (z[1] - z[0]) / (t[1] - t[0]) == pytest.approx(1e3 * v * mx.lam_L / (mx.lam_L - mx.lam_H))
    # and the run's front follows it (frictionless: rigid phases, L at rest) within 3 %
    front = _line(ax, "front")
    tf, zf = np.asarray(front.get_xdata()), np.asarray(front.get_ydata())
    slope = np.polyfit(tf[len(tf) // 3:], zf[len(zf) // 3:], 1)[0]
    assert slope == pytest.approx((z[1] - z[0]) / (t[1] - t[0]), rel=0.03)


def test_depth_profile_width_average_2d() -> None:
    x, y = np.meshgrid(np.linspace(0, 1, 5), np.linspace(0, 2, 3))
    X = np.c_[x.ravel(), y.ravel()]
    rho = 10 * X[:, 1] + X[:, 0]  # mean over x of x is 0.5
    depth, v = plots.depth_profile({"X": X, "rho": rho})
    assert np.allclose(depth, [0, 1, 2]) and np.allclose(v, [20.5, 10.5, 0.5])


def test_write_standard_plots(tmp_path, friction: pf.Result) -> None:  # type: ignore[no-untyped-def]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        paths = plots.write_standard_plots(friction, tmp_path)
    assert [p.name for p in paths] == ["pressure_displacement.png", "spacetime.png", "front.png",
                                       "profiles.png"]
    for p in paths:
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and p.stat().st_size > 10_000
