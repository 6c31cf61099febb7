"""NetCDF outputs: CF global attributes, compression, coordinates without _FillValue;
StressField.to_xarray labels; the sweep progress bar in logs."""

from __future__ import annotations

import io

import numpy as np
import pytest

import pdlsym
from pdlsym import Model, Step, cli, netcdf
from pdlsym.sweep.runners import ProgressBar

xr = pytest.importorskip("xarray")
netCDF4 = pytest.importorskip("netCDF4")

CF_GLOBALS = ("Conventions", "title", "history", "source", "references")


def _check_cf_file(path, argv_words=()):
    with netCDF4.Dataset(path) as nc:
        attrs = {k: nc.getncattr(k) for k in nc.ncattrs()}
        assert attrs["Conventions"].startswith("CF-1.")
        assert attrs["source"] == f"pdlsym {pdlsym.__version__}"
        assert "Bosiakov" in attrs["references"]
        for word in argv_words:
            assert word in attrs["history"]
        for name, var in nc.variables.items():
            if name in nc.dimensions or name in getattr(nc, "coordinates", ""):
                assert "_FillValue" not in var.ncattrs(), name
            elif var.ndim:
                assert var.filters()["zlib"], name
        coords = [n for n in nc.variables if n in nc.dimensions]
        assert coords and all("_FillValue" not in nc[n].ncattrs() for n in coords)
        return attrs


def test_sweep_file_is_cf_with_the_command_line(tmp_path, capsys):
    out = tmp_path / "study.nc"
    argv = ["sweep", "--param", "nu=0.3:0.49:3", "--param", "u0=0.2um,0.4um"]
    argv += ["--quantity", "srr_outer", "--t", "1h,2h", "--out", str(out), "--quiet"]
    assert cli.main(argv) == 0, capsys.readouterr().err
    attrs = _check_cf_file(out, ["pdlsym sweep", "u0=0.2um,0.4um", str(out)])
    assert attrs["title"].startswith("pdlsym parameter study")
    with netCDF4.Dataset(out) as nc:
        for c in ("nu", "u0", "t"):
            assert "_FillValue" not in nc[c].ncattrs()


def test_to_xarray_labels_every_point():
    m = Model.paper()
    r = np.linspace(m.b, m.b1, 4)
    phi = np.array([-0.5, 0.0, 1.0])
    t = np.array([0.0, 900.0, 7200.0])
    load = Step(2e-7)
    s = m.stress(r[:, None, None], phi[None, :, None], t[None, None, :], load)
    ds = s.to_xarray()
    assert ds["sigma_rr"].dims == ("r", "phi", "t")
    assert {ds[c].attrs["units"] for c in ("r", "phi", "t")} == {"m", "rad", "s"}
    assert all(ds[v].attrs["units"] == "Pa" for v in ds.data_vars)
    # each labelled value is the stress evaluated at that point alone
    for i, j, k in [(0, 0, 0), (3, 2, 1), (1, 1, 2), (2, 0, 2)]:
        point = m.stress(r[i], phi[j], t[k], load)
        sel = ds.sel(r=r[i], phi=phi[j], t=t[k])
        for comp, var in (("rr", "sigma_rr"), ("pp", "sigma_phiphi"), ("rp", "sigma_rphi")):
            assert float(sel[var]) == pytest.approx(float(getattr(point, comp)), rel=1e-12)


def test_to_xarray_of_other_grid_layouts():
    m = Model.paper()
    t = np.array([0.0, 3600.0, 7200.0])
    # t along axis 0, r along axis 1, phi scalar: dims still (r, phi, t)
    r = np.linspace(m.b, m.b1, 5)
    s = m.stress(r[None, :], 0.3, t[:, None], Step(2e-7))
    ds = s.to_xarray()
    assert ds["sigma_rr"].shape == (5, 1, 3)
    np.testing.assert_array_equal(ds["sigma_rr"].values[:, 0, :], s.rr.T)
    assert float(ds["phi"][0]) == 0.3
    d = m.displacement(m.b, np.array([0.0, 1.0]), 3600.0, Step(2e-7)).to_xarray()
    assert d["u_r"].shape == (1, 2, 1) and d["u_r"].attrs["units"] == "m"


def test_to_xarray_refuses_scattered_points():
    m = Model.paper()
    r = np.linspace(m.b, m.b1, 3)
    s = m.stress(r, 0.0, np.array([0.0, 60.0, 120.0]), Step(2e-7))  # r and t along one axis
    with pytest.raises(ValueError, match="needs a grid"):
        s.to_xarray()


def test_written_stress_field_is_cf_and_round_trips(tmp_path):
    m = Model.paper()
    s = m.stress(np.linspace(m.b, m.b1, 3)[:, None], np.array([0.0, 1.0]), 3600.0, Step(2e-7))
    ds = s.to_xarray()
    p = netcdf.write(ds, tmp_path / "s.nc")
    _check_cf_file(p)
    back = xr.load_dataset(p)
    np.testing.assert_array_equal(back["sigma_rr"].values, ds["sigma_rr"].values)
    assert not list(tmp_path.glob(".s.nc.*"))  # the temporary file is gone


class _Tty(io.StringIO):
    def isatty(self):
        return True


def test_progress_in_a_log_file_is_one_line_per_milestone():
    log = io.StringIO()
    bar = ProgressBar(1000, 0, True, stream=log)
    for _ in range(1000):
        bar.step()
    bar.close()
    text = log.getvalue()
    assert "\r" not in text
    lines = text.splitlines()
    assert len(lines) == ProgressBar.MILESTONES + 1  # 0 %, 10 %, ..., 100 %
    done = [int(line.split("] ")[1].split("/")[0]) for line in lines]
    assert done == list(range(0, 1001, 100))


def test_progress_on_a_terminal_redraws_one_line():
    tty = _Tty()
    bar = ProgressBar(5, 0, True, stream=tty)
    for _ in range(5):
        bar.step()
    bar.close()
    text = tty.getvalue()
    assert text.count("\r") == 6 and text.endswith("\n") and text.count("\n") == 1
