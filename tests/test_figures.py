"""Report figures: drawn into a given figure and returned, byte-reproducible files, and series
told apart without colour (markers, line styles)."""

from __future__ import annotations

import pytest

from pdlsym import Model, published

matplotlib = pytest.importorskip("matplotlib")
from matplotlib.colors import to_rgb  # noqa: E402

from pdlsym._plotting import OKABE_ITO, new_figure  # noqa: E402
from pdlsym.report import creep, figures  # noqa: E402
from pdlsym.report import tooth as whole_tooth  # noqa: E402

MODELS = {"rigid": Model.paper(), "as-printed": Model.paper().replace(boundary="as-printed")}


def _lines(fig):
    return [ln for ax in fig.axes for ln in ax.get_lines() if ln.get_label()[:1] != "_"]


# figure 3 in make test-long: the same drawing and saving code, another figure (~4 CPU-s)
@pytest.mark.parametrize("name", [pytest.param("figure3", marks=pytest.mark.long), "figure4"])
def test_two_renders_are_byte_identical(name, tmp_path):
    draw = getattr(figures, name)
    a, b = tmp_path / "a", tmp_path / "b"
    a.mkdir()
    b.mkdir()
    draw(MODELS, a)
    draw(MODELS, b)
    stem = "fig" + name[-1]
    files = sorted(p.name for p in a.iterdir())
    assert files == [f"{stem}.csv", f"{stem}.png", f"{stem}.svg"]
    for f in files:
        assert (a / f).read_bytes() == (b / f).read_bytes(), f
    svg = (a / f"{stem}.svg").read_bytes()
    assert b"<dc:date>" not in svg


@pytest.mark.parametrize(
    "draw",
    [
        lambda fig: figures.figure2(MODELS, fig=fig),
        lambda fig: figures.figure3(MODELS, fig=fig),
        lambda fig: figures.figure4(MODELS, fig=fig),
        lambda fig: creep.figure_creep(MODELS["rigid"], fig=fig)[0],
        lambda fig: whole_tooth.figure(MODELS["rigid"], fig=fig),
    ],
    ids=["fig2", "fig3", "fig4", "creep", "tooth"],
)
def test_draws_into_the_given_subfigure_and_returns_it(draw, tmp_path):
    parent = new_figure(figsize=(16, 10))
    left, right = parent.subfigures(1, 2)
    assert draw(right) is right
    assert right.axes and not left.axes  # drawn there, nowhere else
    assert not list(tmp_path.iterdir())  # no out: no files


def test_fig4_tells_nu_apart_without_colour():
    fig = figures.figure4(MODELS)
    ax1 = fig.axes[0]
    by_nu: dict[float, set] = {}
    for ln in ax1.get_lines():
        nu = float(ln.get_label().split(",")[0].split("=")[1])
        by_nu.setdefault(nu, set()).add((ln.get_marker(), ln.get_linestyle()))
    assert sorted(by_nu) == sorted(published.FIG4_NU)
    markers = [{m for m, _ in v} for v in by_nu.values()]
    assert all(len(m) == 1 for m in markers)  # one marker per nu, whatever the boundary
    assert len({next(iter(m)) for m in markers}) == len(by_nu)  # and a different one for each
    # the boundary conditions by line style, the same for every nu
    assert all({ls for _, ls in v} == {"-", "--"} for v in by_nu.values())


def test_line_colours_are_okabe_ito():
    palette = {to_rgb(c) for c in OKABE_ITO.values()}
    for fig in (figures.figure3(MODELS), figures.figure4(MODELS), figures.figure2(MODELS)):
        colours = {to_rgb(ln.get_color()) for ln in _lines(fig)}
        assert colours and colours <= palette
