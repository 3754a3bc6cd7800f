"""phasefront.energy.record / phasefront.scenes.record: scene-file tables for any energy.

Tolerances: the sampled form's Maxwell data within 1e-6 relative of the original's (the
target of :func:`energy_record`; the closed forms of the quartic and RingBuckling's own Maxwell
construction are the references), its pressure within the sampling tolerance 1e-8.
"""

from __future__ import annotations

import tomllib

import numpy as np
import pytest

import phasefront as pf
from phasefront.energy import Custom, Energy, FrictionWork, Quartic, from_dict
from phasefront.energy.record import energy_record, sample_tabulated
from phasefront.errors import SceneError
from phasefront.scenes.record import record_scene


class Subclassed(Energy):
    """A user energy: the paper's φ as a subclass with no scene-file form, φ_f split off."""

    def __init__(self) -> None:
        self.rb = pf.energy.RingBuckling()
        self.stored, self.p_f = self.rb.split_dissipation()

    @property
    def domain(self) -> tuple[float, float]:
        return self.rb.domain

    def phi(self, lam):  # type: ignore[no-untyped-def]
        return self.rb.phi(lam)

    def dphi(self, lam):  # type: ignore[no-untyped-def]
        return self.rb.dphi(lam)

    def d2phi(self, lam):  # type: ignore[no-untyped-def]
        return self.rb.d2phi(lam)

    def split_dissipation(self):  # type: ignore[no-untyped-def]
        return _Stored(self.stored), self.p_f


class _Stored(Energy):
    def __init__(self, e: Energy) -> None:
        self.e = e

    @property
    def domain(self) -> tuple[float, float]:
        return self.e.domain

    def phi(self, lam):  # type: ignore[no-untyped-def]
        return self.e.phi(lam)

    def dphi(self, lam):  # type: ignore[no-untyped-def]
        return self.e.dphi(lam)

    def d2phi(self, lam):  # type: ignore[no-untyped-def]
        return self.e.d2phi(lam)


def test_an_energy_with_a_form_is_recorded_exactly() -> None:
    q = Quartic(k=1e5, l1=0.8, l2=0.95, m=-1e3)
    rec = energy_record(q)
    assert rec.exact and rec.table == q.to_dict() and rec.maxwell_error == 0.0
    assert record_scene(pf.Scene.from_dict({"material": {"energy": q}})).warning is None


def test_a_sum_samples_only_the_term_without_a_form() -> None:
    c = Custom(lambda lam: 1e5 * (lam - 0.8) ** 2 * (lam - 0.95) ** 2, domain=(0.6, 1.1))
    rec = energy_record(c + FrictionWork(p_f=1e3))
    assert rec.table["model"] == "sum" and len(rec.sampled) == 1
    assert rec.table["terms"][0]["model"] == "tabulated"
    assert rec.table["terms"][1] == {"model": "friction", "p_f": 1e3}
    mx = pf.maxwell(from_dict(rec.table))
    assert mx.p_t == pytest.approx(1e3, rel=1e-6) and mx.lam_L == pytest.approx(0.95, rel=1e-6)


def test_a_user_subclass_keeps_its_friction_resistance() -> None:
    """The sampled stored part plus a friction term: the same split, the same Maxwell data."""
    e = Subclassed()
    rec = energy_record(e)
    rebuilt = from_dict(rec.table)
    _, p_f = rebuilt.split_dissipation()
    assert float(p_f) == pytest.approx(float(e.p_f), rel=1e-15)
    ref, got = pf.maxwell(e.rb), pf.maxwell(rebuilt)
    for name in ("lam_L", "lam_H", "p_t"):
        assert getattr(got, name) == pytest.approx(getattr(ref, name), rel=1e-6)
    assert rec.maxwell_error is not None and rec.maxwell_error < 1e-6


def test_sampling_stops_where_the_reference_itself_is_inexact() -> None:
    """A Custom with finite-difference derivatives near RingBuckling's stiff lower edge: the
    refinement stops where bisection no longer helps instead of running to max_samples, and
    the pressure still matches to 1e-8 where it converged."""
    stored, _ = pf.energy.RingBuckling().split_dissipation()
    c = Custom(stored.phi, domain=(0.63, 1.5))
    tab, err = sample_tabulated(c)
    assert tab.lam.size < 30_000 and err <= 1e-8
    lam = np.linspace(0.75, 1.2, 2001)
    rel = np.abs(tab.dphi(lam) - stored.dphi(lam)) / np.maximum(np.abs(stored.dphi(lam)), 2e3)
    assert rel.max() < 1e-7


def test_the_scene_record_round_trips_and_comments() -> None:
    c = Custom(lambda lam: 1e5 * (lam - 0.8) ** 2 * (lam - 0.95) ** 2 - 1e3 * lam,
               domain=(0.6, 1.1))
    rec = record_scene(pf.Scene.from_dict({"material": {"energy": c}}))
    assert rec.warning is not None and rec.warning.startswith("material.energy: ")
    assert "# material.energy: sampled from a Python energy" in rec.annotated
    back = pf.Scene.from_dict(tomllib.loads(rec.annotated))
    assert back.to_toml() == rec.text        # what a resume compares
    assert tomllib.loads(rec.text) == tomllib.loads(rec.annotated)


def test_an_energy_that_cannot_be_sampled_names_the_key() -> None:
    c = Custom(lambda lam: np.where(lam > 1.0995, np.nan, lam ** 2), domain=(0.5, 1.1))
    with pytest.raises(SceneError, match=r"^material\.energy: cannot be written to a file"):
        record_scene(pf.Scene.from_dict({"material": {"energy": c}}))


def test_a_multiline_repr_stays_a_comment() -> None:
    """The comment naming the sampled energy is valid TOML whatever the energy's repr."""

    class Odd(Custom):
        def __repr__(self) -> str:
            return "Odd(\nline two\n)"

    c = Odd(lambda lam: 1e5 * (lam - 0.8) ** 2 * (lam - 0.95) ** 2 - 1e3 * lam, domain=(0.6, 1.1))
    rec = record_scene(pf.Scene.from_dict({"material": {"energy": c}}))
    assert "Odd( line two )" in rec.annotated
    assert tomllib.loads(rec.annotated) == tomllib.loads(rec.text)
