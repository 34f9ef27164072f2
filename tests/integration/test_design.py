"""The main job end to end: ``limstab design`` on the embedded default case, its JSON, its
PDF report (pages, extractable text with the key numbers), and the example scripts."""

import json
import math
import os
import subprocess
import sys

import pytest

from design.cli import main

pypdf = pytest.importorskip("pypdf")
pytestmark = pytest.mark.slow  # three NLP solves and three simulations: about two minutes

BEST_KEYS = {"fins", "fin_vertex", "fin_gamma_deg", "span", "margin", "static_margin",
             "critical_mass", "drag", "depth", "base_area", "density", "x_c"}


@pytest.fixture(scope="module")
def design_run(tmp_path_factory):
    d = tmp_path_factory.mktemp("design")
    report = d / "report.pdf"
    import io
    from contextlib import redirect_stderr, redirect_stdout
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        rc = main(["design", "--json", "--report", str(report)])
    return rc, json.loads(out.getvalue()), err.getvalue(), report


def test_default_design_json(design_run):
    rc, res, err, report = design_run
    assert rc == 0
    assert "NLP: 4 fins" in err  # progress
    assert res["status"] == "Solve_Succeeded"
    assert set(res["best"]) == BEST_KEYS
    best = res["best"]
    assert best["margin"] > 0 and best["fins"] in (3, 4, 6)
    assert best["base_area"] == pytest.approx(0.005, rel=1e-8)
    assert best["fin_gamma_deg"] <= 85.0 + 1e-7 and "fin_gamma_max" in res["active_constraints"]
    for N, r in res["per_fin_count"].items():
        assert r["margin"] <= best["margin"] + 1e-12, N
    assert res["comparison"]["cone"]["margin"] < 0 < best["margin"]  # seed claim 3
    sk = res["skirt"]
    assert sk["margin"] == pytest.approx(best["margin"], abs=1e-5)
    assert sk["drag"] > best["drag"]  # seed claim 4: the same margin costs drag
    assert res["simulations"]["finned"]["verdict"] == "stable"
    assert res["simulations"]["cone"]["verdict"] == "unstable"
    assert res["report"] == str(report)
    sens = res["sensitivities"]
    assert set(sens) == {"dmargin_dmass", "dmargin_dlength", "dmargin_dbase_area"}
    assert sens["dmargin_dmass"] < 0  # seed claim 2: a lighter body has a larger margin


def test_report_pages_and_text(design_run):
    _, res, _, report = design_run
    reader = pypdf.PdfReader(str(report))
    assert len(reader.pages) == 8
    text = "\n".join(p.extract_text() for p in reader.pages)
    for phrase in ("Summary", "Drawings of the designed body", "The NLP, per fin count",
                   "Comparison", "Simulated motion", "Key formulas", "SHA-256",
                   "Studies: the seed's claims", "Delta* > 0 at"):
        assert phrase in text, phrase
    b = res["best"]
    assert f"{b['margin']:+.5f}" in text
    assert f"x_f = {b['fin_vertex']:.5f} m" in text
    assert "[design]" in text  # the case file is in the report


def test_bad_report_path_writes_nothing(capsys, tmp_path):
    rc = main(["design", "--report", str(tmp_path / "r.txt")])
    out, err = capsys.readouterr()
    assert rc == 2 and err.startswith("limstab: error: --report")
    rc = main(["design", "--report", str(tmp_path / "missing" / "r.pdf")])
    assert rc == 2
    assert os.listdir(tmp_path) == []


def test_examples_run(tmp_path):
    env = dict(os.environ)
    r = subprocess.run([sys.executable, "-m", "design.examples.margin_vs_mass",
                        str(tmp_path / "m.png")], capture_output=True, text=True, env=env,
                       check=False, timeout=600)
    assert r.returncode == 0, r.stderr
    assert "critical mass" in r.stdout and (tmp_path / "m.png").stat().st_size > 1000
    line = r.stdout.splitlines()[0]
    assert math.isclose(float(line.split()[2]), 4.949, rel_tol=1e-3)
    r = subprocess.run([sys.executable, "-m", "design.examples.design_penetrator",
                        str(tmp_path / "p.pdf")], capture_output=True, text=True, env=env,
                       check=False, timeout=900)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "p.pdf").stat().st_size > 10_000


@pytest.mark.parametrize("change, name", [
    (("mass = 9.0", "mass = -9.0"), "design.mass"),
    (("base_area = 0.0050", "base_area = 0.0010"), "design.base_area"),
    (("objective = \"margin\"", "objective = \"margin_worst\""), "design.speed_min"),
    (("fins = [3, 4, 6]", "fins = [1]"), "design.fins"),
    (("length = 1.0", "lenght = 1.0"), "design.lenght"),
])
def test_bad_design_input_is_one_line_naming_the_parameter(capsys, tmp_path, change, name):
    from design.case import default_design_case_text
    p = tmp_path / "bad.toml"
    p.write_text(default_design_case_text().replace(*change))
    rc = main(["design", str(p), "--quiet", "--report", str(tmp_path / "r.pdf")])
    out, err = capsys.readouterr()
    assert rc == 2 and out == "" and len(err.splitlines()) == 1, err
    assert err.startswith("limstab: error: ") and name in err
    assert sorted(os.listdir(tmp_path)) == ["bad.toml"]
