"""Sphinx configuration of wheelrail's API reference (built by ``make api``: docs/api/build.py)."""

import re

project = "wheelrail"
extensions = ["sphinx.ext.autodoc", "numpydoc"]
autodoc_default_options = {"members": True, "ignore-module-all": True}  # each object on its defining module's page
autodoc_member_order = "bysource"
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_citation_re = r"(?!)"  # references [1]_ point across the docstrings of one module page: keep their labels
html_theme = "alabaster"
exclude_patterns = ["_build"]
# a References section lists a module's sources whether or not its text cites them by number (numpydoc's
# convention): an uncited footnote there is not a fault; every other warning fails the build
suppress_warnings = ["ref.footnote"]

#: |x| in a docstring is an absolute value, not a reStructuredText substitution
_ABS = re.compile(r"(?<![`|\\])\|(?=[^\s|])([^|\n]*?[^\s|\\])\|(?![`|])")


def _absolute_values(app, what, name, obj, options, lines):
    for i, line in enumerate(lines):
        if not line.lstrip().startswith("|"):  # (a table row keeps its bars)
            lines[i] = _ABS.sub(r"\\|\1\\|", line)


def setup(app):
    app.connect("autodoc-process-docstring", _absolute_values)
