"""pdlsym.published: the paper's numbers read from the transcription without SymPy."""

from __future__ import annotations

import ast
import dataclasses
import math
import subprocess
import sys

import pytest

from pdlsym import Model, Rabotnov, published
from pdlsym import model as model_module

#: module constant -> label of the printed item it must equal
CONSTANTS = {
    "E0": "E0",
    "NU": "nu",
    "ROOT_HEIGHT": "h",
    "CREST_RADIUS": "crest_radius",
    "THICKNESS": "thickness",
    "DENSITY": "rho",
    "T0": "t0",
    "GAMMA": "gamma",
    "TAU": "tau_eps",
    "U0_PER_H_1N": "u0:1N",
    "U0_PER_H_5N": "u0:5N",
    "EPS": "eps",
    "RELAXATION_TIME": "relax_hours",
    "FIG4_TIME": "fig4:t3",
}


def test_module_imports_only_the_standard_library():
    tree = ast.parse(open(published.__file__, encoding="utf-8").read())
    roots = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            roots |= {a.name.split(".")[0] for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.level == 0:
            roots.add(node.module.split(".")[0])
    assert roots <= set(sys.stdlib_module_names), roots - set(sys.stdlib_module_names)


def test_import_does_not_load_sympy():
    code = "import sys, pdlsym.published; print('sympy' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_constants_agree_with_the_sympy_side_reader():
    """Two readers of the same file (tomllib here, the parser of pdlsym_derivation.paper)."""
    from pdlsym_derivation.paper import load_printed

    numbers = {it.label: it for it in load_printed() if it.kind == "number"}
    for name, label in CONSTANTS.items():
        assert getattr(published, name) == numbers[label].value, name
    assert set(published.FIG4_DIFF_LABELS.values()) == {
        lab for lab in numbers if lab.startswith("fig4:diff_nu")
    }
    for nu, label in published.FIG4_DIFF_LABELS.items():
        assert published.FIG4_DIFF[nu] == numbers[label].value
    plot_times = [numbers[f"t{k}"].value for k in range(1, 5)]
    assert list(published.FIG_TIMES) == plot_times == sorted(plot_times)
    assert published.FIG4_TIME in published.FIG_TIMES


def test_number_of_every_number_item():
    for label in published.labels():
        table = published.item(label)
        if table["kind"] == "number":
            assert published.number(label) == float(table["value"])
        else:
            with pytest.raises(TypeError, match=label):
                published.number(label)


def test_unknown_label_names_close_ones():
    with pytest.raises(KeyError) as exc:
        published.number("fig4:diff_nu0.4")
    assert "fig4:diff_nu0.45" in str(exc.value) and "fig4:diff_nu0.49" in str(exc.value)


def test_item_is_a_copy():
    published.item("E0")["value"] = -1.0
    assert published.number("E0") > 0


def test_repeated_quotes_agree():
    """The paper quotes several inputs twice (Sec. 2 and Sec. 2.1); the two must agree."""
    pairs = [(lab, lab.removesuffix(":sec2.1")) for lab in published.labels() if ":sec2.1" in lab]
    pairs = [(a, "E0" if b == "E" else b) for a, b in pairs]
    assert len(pairs) >= 5
    for a, b in pairs:
        assert published.number(a) == published.number(b), (a, b)


def test_runtime_defaults_are_the_published_numbers():
    """Until the runtime imports them itself, its defaults must equal the transcription."""
    m = Model()
    fields = {f.name: getattr(m, f.name) for f in dataclasses.fields(m)}
    assert fields["E0"] == published.E0 and fields["nu"] == published.NU
    assert fields["h"] == published.ROOT_HEIGHT and fields["rho"] == published.DENSITY
    assert fields["t0"] == published.T0
    assert math.isclose(fields["b1"] - fields["b"], published.THICKNESS, rel_tol=1e-12)
    assert model_module.CREST_RADIUS == published.CREST_RADIUS
    assert model_module.THICKNESS == published.THICKNESS
    assert model_module.ROOT_HEIGHT == published.ROOT_HEIGHT
    k = Rabotnov()
    assert (k.gamma, k.tau) == (published.GAMMA, published.TAU)
    from pdlsym.sweep import DEFAULT_U0_PER_H

    assert DEFAULT_U0_PER_H == published.U0_PER_H_1N
