"""`pdlsym fit` and `pdlsym prony` on files: units from CSV headers, JSON output, one-line
errors with exit status 2, atomic output files."""

import json

import numpy as np
import pytest

from pdlsym import Model, Rabotnov, Step, published
from pdlsym.cli import main
from pdlsym.fit import forward
from pdlsym.measured import read_curve
from pdlsym.prony_export import read_abaqus, read_febio


def run(argv, capsys):
    rc = main(argv)
    out = capsys.readouterr()
    return rc, out.out, out.err


def write(path, header, t, y):
    path.write_text(
        header + "\n" + "".join(f"{float(a)!r},{float(b)!r}\n" for a, b in zip(t, y, strict=True))
    )
    return str(path)


def test_fit_relaxation_csv_in_minutes_and_kPa(tmp_path, capsys):
    t = np.geomspace(1.0, 18000.0, 40)
    y = 680.0 * Rabotnov(0.5, 100.0, 0.3).relaxation(t)  # kPa
    f = write(tmp_path / "r.csv", "time (min),E [kPa]", t / 60.0, y)
    rc, out, err = run(["fit", f, "--json", "--plot", str(tmp_path / "fit.png")], capsys)
    assert rc == 0, err
    d = json.loads(out)
    assert d["unit"] == "kPa" and d["unit_factor"] == 1e3  # the curve stays in kPa
    for k, v in {"gamma": 0.5, "tau": 100.0, "relaxed_ratio": 0.3, "E0": 680e3}.items():
        assert d["params"][k] == pytest.approx(v, rel=1e-5)
    assert (tmp_path / "fit.png").stat().st_size > 0


def test_fit_force_relaxation_with_fixed_kernel_part(tmp_path, capsys):
    m = Model.paper()
    load = Step(published.U0_PER_H_1N * m.h)
    t = np.geomspace(1.0, 600.0, 30)
    y = forward("force-relaxation", [Rabotnov(0.3, 550.0)], [7e5], t, model=m, load=load)[0]
    f = write(tmp_path / "F.csv", "t_s,F_N", t, y)
    rc, out, err = run(
        [
            "fit",
            f,
            "--kind",
            "force-relaxation",
            "--load",
            f"step:{published.U0_PER_H_1N}*h",
            "--fix",
            "relaxed_ratio=0",
            "--json",
        ],
        capsys,
    )
    assert rc == 0, err
    d = json.loads(out)
    assert d["params"]["E0"] == pytest.approx(7e5, rel=1e-5)
    assert d["params"]["tau"] == pytest.approx(550.0, rel=1e-5)


@pytest.mark.parametrize(
    "body,match",
    [
        (
            "t [s],R\n1,1\n3,0.9\n2,0.8\n4,0.7\n5,0.6\n",
            r"column 't \[s\]', row 4: time 2.0 is not after 3.0",
        ),
        ("t [s],R\n1,1\n2,nan\n3,0.8\n4,0.7\n5,0.6\n", r"column 'R', row 3: 'nan' is out of range"),
        ("t [s],R\n1,1\n2,0.9\n", r"2 data row\(s\) is too few points"),
        (
            "t [s],F [N]\n1,1\n2,0.9\n3,0.8\n4,0.7\n5,0.6\n",
            r"column 'F \[N\]' has unit 'N', which does not fit kind='relaxation'",
        ),
        ("t [fortnight],R\n1,1\n2,0.9\n3,0.8\n4,0.7\n5,0.6\n", r"time unit 'fortnight'"),
    ],
)
def test_bad_csv_is_one_line_exit_2(tmp_path, capsys, body, match):
    f = tmp_path / "bad.csv"
    f.write_text(body)
    with pytest.raises(ValueError, match=match):
        read_curve(f)
    rc, out, err = run(["fit", str(f)], capsys)
    assert rc == 2 and out == "" and len(err.strip().splitlines()) == 1
    assert err.startswith("pdlsym fit: error:")


