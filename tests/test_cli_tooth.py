"""`pdlsym tooth`: the table, CSV and JSON equal the library's numbers; bad input exits 2."""

import csv
import io
import json

import numpy as np
import pytest

from pdlsym import CrownForce, Model, Root, Tooth
from pdlsym.cli import main


def run(argv, capsys):
    rc = main(argv)
    out = capsys.readouterr()
    return rc, out.out, out.err


def test_csv_equals_the_library(capsys) -> None:
    rc, out, _ = run(
        ["tooth", "--root", "paraboloid", "--force", "1N", "--t", "0,0.25h,5h", "--format", "csv"],
        capsys,
    )
    assert rc == 0
    rows = list(csv.DictReader(io.StringIO(out)))
    tooth = Tooth(Model(), Root.paraboloid())
    t = np.array([0.0, 900.0, 18000.0])
    mo = tooth.motion(t, CrownForce(1.0))
    # the command line parses 13mm, 0.229mm: equal to the library's SI constants to rounding
    assert [float(r["t_s"]) for r in rows] == list(t)
    assert [float(r["u_crest_m"]) for r in rows] == pytest.approx(mo.u, rel=1e-12)
    assert [float(r["theta_rad"]) for r in rows] == pytest.approx(mo.theta, rel=1e-12)
    assert float(rows[0]["cr_depth_m"]) == pytest.approx(tooth.centre_of_resistance(), rel=1e-12)


def test_json_bodily_force_at_the_cr_and_options(capsys) -> None:
    rc, out, _ = run(
        ["tooth", "--root", "cone", "--crest-radius", "3.5mm", "--apex-radius", "1mm", "--at", "cr"]
        + ["--boundary", "as-printed", "--force", "0.5N", "--t", "1h", "--format", "json"],
        capsys,
    )
    assert rc == 0
    data = json.loads(out)
    tooth = Tooth(
        Model(boundary="as-printed"), Root.cone(3.5e-3, 13e-3, 0.229e-3, apex_radius=1e-3)
    )
    s = data["summary"]
    assert s["cr_depth_m"] == pytest.approx(tooth.centre_of_resistance(), rel=1e-12)
    assert s["translation_mobility_um_per_N"] == pytest.approx(
        1e6 / tooth.stiffness(0.0)[0, 0], rel=1e-12
    )
    row = data["rows"][0]
    assert row["rotation_centre_depth_m"] is None  # a translation
    assert row["u_crest_m"] == pytest.approx(row["u_apex_m"], rel=1e-12)


def test_table_from_a_csv_root(tmp_path, capsys) -> None:
    p = tmp_path / "r.csv"
    p.write_text("z_m,b_m\n0,0.004\n0.008,0.003\n0.014,0.001\n")
    rc, out, _ = run(["tooth", "--root", str(p), "--at=-5mm", "--t", "1h"], capsys)
    assert rc == 0
    tooth = Tooth(Model(), Root.from_csv(p))
    assert f"{tooth.centre_of_resistance() * 1e3:.3f} mm below the crest" in out
    assert "um/N" in out


@pytest.mark.parametrize(
    "argv,fragment",
    [
        (["--root", "cube"], "root='cube'"),
        (["--force", "1kg"], "unit 'kg'"),
        (["--apex-cutoff", "20mm"], "apex_cutoff="),
        (["--at", "tip"], "at='tip'"),
        (["--root", "missing.csv"], "not a file"),
        (["--nodes", "1"], "nodes="),
    ],
)
def test_bad_arguments_exit_2_with_one_line(argv, fragment, capsys) -> None:
    rc, out, err = run(["tooth", *argv], capsys)
    assert rc == 2 and out == ""
    assert fragment in err and err.count("\n") == 1
