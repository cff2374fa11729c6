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

extensions = ["sphinx.ext.autodoc", "sphinx.ext.napoleon", "myst_parser", "breathe"]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = ["requirements.txt"]

napoleon_google_docstring = False
napoleon_numpy_docstring = True
napoleon_use_ivar = True  # "Attributes" as fields: dataclass fields are documented once
autodoc_member_order = "bysource"
autodoc_typehints = "description"

myst_heading_anchors = 3

# Short attribute names exist on several classes (Capsule.a and DHRow.a, ...): a bare reference
# to one is ambiguous, and Sphinx resolves it to the first; that is not a defect of the reference.
suppress_warnings = ["ref.python"]

html_theme = "alabaster"
html_title = f"directik {release}"


def _no_search_page(app):
    # docs/search.md (the solver's design notes) is the page "search"; Sphinx's own search page
    # has the same name and would overwrite it.
    if hasattr(app.builder, "search"):
        app.builder.search = False


# The C++ reference (cpp_api.rst): Doxygen reads the public headers into XML, Breathe renders it.
_ROOT = Path(__file__).resolve().parent.parent
_DOXYGEN_XML = _ROOT / "build" / "doxygen" / "xml"
breathe_projects = {"directik": str(_DOXYGEN_XML)}
breathe_default_project = "directik"
breathe_domain_by_extension = {"hpp": "cpp"}


def _run_doxygen(app):
    import subprocess

    out = _DOXYGEN_XML.parent
    out.mkdir(parents=True, exist_ok=True)
    settings = "\n".join([
        f"INPUT = {_ROOT / 'cpp' / 'include' / 'directik'}", "FILE_PATTERNS = *.hpp", "GENERATE_XML = YES",
        "GENERATE_HTML = NO", "GENERATE_LATEX = NO", f"OUTPUT_DIRECTORY = {out}", "XML_OUTPUT = xml",
        "EXTRACT_ALL = YES", "QUIET = YES", "WARNINGS = NO", "WARN_IF_UNDOCUMENTED = NO", "WARN_IF_DOC_ERROR = NO",
        "WARN_NO_PARAMDOC = NO", "EXCLUDE_SYMBOLS = detail", "ENABLE_PREPROCESSING = YES"])
    # Doxygen's own remarks (undocumented parameters, URDF tag names read as HTML) are not the
    # reference's errors; Sphinx's warnings are, and -W makes them fatal.
    subprocess.run(["doxygen", "-"], input=settings, text=True, check=True, cwd=out, capture_output=True)


def setup(app):
    app.connect("builder-inited", _no_search_page)
    app.connect("builder-inited", _run_doxygen)
