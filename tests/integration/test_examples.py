"""The shipped examples (``examples/``) run as a user runs them, each as its own process.

margin_vs_mass: the critical mass of the steel cone in clay, 4.949 kg (the seed's value);
fin_sweep: the best Delta never falls as gamma_max grows (the feasible set only grows, so the
maximum cannot fall: an invariant that needs no reference); design_penetrator: the report is
written; opti_default_design and opti_deepest_body: IPOPT succeeds and the deepest body's
margin target is the active constraint, met at 300 m/s (the in-process routes of both
scripts are checked against second routes in test_opti.py).
"""

import math
import os
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow


EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _run(module: str, *args, timeout: int = 900) -> str:
    r = subprocess.run([sys.executable, str(EXAMPLES / f"{module}.py"), *args],
                       capture_output=True, text=True, env=dict(os.environ), check=False,
                       timeout=timeout)
    assert r.returncode == 0, r.stderr
    return r.stdout


def test_margin_vs_mass(tmp_path):
    out = _run("margin_vs_mass", str(tmp_path / "m.png"))
    assert "critical mass" in out and (tmp_path / "m.png").stat().st_size > 1000
    assert math.isclose(float(out.splitlines()[0].split()[2]), 4.949, rel_tol=1e-3)


def test_fin_sweep(tmp_path):
    out = _run("fin_sweep", str(tmp_path / "f.png"))
    assert (tmp_path / "f.png").stat().st_size > 1000
    for line in out.splitlines():
        assert line.startswith("N = "), line
        vals = [float("nan") if v == "infeasible" else float(v)
                for v in line.split("Delta* =")[1].split("(")[0].replace(",", " ").split()]
        feasible = [v for v in vals if v == v]
        assert len(feasible) >= 4, line
        # IPOPT's tolerance on the objective: 1e-8 relative; the starts differ with gamma_max
        assert all(b >= a - 1e-6 for a, b in zip(feasible, feasible[1:])), line


def test_design_penetrator(tmp_path):
    _run("design_penetrator", str(tmp_path / "p.pdf"))
    assert (tmp_path / "p.pdf").stat().st_size > 10_000


def test_opti_default_design():
    out = _run("opti_default_design")
    assert out.startswith("Solve_Succeeded") and "Delta = 0.0667" in out


def test_opti_deepest_body():
    out = _run("opti_deepest_body")
    assert out.startswith("Solve_Succeeded") and "active: margin_at_300" in out
    assert "Delta: 0.030000 at 300 m/s" in out


def test_every_example_is_run_here():
    ran = {n[len("test_"):] for n in globals() if n.startswith("test_")}
    assert {p.stem for p in EXAMPLES.glob("*.py")} <= ran


def test_readme_script(tmp_path, monkeypatch):
    """The script in the README's "Scripts" section runs as printed (in a scratch directory:
    it writes body.png and alpha.png)."""
    readme = (Path(__file__).resolve().parents[2] / "README.md").read_text()
    code = readme.split("```python\n", 1)[1].split("```", 1)[0]
    monkeypatch.chdir(tmp_path)
    exec(compile(code, "README.md", "exec"), {"__name__": "readme"})
    assert (tmp_path / "body.png").stat().st_size > 1000
    assert (tmp_path / "alpha.png").stat().st_size > 1000
