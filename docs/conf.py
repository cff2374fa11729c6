"""Sphinx configuration: the API reference from the docstrings (autodoc + napoleon, numpydoc
style) and the Markdown pages of docs/ (myst-parser). Built with warnings as errors:

    python -m sphinx -W -b html docs build/docs

directik must be importable (installed, or PYTHONPATH=build/dev/site after a development build).
"""

import re
from pathlib import Path

project = "directik"
author = "The directik contributors"
_cmake = (Path(__file__).resolve().parent.parent / "CMakeLists.txt").read_text(encoding="utf-8")
release = version = re.search(r"project\(directik VERSION ([0-9.]+)", _cmake).group(1)

extensions = ["sphinx.ext.autodoc", "sphinx.ext.napoleon", "myst_parser"]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = ["requirements.txt"]

napoleon_google_docstring = False
napoleon_numpy_docstring = True
napoleon_use_ivar = True  # "Attributes" as fields: dataclass fields are documented once
autodoc_member_order = "bysource"
autodoc_typehints = "description"

myst_heading_anchors = 3

html_theme = "alabaster"
html_title = f"directik {release}"


def _no_search_page(app):
    # docs/search.md (the solver's design notes) is the page "search"; Sphinx's own search page
    # has the same name and would overwrite it.
    if hasattr(app.builder, "search"):
        app.builder.search = False


def setup(app):
    app.connect("builder-inited", _no_search_page)
