"""The fast 2D path report: which of numba / pypardiso are missing, in one line."""

from __future__ import annotations

import importlib.util
import logging

import pytest

from phasefront import fastpath


def test_note_names_what_is_missing_and_the_fallback(monkeypatch: pytest.MonkeyPatch) -> None:
    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "pypardiso" else real(name, *a))
    assert fastpath.missing_fast2d() == ["pypardiso"]
    note = fastpath.fast2d_note()
    assert note is not None and "\n" not in note
    assert "pypardiso" in note and "SuperLU" in note and "numba" not in note
    assert "falling back" in note and "phasefront[fast2d]" in note


def test_no_note_when_complete(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: object())
    assert fastpath.missing_fast2d() == [] and fastpath.fast2d_note() is None


def test_a_2d_run_logs_the_note_once(monkeypatch: pytest.MonkeyPatch,
                                     caplog: pytest.LogCaptureFixture) -> None:
    import phasefront as pf
    from phasefront import simulate

    monkeypatch.setattr(fastpath, "fast2d_note", lambda: "fast 2D path incomplete: test")
    monkeypatch.setattr(simulate, "_FAST2D_NOTED", [])
    scene = pf.Scene.from_dict({
        "geometry": {"kind": "cell", "height": 0.02, "width": 0.02, "thickness": 0.002,
                     "elements": 4, "lateral_elements": 2},
        "material": {"shear_modulus": 1e3}, "walls": {"plate_friction": 0.1},
        "numerics": {"max_steps": 1}})
    with caplog.at_level(logging.WARNING, logger="phasefront"), pytest.warns(UserWarning):
        pf.run(scene, progress=False)
        pf.run(scene, progress=False)
    notes = [r for r in caplog.records if "fast 2D path" in r.getMessage()]
    assert len(notes) == 1
