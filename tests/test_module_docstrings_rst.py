"""Every module docstring of the package is valid reStructuredText (the API page renders them as written).

A table whose text runs past its column's rule or an unclosed literal renders as an error box on the
API page; Sphinx only warns. docutils parses each docstring here, with Sphinx's roles (``:func:`x```)
replaced by literals of the same width (filled, not padded with blanks) so that tables keep their columns.
"""

import importlib
import io
import pkgutil
import re

import docutils.core
import pytest

import scara

ROLE = re.compile(r":(\w+):`([^`]*)`")
MODULES = sorted(m.name for m in pkgutil.walk_packages(scara.__path__, "scara.") if "_generated" not in m.name)


def _same_width_literal(match):
    return "``" + match.group(2) + "x" * len(match.group(1)) + "``"


@pytest.mark.parametrize("name", MODULES)
def test_module_docstring_is_valid_rst(name):
    doc = importlib.import_module(name).__doc__ or ""
    errors = io.StringIO()
    docutils.core.publish_doctree(ROLE.sub(_same_width_literal, doc),
                                  settings_overrides={"warning_stream": errors, "report_level": 2})
    assert errors.getvalue() == "", f"{name}: {errors.getvalue()}"