def test_tooth_creep_from_the_cli_with_the_tooth_options(tmp_path, capsys):
    """The crest displacement (um) of a paraboloid root under 1 N held 2 mm above the crest,
    made by Tooth.motion with the true kernel, fitted by `pdlsym fit --kind tooth-creep`."""
    from pdlsym import CrownForce, Root, Tooth

    t = np.geomspace(1.0, 3600.0, 10)
    true = Tooth(Model(kernel=Rabotnov(0.5, 200.0, 0.3), E0=5e5), Root.paraboloid())
    u = true.motion(t, CrownForce(Step(1.0), at=-2e-3)).displacement(0.0) * 1e6
    f = write(tmp_path / "c.csv", "t [s],u [\u00b5m]", t, u)
    rc, out, err = run(["fit", f, "--kind", "tooth-creep", "--at=-2mm", "--json"], capsys)
    assert rc == 0, err
    d = json.loads(out)
    assert d["unit"] == "\u00b5m"
    for k, v in {"gamma": 0.5, "tau": 200.0, "relaxed_ratio": 0.3, "E0": 5e5}.items():
        assert d["params"][k] == pytest.approx(v, rel=1e-5), k
    rc, _, err = run(["fit", f, "--at=-2mm"], capsys)  # a tooth option for another kind
    assert rc == 2 and "--at=-2mm is invalid for --kind relaxation" in err


def test_tooth_creep_through_the_3d_tooth(tmp_path, capsys):
    """The same fit through the 3-D tooth (--model 3d): the curve made by Tooth3D's creep is
    recovered; the 3-D options are refused for another kind and --apex closed for slices."""
    from pdlsym import CrownForce, Root, Tooth3D

    t = np.geomspace(1.0, 3600.0, 8)
    true = Tooth3D(
        Model(kernel=Rabotnov(0.5, 200.0, 0.3), E0=5e5), Root.paraboloid(), apex="closed"
    )
    u = true.motion(t, CrownForce(Step(1.0))).displacement(0.0) * 1e6
    f = write(tmp_path / "c.csv", "t [s],u [\u00b5m]", t, u)
    argv = ["fit", f, "--kind", "tooth-creep", "--model", "3d", "--apex", "closed", "--json"]
    rc, out, err = run(argv, capsys)
    assert rc == 0, err
    d = json.loads(out)
    for k, v in {"gamma": 0.5, "tau": 200.0, "relaxed_ratio": 0.3, "E0": 5e5}.items():
        assert d["params"][k] == pytest.approx(v, rel=1e-5), k
    rc, _, err = run(["fit", f, "--model", "3d"], capsys)
    assert rc == 2 and "--model=3d is invalid for --kind relaxation" in err
    rc, _, err = run(["fit", f, "--kind", "tooth-creep", "--apex", "closed"], capsys)
    assert rc == 2 and "apex='closed' is out of range for --model slices" in err


def test_prony_cli_formats_parse(tmp_path, capsys):
    rc, out, err = run(["prony", "--terms", "6", "--range", "1s:5h", "--format", "abaqus"], capsys)
    assert rc == 0 and "max |R - R_Prony|" in err
    m = read_abaqus(out)
    g, tau = m.shear.moduli, m.shear.times
    assert len(g) == 6 and m.bulk.moduli == g and m.bulk_kind == "same"
    target = tmp_path / "pdl.feb"
    rc, out, _ = run(
        ["prony", "--format", "febio", "--E0", "680kPa", "--nu", "0.49", "--out", str(target)],
        capsys,
    )
    assert rc == 0 and out == ""
    m2 = read_febio(target.read_text())
    g0, g2, tau2 = m2.shear.equilibrium, m2.shear.moduli, m2.shear.times
    assert g2 == g and tau2 == tau and g0 + sum(g2) == pytest.approx(1.0, abs=1e-15)
    rc, _, err = run(["prony", "--terms", "8", "--format", "febio"], capsys)
    assert rc == 2 and "terms <= 6" in err


def _strict(text: str):
    """json.loads that refuses Infinity/NaN (what JSON parsers other than Python's do)."""

    def refuse(const):
        raise ValueError(f"not JSON: {const}")

    return json.loads(text, parse_constant=refuse)


def test_fit_json_of_a_constant_curve_is_strict_json(tmp_path, capsys):
    """A constant curve leaves the Prony errors infinite: printed as null, not Infinity."""
    data = tmp_path / "const.csv"
    data.write_text("t_s,sigma_Pa\n" + "".join(f"{i * 100.0},5.0\n" for i in range(20)))
    assert main(["fit", str(data), "--kernel", "prony", "--json"]) == 0
    out = _strict(capsys.readouterr().out)
    assert None in out["stderr"].values()


def test_json_dump_maps_non_finite_numbers_to_null():
    import io

    from pdlsym.cli import jsonout

    buf = io.StringIO()
    obj = {"a": float("inf"), "b": [np.nan, 1.0, np.float64(-np.inf)], "c": np.array([np.inf, 2])}
    jsonout.dump(obj, buf)
    assert _strict(buf.getvalue()) == {"a": None, "b": [None, 1.0, None], "c": [None, 2.0]}
