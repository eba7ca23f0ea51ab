"""The examples in the package's docstrings run and print what they show."""

import doctest
import importlib
import pkgutil

import pytest

import scara

_FINDER = doctest.DocTestFinder()


def _modules_with_examples():
    names = ["scara"] + [m.name for m in pkgutil.walk_packages(scara.__path__, prefix="scara.")]
    return sorted(n for n in names if any(t.examples for t in _FINDER.find(importlib.import_module(n))))


@pytest.mark.parametrize("name", _modules_with_examples())
def test_docstring_examples(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.attempted > 0
    assert result.failed == 0, f"{result.failed} of {result.attempted} docstring examples failed in {name}"


# Characters of an example line that fit the API page's code blocks at 1280 px (measured on the built
# page: a module's example block is 686 px wide, one inside a function or class 654 px, about 71
# characters of the theme's monospace; a method's sits one level deeper still).
EXAMPLE_WIDTH = {0: 76, 1: 70, 2: 66}


def _wide_example_lines(module):
    wide = []
    for test in _FINDER.find(module):
        depth = min(test.name.count(".") - module.__name__.count("."), 2)
        for ex in test.examples:
            lines = [">>> " + line if i == 0 else "... " + line for i, line in enumerate(ex.source.splitlines())]
            lines += ex.want.splitlines()
            wide += [(test.name, len(s)) for s in lines if len(s) > EXAMPLE_WIDTH[depth]]
    return wide


@pytest.mark.parametrize("name", _modules_with_examples())
def test_docstring_examples_fit_the_api_page(name):
    wide = _wide_example_lines(importlib.import_module(name))
    assert not wide, f"example lines wider than the API page's code blocks (object, characters): {wide}"
