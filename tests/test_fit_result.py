"""FitResult in the vocabulary of fitting users (lmfit's): success/message, chi-square,
reduced chi-square, AIC/BIC, R^2, eval and eval_uncertainty at new times, save/load as JSON,
and the warnings for a start that hit max_nfev and for an E0 extrapolated to t = 0+.

References are independent of pdlsym.fit: ordinary least squares for a model linear in its
parameters (a Prony series with fixed times), and the formulas of lmfit's documentation
(chisqr = sum of squared weighted residuals, aic = n ln(chisqr/n) + 2 nvarys,
bic = n ln(chisqr/n) + ln(n) nvarys)."""

from __future__ import annotations

import json
import math
import warnings

import numpy as np
import pytest

from pdlsym import Model, Rabotnov, Step, fit_kernel
from pdlsym.fit import FitResult, IdentifiabilityWarning

T = np.geomspace(1.0, 5 * 3600.0, 40)
TAUS = (20.0, 2000.0)


def _linear(seed: int = 3):
    """y = 1 - sum g_i (1 - exp(-t/tau_i)), linear in g: the design matrix and data."""
    X = -np.stack([-np.expm1(-T / tau) for tau in TAUS], axis=1)
    y = 1 + X @ np.array([0.3, 0.4]) + 0.02 * np.random.default_rng(seed).standard_normal(T.size)
    return X, y


def _fit_linear(y, **kw):
    return fit_kernel(T, y, kernel="prony", terms=2, tau1=TAUS[0], tau2=TAUS[1], warn=False, **kw)


def test_statistics_are_lmfits() -> None:
    X, y = _linear()
    res = _fit_linear(y)
    beta, *_ = np.linalg.lstsq(X, y - 1, rcond=None)
    r = y - 1 - X @ beta
    n, k = T.size, 2
    chisqr = float(r @ r)
    assert res.chisqr == pytest.approx(chisqr, rel=1e-9)
    assert res.redchi == pytest.approx(chisqr / (n - k), rel=1e-9)
    assert res.aic == pytest.approx(n * math.log(chisqr / n) + 2 * k, rel=1e-9)
    assert res.bic == pytest.approx(n * math.log(chisqr / n) + math.log(n) * k, rel=1e-9)
    assert res.rsquared == pytest.approx(1 - chisqr / np.sum((y - y.mean()) ** 2), rel=1e-9)
    assert res.success and res.message and res.ndata == n and res.nvarys == k
    # with sigma, chi-square is of the weighted residuals: ~ n - k for the true sigma
    w = _fit_linear(y, sigma=0.02)
    assert w.chisqr == pytest.approx(chisqr / 0.02**2, rel=1e-9) and w.weighted
    text = res.summary()
    for word in ("chi-square", "AIC", "BIC", "R^2", "success True", "g1 - g2"):
        assert word in text, word
    assert set(res.to_dict()["statistics"]) >= {"chisqr", "redchi", "aic", "bic", "rsquared"}


def test_eval_uncertainty_is_the_ols_prediction_error() -> None:
    """For a model linear in its parameters the delta method is exact: the standard error
    of the prediction at x0 is sqrt(s^2 x0^T (X^T X)^-1 x0)."""
    X, y = _linear()
    res = _fit_linear(y)
    t_new = np.array([0.0, 5.0, 300.0, 4e4])
    X0 = -np.stack([-np.expm1(-t_new / tau) for tau in TAUS], axis=1)
    beta, *_ = np.linalg.lstsq(X, y - 1, rcond=None)
    r = y - 1 - X @ beta
    s2 = r @ r / (T.size - 2)
    se = np.sqrt(s2 * np.einsum("ij,jk,ik->i", X0, np.linalg.inv(X.T @ X), X0))
    np.testing.assert_allclose(res.eval(t_new), 1 + X0 @ beta, rtol=1e-9)
    np.testing.assert_allclose(res.eval_uncertainty(t_new)[1:], se[1:], rtol=1e-5)
    assert res.eval_uncertainty(t_new)[0] < 1e-12  # R(0) = 1 exactly: no uncertainty
    np.testing.assert_allclose(
        res.eval_uncertainty(t_new, sigma=2.0), 2 * res.eval_uncertainty(t_new)
    )
    np.testing.assert_allclose(res.eval(T), res.fitted, rtol=1e-12)
    with pytest.raises(ValueError, match="sigma=-1.0 is out of range"):
        res.eval_uncertainty(t_new, sigma=-1.0)


def test_eval_in_the_unit_given_and_of_a_force_fit() -> None:
    k = Rabotnov(0.5, 100.0, 0.3)
    res = fit_kernel(T, 680.0 * k.relaxation(T), unit="kPa", warn=False)
    t_new = np.array([3.0, 7e4])
    np.testing.assert_allclose(res.eval(t_new), 680.0 * k.relaxation(t_new), rtol=1e-6)
    m, load = Model(), Step(1e-6)
    t = np.geomspace(1.0, 3600.0, 12)
    F = -m.reaction_force(t, load)
    fr = fit_kernel(t, F, "force-relaxation", model=m, load=load, unit="N/m", warn=False)
    np.testing.assert_allclose(
        fr.eval([10.0, 7200.0]), -m.reaction_force([10.0, 7200.0], load), rtol=1e-6
    )


