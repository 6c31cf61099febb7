"""Sphinx configuration of the pdlsym documentation site (``make docs``)."""

import sys
import urllib.request
from pathlib import Path

from pdlsym import __version__

sys.path.insert(0, str(Path(__file__).resolve().parent))  # cli_parser for docs/cli.rst

project = "pdlsym"
author = "the pdlsym developers"
copyright = "the pdlsym developers (MIT licence)"
release = version = __version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "numpydoc",
    "myst_parser",
    "sphinxarg.ext",
    "sphinx.ext.intersphinx",
]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "_intersphinx"]
# the Markdown pages are also read on GitHub: $...$ math and heading anchors as there
myst_enable_extensions = ["dollarmath", "amsmath"]
myst_heading_anchors = 3

autodoc_member_order = "bysource"
autodoc_typehints = "none"  # the numpydoc sections state the types
autosummary_generate = False
numpydoc_show_class_members = False
# the types of the Parameters/Returns sections link to NumPy, SciPy, xarray and Python
numpydoc_xref_param_type = True
numpydoc_xref_aliases = {
    "ndarray": "numpy.ndarray",
    "Dataset": "xarray.Dataset",
    "DataArray": "xarray.DataArray",
    "Quantity": "pint.Quantity",
    "Path": "pathlib.Path",
    "callable": ":term:`python:callable`",
}
numpydoc_xref_ignore = "all"  # words other than the aliases and dotted names stay text

# intersphinx: the inventories of docs/_intersphinx (Python 3.11, SciPy 1.10, xarray 2023.01,
# from Debian's python3.11-doc, python-scipy-doc and python-xarray-doc; README there) first,
# so an offline `make docs -W` resolves them; the live one is tried when a file is missing.
# NumPy ships no inventory in a package: it is used when its site answers, else left out
# (the links to NumPy then stay text) -- intersphinx would otherwise warn and -W fail.
_INV = Path(__file__).resolve().parent / "_intersphinx"
intersphinx_mapping = {
    "python": ("https://docs.python.org/3/", (str(_INV / "python.inv"), None)),
    "scipy": ("https://docs.scipy.org/doc/scipy/", (str(_INV / "scipy.inv"), None)),
    "xarray": ("https://docs.xarray.dev/en/stable/", (str(_INV / "xarray.inv"), None)),
}
intersphinx_timeout = 5


def _reachable(url: str) -> bool:
    try:
        with urllib.request.urlopen(url, timeout=intersphinx_timeout):
            return True
    except OSError:
        return False


if _reachable("https://numpy.org/doc/stable/objects.inv"):
    intersphinx_mapping["numpy"] = ("https://numpy.org/doc/stable/", None)
else:  # numpydoc's own links to NumPy's glossary and pages would warn unresolved
    numpydoc_xref_aliases |= {
        "array_like": "numpy.typing.ArrayLike",
        "array-like": "numpy.typing.ArrayLike",
        "scalar": "numpy.generic",
    }

html_theme = "alabaster"
html_title = f"pdlsym {release}"
html_static_path: list[str] = []
