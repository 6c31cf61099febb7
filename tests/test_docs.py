"""Documentation of the public API: every public function, method and class documents each of
its parameters in a numpydoc ``Parameters`` section (classes that are results: ``Attributes``),
and the docstrings' examples run (doctest)."""

from __future__ import annotations

import doctest
import importlib
import inspect
import re

import pytest

#: the public API: these modules' ``__all__`` (else their own public functions and classes)
MODULES = [
    "pdlsym",
    "pdlsym.model",
    "pdlsym.loads",
    "pdlsym.kernels",
    "pdlsym.forces",
    "pdlsym.inversion",
    "pdlsym.solution",
    "pdlsym.tooth",
    "pdlsym.tooth3d",
    "pdlsym.root",
    "pdlsym.fit",
    "pdlsym.netcdf",
]


def _public(mod):
    names = getattr(mod, "__all__", None)
    if names is None:
        names = [
            n
            for n, o in vars(mod).items()
            if not n.startswith("_")
            and (inspect.isfunction(o) or inspect.isclass(o))
            and o.__module__ == mod.__name__
        ]
    return [getattr(mod, n) for n in names if not n.startswith("__")]


def _parameters(obj) -> list[str]:
    try:
        sig = inspect.signature(obj)
    except (TypeError, ValueError):
        return []
    return [p for p in sig.parameters if p not in ("self", "cls")]


def _definitions():
    seen: set[int] = set()
    for mn in MODULES:
        for obj in _public(importlib.import_module(mn)):
            if id(obj) in seen or not callable(obj):
                continue
            seen.add(id(obj))
            name = f"{obj.__module__}.{obj.__qualname__}"
            yield name, obj, _parameters(obj)
            if not inspect.isclass(obj):
                continue
            for an, a in vars(obj).items():
                f = a.__func__ if isinstance(a, classmethod | staticmethod) else a
                if not an.startswith("_") and inspect.isfunction(f):
                    yield f"{name}.{an}", f, _parameters(f)


#: section header: a title line underlined with dashes (numpydoc)
_HEADER = re.compile(r"^([A-Z][A-Za-z ]+)\n-{3,}$", re.M)


def sections(doc: str) -> dict[str, str]:
    """numpydoc section title -> its text."""
    heads = list(_HEADER.finditer(doc))
    return {
        h.group(1): doc[h.end() : heads[i + 1].start() if i + 1 < len(heads) else len(doc)]
        for i, h in enumerate(heads)
    }


def documented_names(text: str) -> set[str]:
    """The parameter names of a Parameters/Attributes section (``a, b : type`` lines)."""
    names: set[str] = set()
    for line in text.splitlines():
        if line and not line[0].isspace():
            for part in line.split(":")[0].split(","):
                names.add(part.strip().lstrip("*"))
    return names


DEFINITIONS = list(_definitions())


def test_the_api_is_found():
    names = {n for n, _, _ in DEFINITIONS}
    assert {"pdlsym.model.Model.stress", "pdlsym.fit.fit_kernel", "pdlsym.loads.Step"} <= names


@pytest.mark.parametrize(("name", "obj", "params"), DEFINITIONS, ids=[d[0] for d in DEFINITIONS])
def test_every_parameter_is_documented(name, obj, params):
    if not params:
        return
    doc = inspect.getdoc(obj) or ""
    secs = sections(doc)
    # a class may document its fields as Parameters, Attributes (a result type) or both
    kinds = ["Parameters", "Attributes"] if inspect.isclass(obj) else ["Parameters"]
    found = [k for k in kinds if k in secs]
    assert found, f"{name} has no numpydoc {' or '.join(kinds)} section"
    names = set().union(*(documented_names(secs[k]) for k in found))
    missing = [p for p in params if p not in names and not p.startswith("_")]  # private: no
    assert not missing, f"{name}: {'/'.join(found)} does not document {missing}"


def test_section_parser_finds_missing_names():
    doc = "Summary.\n\nParameters\n----------\nx, y : float\n    Two.\n**kw\n    More.\n\nReturns\n-------\nfloat\n"
    secs = sections(doc)
    assert documented_names(secs["Parameters"]) == {"x", "y", "kw"}
    assert documented_names(secs["Returns"]) == {"float"}


@pytest.mark.parametrize("module", MODULES)
def test_docstring_examples_run(module):
    res = doctest.testmod(
        importlib.import_module(module), optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE
    )
    assert res.failed == 0
