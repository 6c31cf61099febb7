"""Units where a bare number is ambiguous: a root displacement needs a length unit or ``*h``,
in ``stress --load`` and ``sweep --param u0`` alike (one parser, pdlsym.cli.units)."""

from __future__ import annotations

import csv
import io

import pytest

from pdlsym import Model, Step, cli, published
from pdlsym.cli import stress as stress_cli
from pdlsym.cli import sweep as sweep_cli
from pdlsym.cli.units import parse_displacement

H = published.ROOT_HEIGHT


@pytest.mark.parametrize(
    ("text", "metres"),
    [
        ("18.15e-6*h", 18.15e-6 * H),
        ("18.15e-6 * h", 18.15e-6 * H),
        ("0.236um", 0.236e-6),
        ("0.236µm", 0.236e-6),
        ("2.4e-7m", 2.4e-7),
        ("1mm", 1e-3),
    ],
)
def test_displacement_with_unit_or_height_marker(text, metres):
    assert parse_displacement(text, name="u0", h=H) == pytest.approx(metres, rel=1e-15)


@pytest.mark.parametrize("text", ["18.15e-6", "1N", "2h", "1*", "x*h", "1e-6*hh"])
def test_bare_or_foreign_displacement_is_refused(text):
    with pytest.raises(ValueError, match=r"^u0=") as exc:
        parse_displacement(text, name="u0", h=H)
    assert "\n" not in str(exc.value)
    if text == "18.15e-6":
        assert "ambiguous" in str(exc.value) and "*h" in str(exc.value)


def test_height_marker_needs_a_fixed_height():
    with pytest.raises(ValueError, match=r"needs a fixed root height"):
        parse_displacement("1e-5*h", name="u0", h=None)


def test_stress_and_sweep_read_u0_the_same_way():
    for text in ("18.15e-6*h", "0.236um"):
        load = stress_cli.parse_load(f"step:{text}", H)
        _, u0 = sweep_cli.parse_param(f"u0={text}", sampling=False, h=H)
        assert isinstance(load, Step) and load.u0 == u0


@pytest.mark.parametrize(
    "argv",
    [
        ["stress", "--t", "1h", "--load", "step:18.15e-6"],
        ["stress", "--t", "1h", "--load", "ramp:2e-7:1min"],
        ["sweep", "--param", "u0=18.15e-6", "--quantity", "srr_outer", "--t", "1h"],
        ["sweep", "--param", "u0=1e-6:2e-6:3", "--quantity", "srr_outer", "--t", "1h"],
        # *h multiplies a fixed h only
        ["sweep", "--param", "h=10mm:14mm:3", "--param", "u0=18.15e-6*h"]
        + ["--quantity", "srr_outer", "--t", "1h"],
    ],
)
def test_cli_refuses_a_bare_displacement_in_one_line(argv, capsys, tmp_path):
    if argv[0] == "sweep":
        pytest.importorskip("xarray")
        argv = [*argv, "--out", str(tmp_path / "x.nc")]
    assert cli.main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"pdlsym {argv[0]}: error:") and "\n" not in err
    assert "u0" in err or "load amplitude" in err


def test_stress_with_height_marker_is_the_papers_load(capsys):
    assert cli.main(["stress", "--t", "1h", "--r", "inner", "--load", "step:18.15e-6*h"]) == 0
    row = next(csv.DictReader(io.StringIO(capsys.readouterr().out)))
    m = Model.paper()
    expected = m.stress(m.b, 0.0, 3600.0, Step(18.15e-6 * m.h)).rr
    assert float(row["sigma_rr_Pa"]) == pytest.approx(float(expected), rel=1e-14)
