"""Sphinx configuration of the pdlsym documentation site (``make docs``)."""

from pdlsym import __version__

project = "pdlsym"
author = "the pdlsym developers"
copyright = "the pdlsym developers (MIT licence)"
release = version = __version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "numpydoc",
    "myst_parser",
]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build"]
# the Markdown pages are also read on GitHub: $...$ math and heading anchors as there
myst_enable_extensions = ["dollarmath"]
myst_heading_anchors = 3

autodoc_member_order = "bysource"
autodoc_typehints = "none"  # the numpydoc sections state the types
autosummary_generate = False
numpydoc_show_class_members = False
numpydoc_xref_param_type = False

html_theme = "alabaster"
html_title = f"pdlsym {release}"
html_static_path: list[str] = []
