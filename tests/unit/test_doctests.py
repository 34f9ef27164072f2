"""The examples in the docstrings run (doctest), under the installed module names.

Collected by importing ``limstab`` and ``limstab.models``, ``limstab.design`` and
``limstab.reports`` module by module (not by pytest's ``--doctest-modules``, which would import the folders a second time
under their bare names). The scripts in ``examples/`` run as whole programs in
tests/integration/test_examples.py.
"""

from __future__ import annotations

import doctest
import importlib
import pkgutil

import limstab.design
import limstab.models
import limstab.reports
import pytest

# design/api is the top-level ``limstab`` (pyproject.toml), collected as itself below
SKIP = ("limstab.design.api",)


def _modules() -> list:
    names = ["limstab"]
    for pkg in (limstab.models, limstab.design, limstab.reports):
        names.append(pkg.__name__)
        for info in pkgutil.walk_packages(pkg.__path__, pkg.__name__ + "."):
            if not info.name.startswith(SKIP):
                names.append(info.name)
    return sorted(names)


FLAGS = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE


def _with_examples(names):
    """The modules whose docstrings (module, classes, functions) hold at least one example: a
    module without one would pass the test below by having nothing to run."""
    finder = doctest.DocTestFinder()
    return [n for n in names
            if any(t.examples for t in finder.find(importlib.import_module(n), n))]


MODULES = _with_examples(_modules())


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    result = doctest.testmod(importlib.import_module(name), optionflags=FLAGS, verbose=False)
    assert result.attempted > 0 and result.failed == 0, f"{result.failed} of {result.attempted} examples failed in {name}"


def test_the_public_objects_have_examples():
    """The entry points of the API carry a runnable example (so the test above runs them)."""
    from limstab.design import DesignSpec, Penetrator
    from limstab.models import Cone, penetration_depth, stability_margin
    from limstab.models.bodies import FinnedBody
    from limstab.models.loads import patch_loads
    from limstab.models.mesh import body_mesh
    from limstab.models.mesh_loads import mesh_loads
    from limstab.models.optimum import resistance

    for obj in (limstab.models, limstab.design, Penetrator, DesignSpec, Cone,
                penetration_depth, stability_margin, FinnedBody, patch_loads, body_mesh,
                mesh_loads, resistance):
        finder = doctest.DocTestFinder(recurse=False)
        tests = finder.find(obj, obj.__name__, globs={})
        assert sum(len(t.examples) for t in tests) > 0, f"{obj.__name__} has no example"


def test_the_theory_names_code_that_exists():
    """Every dotted name ``limstab.<package>.<module>[.<object>]`` the theory document cites
    (its "In the code" lines) imports and resolves: the document cannot drift from the code."""
    import importlib
    import re
    from importlib.resources import files

    text = (files("limstab.models") / "theory.md").read_text(encoding="utf-8")
    names = sorted(set(re.findall(r"`(limstab\.(?:models|design|reports)(?:\.\w+)+)`", text)))
    assert len(names) > 20
    for name in names:
        parts = name.split(".")
        for k in range(len(parts), 1, -1):  # the longest importable module prefix
            try:
                obj = importlib.import_module(".".join(parts[:k]))
                break
            except ModuleNotFoundError:
                continue
        for attr in parts[k:]:
            assert hasattr(obj, attr), name
            obj = getattr(obj, attr)
