"""The public docstrings are valid reStructuredText as numpydoc renders them for Sphinx.

``make docs`` runs Sphinx with ``-W``; this test finds the same class of mistakes without
Sphinx: ``|x|`` read as an undefined substitution, a bare ``*`` read as the start of
emphasis, an unbalanced literal.  Each docstring goes through numpydoc's Sphinx renderer and
docutils; any system message of level WARNING or above fails.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil

import pytest

docutils_core = pytest.importorskip("docutils.core")
numpydoc_sphinx = pytest.importorskip("numpydoc.docscrape_sphinx")

from docutils import nodes  # noqa: E402
from docutils.parsers.rst import directives, roles  # noqa: E402
from docutils.parsers.rst.directives.misc import Class  # noqa: E402

import pdlsym  # noqa: E402

# Sphinx's roles and directives are unknown to plain docutils: read them as literals.
for _role in ("func", "class", "meth", "mod", "data", "attr", "obj", "exc", "math", "ref"):
    roles.register_generic_role(_role, nodes.literal)
directives.register_directive("autosummary", Class)


def _public_objects():
    for info in pkgutil.walk_packages(pdlsym.__path__, "pdlsym."):
        if info.name.endswith("__main__") or any(p.startswith("_") for p in info.name.split(".")):
            continue
        mod = importlib.import_module(info.name)
        yield info.name, mod
        for name, obj in vars(mod).items():
            if name.startswith("_") or getattr(obj, "__module__", None) != mod.__name__:
                continue
            if inspect.isfunction(obj):
                yield f"{info.name}.{name}", obj
            elif inspect.isclass(obj):
                yield f"{info.name}.{name}", obj
                for attr, member in vars(obj).items():
                    if not attr.startswith("_") and (
                        inspect.isfunction(member) or isinstance(member, property)
                    ):
                        yield f"{info.name}.{name}.{attr}", member


def _messages(obj) -> list[str]:
    doc = inspect.getdoc(obj)
    if not doc:
        return []
    text = str(numpydoc_sphinx.get_doc_object(obj, doc=doc))
    tree = docutils_core.publish_doctree(
        text, settings_overrides={"report_level": 5, "halt_level": 5}
    )
    # undefined substitutions are reported by a transform, outside the tree
    found = [*tree.findall(nodes.system_message), *tree.transform_messages]
    return [
        m.astext().splitlines()[0]
        for m in found
        if m["level"] >= 2 and "Unknown directive type" not in m.astext()
    ]


# numpydoc's note on the free-form sections of module docstrings is not a rendering error
@pytest.mark.filterwarnings("ignore:Unknown section:UserWarning")
def test_public_docstrings_render_without_docutils_warnings():
    bad = {name: msgs for name, obj in _public_objects() if (msgs := _messages(obj))}
    assert not bad, bad


def test_checker_catches_a_substitution_and_a_bare_star():
    def f():
        """max |R - R_P| over shape (2, *t.shape)."""

    assert len(_messages(f)) == 2