def test_save_and_load_round_trip(tmp_path) -> None:
    X, y = _linear()
    t = np.geomspace(1.0, 20.0, 12)
    yy = Rabotnov(0.5, 1e4, 0.3).relaxation(t) + 0.01 * np.random.default_rng(0).standard_normal(12)
    for res in (
        _fit_linear(y),
        fit_kernel(t, yy, interval="profile", starts=1, relaxed_ratio=0.3, warn=False),  # inf
    ):
        p = res.save(tmp_path / "fit.json")
        assert [f.name for f in tmp_path.iterdir()] == ["fit.json"]  # no temporary left
        json.loads(p.read_text())  # strict JSON: inf is the string "inf"
        back = FitResult.load(p)
        assert back.params == res.params and back.intervals == res.intervals
        assert back.warnings == res.warnings and back.kernel == res.kernel
        for name in ("aic", "bic", "chisqr", "rsquared", "rms"):
            assert getattr(back, name) == getattr(res, name), name
        np.testing.assert_array_equal(back.covariance, res.covariance)
        np.testing.assert_allclose(back.eval([3.0, 50.0]), res.eval([3.0, 50.0]), rtol=1e-14)
        np.testing.assert_allclose(
            back.eval_uncertainty([3.0, 50.0]), res.eval_uncertainty([3.0, 50.0]), rtol=1e-12
        )
    (tmp_path / "other.json").write_text('{"a": 1}')
    with pytest.raises(ValueError, match="other.json.*not a saved FitResult"):
        FitResult.load(tmp_path / "other.json")


def test_a_loaded_force_fit_needs_its_model_and_load_for_eval(tmp_path) -> None:
    m, load = Model(), Step(1e-6)
    t = np.geomspace(1.0, 3600.0, 12)
    fr = fit_kernel(
        t,
        -m.reaction_force(t, load),
        "force-relaxation",
        model=m,
        load=load,
        unit="N/m",
        warn=False,
    )
    back = FitResult.load(fr.save(tmp_path / "f.json"))
    with pytest.raises(ValueError, match="needs model=, load="):
        back.eval([1.0])
    np.testing.assert_allclose(back.eval([5.0], model=m, load=load), fr.eval([5.0]), rtol=1e-14)


def test_a_start_stopped_by_max_nfev_is_warned_and_not_a_success() -> None:
    y = Rabotnov(0.5, 100.0, 0.3).relaxation(T)
    with pytest.warns(IdentifiabilityWarning, match=r"start 1 of 1 stopped at max_nfev=2"):
        res = fit_kernel(T, y, starts=1, max_nfev=2)
    assert not res.success
    with pytest.raises(ValueError, match="max_nfev=0 is out of range"):
        fit_kernel(T, y, max_nfev=0)


def test_an_E0_extrapolated_before_the_first_time_is_warned() -> None:
    """The paper's kernel has relaxed 17 % by t = 1 s: E0 from data starting there is an
    extrapolation to 0+ (issue 27: a 95 % interval [597, 612] kPa missing the true 680)."""
    k = Rabotnov(0.3, 550.0)
    with pytest.warns(IdentifiabilityWarning, match=r"E0=.* is an extrapolation to t = 0\+"):
        fit_kernel(T, 680e3 * k.relaxation(T), unit="Pa", relaxed_ratio=0.0)
    early = np.r_[0.0, T]  # a point at t = 0 (the instantaneous value): no extrapolation
    with warnings.catch_warnings():
        warnings.simplefilter("error", IdentifiabilityWarning)
        fit_kernel(early, 680e3 * k.relaxation(early), unit="Pa", relaxed_ratio=0.0)


def _howto_fit():
    """The how-to's fit (docs/howto/fit_to_febio.md): the shipped sample curve, the paper's
    kernel from 60 s with 1 % noise, relaxed_ratio held at 0."""
    from pdlsym.measured import read_curve, sample

    c = read_curve(sample("relaxation_kpa.csv"), "relaxation")
    return fit_kernel(c.t, c.y, kind="relaxation", unit=c.unit, relaxed_ratio=0.0, warn=False)


def test_the_exported_series_predicts_the_fits_creep() -> None:
    """The export gap of issue 27: fitted to R alone on 60 s .. 5 h, a 6-term series leaves
    how it falls from 1 to R(60 s) free and mispredicts the creep (1.4e-2); with the ramp
    integral in its minimax the creep follows.  The creep and the ramp integral are checked
    against mpmath (tests/independent/prony_creep.py)."""
    from pdlsym.prony_export import prony
    from tests.independent import prony_creep as ref

    res = _howto_fit()
    series = res.prony(6)
    chk = res.check_prony(series)
    alone = res.check_prony(res.prony(6, ramp_weight=0.0))
    assert alone == res.check_prony(prony(res.kernel, 6, res.time_range(), ramp_weight=0.0))
    assert chk["creep"] < 1e-3 < 1e-2 < alone["creep"]
    assert chk["relaxation"] < 2 * alone["relaxation"] < 1e-3
    # the check's creep and the series' ramp error against the independent inverses
    p = res.params
    fitted = ref.rabotnov_carson(p["gamma"], p["tau"], 0.0)
    exported = ref.prony_carson(series.moduli, series.times)
    ts = np.geomspace(60.0, 5 * 3600.0, 9)
    e_creep = [ref.creep(exported, x) / ref.creep(fitted, x) - 1 for x in ts]
    e_ramp = [ref.ramp(exported, x) / ref.ramp(fitted, x) - 1 for x in ts]
    assert max(map(abs, e_creep)) <= chk["creep"] * (1 + 1e-6)
    assert max(map(abs, e_creep)) > 0.5 * chk["creep"]  # 9 of the check's 400 times
    assert max(map(abs, e_ramp)) <= series.ramp_error * (1 + 1e-6)
    assert max(map(abs, e_ramp)) > 0.5 * series.ramp_error
