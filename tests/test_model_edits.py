"""A model edit end to end: spec TOML -> ``pdlsym generate --out`` -> Model, sweep, ``pdlsym stress``.

Two edits the committed modules do not contain: three eps-orders, and the second harmonic
(one order).  Generating them takes ~1-2 min (the derivation runs), once per session.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from test_core import direct, rel

from pdlsym import History, Model, Ramp, Step, cli, solution
from pdlsym.sweep import sweep

pytestmark = pytest.mark.slow

#: "my_orders3": the README's orders-3 spec, name and text, so that its example (in the same
#: xdist group, after this file) finds the module in the render cache
EDITS = {
    "my_orders3": 'harmonic = 1\norders = 3\nplane = "strain"\nboundary = "rigid"\n',
    "second_harmonic": 'harmonic = 2\norders = 1\nplane = "strain"\nboundary = "rigid"\n',
}
LOADS = [Step(2.4e-7), Ramp(2.4e-7, 120.0), History((0.0, 60.0, 900.0), (1e-7, 2.5e-7, 1.5e-7))]
T = np.array([0.0, 5.0, 60.0, 61.0, 500.0, 3600.0, 18000.0])


#: the orders-3 edit derives for ~20-50 CPU-s: its tests run in make test-long
NAMES = [pytest.param(n, marks=pytest.mark.long) if n == "my_orders3" else n for n in EDITS]


@pytest.fixture(scope="session")
def edits(tmp_path_factory):
    """name -> (spec TOML, generated module file), each generated with the CLI into a temp dir
    on first use (so that make test, which runs the second harmonic only, never derives the
    orders-3 edit).

    Each spec is derived here first (``derive`` is cached): the generate's render workers
    (forked) inherit the derivations, and test_a_spec_toml_is_generated_into_the_cache_once,
    which renders one of them again into an empty cache, does not derive it again."""
    from pdlsym_derivation.pipeline import derive
    from pdlsym_derivation.spec import Spec

    root = tmp_path_factory.mktemp("edits")
    out = root / "gen"
    files: dict = {}

    class Generated(dict):
        def __missing__(self, name):
            spec = root / f"{name}.toml"
            spec.write_text(EDITS[name])
            derive(Spec.from_file(spec))
            assert cli.main(["generate", "--out", str(out), "--spec", str(spec)]) == 0
            module = out / f"{name}.py"
            assert module.is_file()
            self[name] = (spec, module)
            return self[name]

    return Generated(files)


@pytest.mark.parametrize("name", NAMES)
def test_generated_edit_runs_in_model_and_equals_direct_evaluation(edits, name) -> None:
    m = Model(spec=edits[name][1], t0=1.0)  # eps ~ 1e-8 so that order eps shows in the sum
    assert m.orders == m.generated.ORDERS and m.harmonic == m.generated.HARMONIC
    r, phi = m.b + 0.7 * (m.b1 - m.b), 0.35
    for load in LOADS:
        srr, srp, ur = direct(m, r, phi, T, load)
        s, d = m.stress(r, phi, T, load), m.displacement(r, phi, T, load)
        assert rel(s.rr, srr) < 1e-13 and rel(s.rp, srp) < 1e-13, load
        assert rel(d.ur, ur) < 1e-13, load


@pytest.mark.long
def test_three_orders_equal_two_at_the_papers_eps(edits) -> None:
    m3, m2 = Model(spec=edits["my_orders3"][1]), Model()
    assert (m3.orders, m2.orders) == (3, 2)
    r = np.linspace(m2.b, m2.b1, 5)[:, None]
    for load in LOADS:
        s3, s2 = m3.stress(r, 0.3, T[None, 1:], load), m2.stress(r, 0.3, T[None, 1:], load)
        d3, d2 = (
            m3.displacement(r, 0.3, T[None, 1:], load),
            m2.displacement(r, 0.3, T[None, 1:], load),
        )
        for a, b in ((s3.rr, s2.rr), (s3.rp, s2.rp), (d3.ur, d2.ur), (d3.uphi, d2.uphi)):
            assert rel(a, b) <= 1e-14, load


def test_second_harmonic_has_its_angular_factors(edits) -> None:
    m = Model(spec=edits["second_harmonic"][1])
    phi = np.array([0.0, np.pi / 4, np.pi / 2])
    s = m.stress(m.b, phi, 3600.0, Step(2.4e-7))
    # cos(2 phi) = 1, 0, -1 and sin(2 phi) = 0, 1, 0, from the module's ANGULAR
    assert s.rr[0] == -s.rr[2] and abs(s.rr[1]) < 1e-12 * abs(s.rr[0])
    assert s.rp[0] == 0.0 and s.rp[1] != 0.0
    with pytest.raises(ValueError, match="first harmonic"):
        m.reaction_force(1.0, Step(2.4e-7))


@pytest.mark.parametrize("name", NAMES)
def test_generated_edit_runs_in_the_sweep(edits, name) -> None:
    pytest.importorskip("xarray")
    base = Model(spec=edits[name][1])
    nus = np.array([0.3, 0.45, 0.49])
    ds = sweep("srr_inner_peak", {"nu": nus}, T, base=base, load=LOADS[1])
    for i, nu in enumerate(nus):
        m = base.replace(nu=nu)
        want = m.stress(m.b, 0.0, T, LOADS[1]).rr
        assert rel(ds["srr_inner_peak"].values[i], want) < 1e-13


@pytest.mark.parametrize("name", NAMES)
def test_generated_edit_runs_in_pdlsym_stress(edits, name, capsys) -> None:
    path = str(edits[name][1])
    rc = cli.main(["stress", "--spec", path, "--t", "0,1h,5h", "--phi", "0.3", "--format", "json"])
    assert rc == 0
    rows = json.loads(capsys.readouterr().out)
    m = Model(spec=path)
    for row in rows:
        s = m.stress(row["r_m"], row["phi_rad"], row["t_s"], Step(18.15e-6 * m.h))
        assert row["sigma_rr_Pa"] == pytest.approx(float(s.rr), rel=1e-13, abs=1e-12)
        assert row["sigma_rphi_Pa"] == pytest.approx(float(s.rp), rel=1e-13, abs=1e-12)


def test_a_spec_toml_is_generated_into_the_cache_once(edits, tmp_path, monkeypatch, capsys) -> None:
    monkeypatch.setenv("PDLSYM_CACHE_DIR", str(tmp_path / "cache"))
    spec, module = edits["second_harmonic"]
    capsys.readouterr()
    m = Model(spec=spec)
    err = capsys.readouterr().err
    assert "generating spec second_harmonic.toml" in err
    # one render cache: the module is the entry `pdlsym generate` reads, nothing beside it
    cached = list((tmp_path / "cache" / "render").glob("second_harmonic-*.py"))
    assert len(cached) == 1 and not (tmp_path / "cache" / "generated").exists()
    head, body = cached[0].read_bytes().split(b"\n", 1)
    assert head.startswith(b"# pdlsym render cache entry")
    assert body == module.read_bytes()  # the same render as generate --out
    monkeypatch.setattr(solution, "_BOUND", {})  # a fresh process: only the file cache is left
    m2 = Model(spec=spec)
    assert "generating" not in capsys.readouterr().err
    s, s2 = m.stress(m.b, 0.2, 60.0, Step(1e-7)), m2.stress(m.b, 0.2, 60.0, Step(1e-7))
    assert s.rr == s2.rr
