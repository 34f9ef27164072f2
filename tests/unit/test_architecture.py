"""The layering of the package (README, "Architecture"), checked on the source.

limstab.models (the physics) imports no other layer and no plotting; limstab.reports (figures
and PDFs) may read limstab.models but not limstab.design; limstab.design (the design problem,
the case files and the command line) may import both. No module imports another module's
private (underscore) names. The check parses every module (ast): it needs no import.
"""

from __future__ import annotations

import ast
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
LAYERS = ("models", "reports", "design")
ALLOWED = {"models": {"models"}, "reports": {"models", "reports"},
           "design": {"models", "reports", "design"}}
THIRD_PARTY = {"models": {"casadi", "numpy", "scipy", "sympy"},
               "reports": {"casadi", "numpy", "scipy", "matplotlib", "mpl_toolkits"},
               # design runs the work: a progress bar (tqdm) and Dask clusters (distributed)
               "design": {"casadi", "numpy", "scipy", "matplotlib", "tomli", "tomllib", "tqdm",
                          "distributed"}}


def _modules():
    for layer in LAYERS:
        for path in sorted((ROOT / layer).rglob("*.py")):
            yield layer, path


def _imports(layer: str, path: Path, root: Path = ROOT):
    """(imported module as 'limstab.<layer>....' or a top-level name, imported names, line)."""
    rel = path.relative_to(root).with_suffix("").parts  # e.g. ('models', 'bodies', 'cone')
    package = ["limstab", *rel[:-1]]
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            for a in node.names:
                yield a.name, (), node.lineno
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            yield mod, tuple(a.name for a in node.names), node.lineno


def violations(layer: str, path: Path, root: Path = ROOT) -> list:
    """Every import of ``path`` (in ``layer``) that breaks the layering, in words."""
    stdlib = set(sys.stdlib_module_names)
    out = []
    for mod, names, line in _imports(layer, path, root):
        top = mod.split(".")[0]
        where = f"{path.relative_to(root)}:{line} imports {mod}"
        if top == "limstab":
            target = mod.split(".")[1]
            if target not in ALLOWED[layer]:
                out.append(f"{where}: {layer} may not import {target}")
            out += [f"{where}: private name {n}" for n in names
                    if n.startswith("_") and not n.startswith("__")]
        elif top in ("models", "design", "reports"):
            out.append(f"{where}: import limstab.{mod} (the installed name)")
        elif top not in stdlib and top != "__future__" and top not in THIRD_PARTY[layer]:
            out.append(f"{where}: {layer} may not import {top}")
    return out


CASES = list(_modules())


@pytest.mark.parametrize("layer,path", CASES, ids=[str(p.relative_to(ROOT)) for _, p in CASES])
def test_layering(layer, path):
    assert violations(layer, path) == []


def test_an_upward_import_is_caught(tmp_path):
    """The check fails on the faults it exists for: models importing design (relative and
    absolute), reports importing design, a private name, plotting in the physics."""
    (tmp_path / "models" / "bodies").mkdir(parents=True)
    (tmp_path / "reports").mkdir()
    bad = tmp_path / "models" / "bodies" / "bad.py"
    bad.write_text("from ...design import nlp\nimport limstab.reports.figures\n"
                   "from ..loads import _kernel\nimport matplotlib\nfrom .cone import Cone\n")
    found = violations("models", bad, tmp_path)
    assert len(found) == 4, found
    assert any("may not import design" in v for v in found)
    rep = tmp_path / "reports" / "r.py"
    rep.write_text("from limstab.design.job import run_design\nfrom models.files import x\n")
    assert len(violations("reports", rep, tmp_path)) == 2


def test_the_check_sees_the_layers():
    """The parser resolves relative imports: models/loads.py reads limstab.models.stress,
    design/cli.py reads limstab.design.analysis and limstab.models.errors."""
    loads = {m for m, _, _ in _imports("models", ROOT / "models" / "loads.py")}
    cli = {m for m, _, _ in _imports("design", ROOT / "design" / "cli.py")}
    assert "limstab.models.stress" in loads
    assert {"limstab.design.analysis", "limstab.models.errors"} <= cli
