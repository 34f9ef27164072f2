"""The nominal and the robust design under scattered impacts (design/montecarlo/robust_study.py;
the design case's [dispersion] and [montecarlo] tables in design/case/design.py).

* The robust problem's box and speeds: the case's own, else the central 95 % of the
  dispersion, against scipy's truncated normal; no medium scatter and no box: no robust
  design, and a note that says what to give.
* The pairing statistic (McNemar's exact test) against the binomial sum written out.
* The Monte Carlo of each design is what ``limstab montecarlo`` computes for the same body in
  an impact case file (the second route: the CLI's case parser), and the two designs see the
  same sampled inputs.
* A design case with [dispersion] through ``limstab design``: the JSON's Monte Carlo, the
  robust design's least Delta over the box against the NLP's objective, and the report page.
"""

from __future__ import annotations

import io
import json
import math
from contextlib import redirect_stderr, redirect_stdout
from math import comb

import pytest
from limstab.design.case import default_design_case_text, parse_design_case, parse_penetration_case
from limstab.design.montecarlo.robust_box import CENTRAL, derived_box, derived_speeds, robust_spec
from limstab.design.montecarlo.robust_study import compare_designs, paired
from limstab.design.nlp import FinDesign
from limstab.models import InputError
from scipy.stats import truncnorm

try:
    import tomllib
except ModuleNotFoundError:  # pragma: no cover - Python < 3.11
    import tomli as tomllib

TARGET = """
[[target.layer]]
preset = "soft_clay"
[impact]
velocity = 150.0
obliquity_deg = 10.0
alpha_deg = 1.0
obliquities_deg = [10.0]
alphas_deg = [1.0]
"""
DISPERSION = """
[dispersion]
"impact.velocity" = { dist = "normal", mean = 150.0, std = 15.0 }
"impact.obliquity_deg" = { dist = "uniform", low = 0.0, high = 20.0 }
"target.layer[0].A1" = { dist = "uniform", low = 2160.0, high = 2640.0 }
"target.layer[0].C1" = { dist = "normal", mean = 1.5e5, std = 3.75e4 }
"""
"""A cheap scatter: a soft-clay half-space at 150 m/s (a finned body's impact takes about 2 s
once compiled)."""
STUDY_GRID = "obliquities_deg = [10.0]\nalphas_deg = [1.0]\n"
"""The design case's impact-study grid (an impact case has none)."""


def _case(extra: str = TARGET + DISPERSION, text: str | None = None):
    return parse_design_case(tomllib.loads((text or default_design_case_text()) + extra))


def test_a_design_case_takes_a_dispersion_and_a_montecarlo_table():
    case = _case(TARGET + DISPERSION + "[montecarlo]\nsamples = 12\nseed = 7\n")
    assert sorted(case.dispersion) == ["impact.obliquity_deg", "impact.velocity",
                                       "target.layer[0].A1", "target.layer[0].C1"]
    assert (case.montecarlo.samples, case.montecarlo.seed) == (12, 7)
    assert _case().montecarlo.samples == 100  # the default
    assert _case(TARGET).dispersion == {}


@pytest.mark.parametrize("extra, match", [
    (DISPERSION, r"\[dispersion\] without \[impact\]"),
    (TARGET + "[montecarlo]\nsamples = 10\n", r"\[montecarlo\] without \[dispersion\]"),
    (TARGET + DISPERSION + "[montecarlo]\nsamples = 0\n", r"montecarlo.samples = 0 must be"),
    (TARGET + DISPERSION + "[montecarlo]\nseed = -1\n", r"montecarlo.seed = -1 must be"),
    (TARGET + DISPERSION + "[montecarlo]\nsamples = 2.5\n", r"montecarlo.samples = 2.5"),
    (TARGET + DISPERSION + "[montecarlo]\nrepeat = 3\n", r"montecarlo.repeat"),
    (TARGET + '[dispersion]\n"target.layer[1].A1" = { dist = "fixed", value = 1.0 }\n',
     r"target has 1 layers"),
    (TARGET + '[dispersion]\n"mass.x_c" = { dist = "uniform", low = 0.5, high = 1.5 }\n',
     r"dispersion.mass.x_c.high = 1.5 is outside"),
])
def test_bad_tables_are_named(extra, match):
    with pytest.raises(InputError, match=match):
        _case(extra)


def test_the_derived_box_and_speeds_are_the_central_95_percent():
    """Box and speeds from the dispersion: the 2.5 % and 97.5 % quantiles, of the uniform by
    its formula and of the normal truncated to C1 >= 0 (and V > 0) by scipy's truncnorm
    (both routes are accurate to round-off: 1e-12 relative)."""
    case = _case()
    box = dict((n, (lo, hi)) for n, lo, hi in derived_box(case))
    assert set(box) == {"A1", "C1"}  # k does not scatter
    assert box["A1"] == pytest.approx((2160.0 + 480.0 * CENTRAL[0], 2160.0 + 480.0 * CENTRAL[1]),
                                      rel=1e-12)
    mean, std = 1.5e5, 3.75e4
    ref = truncnorm.ppf(CENTRAL, (0.0 - mean) / std, math.inf, loc=mean, scale=std)
    assert box["C1"] == pytest.approx(tuple(ref), rel=1e-12)
    vref = truncnorm.ppf(CENTRAL, -150.0 / 15.0, math.inf, loc=150.0, scale=15.0)
    assert derived_speeds(case) == pytest.approx(tuple(vref), rel=1e-12)
    spec, note = robust_spec(case)
    assert note == "" and spec.objective == "margin_robust" and spec.fins == case.spec.fins
    assert spec.medium_box == derived_box(case)
    assert (spec.speed_min, spec.speed_max) == derived_speeds(case)
    # the case's own box and speeds take precedence
    own = _case(TARGET + DISPERSION + "[design.medium_box]\nC1 = [1.0e4, 3.0e4]\n",
                text=default_design_case_text().replace(
                    'objective = "margin"',
                    'objective = "margin"\nspeed_min = 500.0\nspeed_max = 650.0'))
    assert derived_box(own) == (("C1", 1.0e4, 3.0e4),)
    assert derived_speeds(own) == (500.0, 650.0)


def test_without_medium_scatter_there_is_no_robust_design():
    case = _case(TARGET + '[dispersion]\n"impact.alpha_deg" = { dist = "normal", mean = 0.0, '
                 'std = 2.0 }\n')
    spec, note = robust_spec(case)
    assert spec is None
    assert "scatter box of the medium" in note and "target.layer[0]" in note
    assert "speed range" in note  # the impact speed does not scatter either
    # a fixed coefficient does not scatter: the same
    fixed = _case(TARGET + '[dispersion]\n"target.layer[0].A1" = { dist = "fixed", value = '
                  '1600.0 }\n"impact.velocity" = { dist = "uniform", low = 280.0, high = 320.0 }\n')
    spec, note = robust_spec(fixed)
    assert spec is None and "scatter box" in note and "speed range" not in note


def test_a_layer_coefficient_needs_a_layer_that_has_it():
    """A void layer has no coefficient to scatter, a frictionless one no k, and k stays in
    the medium's range [0, 5]: named when the case is read (design and impact cases)."""
    void = TARGET.replace('[[target.layer]]\npreset = "soft_clay"',
                          '[[target.layer]]\nvoid = true\nthickness = 1.0\n'
                          '[[target.layer]]\npreset = "soft_clay"')
    assert void != TARGET
    with pytest.raises(InputError, match=r"layer 0 is void"):
        _case(void + DISPERSION)
    k = '[dispersion]\n"target.layer[0].k" = { dist = "uniform", low = 0.1, high = 0.3 }\n'
    concrete = TARGET.replace('preset = "soft_clay"', 'preset = "concrete"')
    with pytest.raises(InputError, match=r"friction model 'none' has no k"):
        _case(concrete + k)
    with pytest.raises(InputError, match=r"dispersion.target.layer\[0\].k.high = 9 is outside"):
        _case(TARGET + k.replace("high = 0.3", "high = 9.0"))
    with pytest.raises(InputError, match=r"layer 0 is void"):
        parse_penetration_case(tomllib.loads(FINNED.format(beta=2.0, xf=0.5, gamma=80.0)
                                             + void.replace(STUDY_GRID, "") + DISPERSION))
    # k scattered on the soft clay: a box of three coefficients
    box = derived_box(_case(TARGET + DISPERSION + k.replace("[dispersion]\n", "")))
    assert [n for n, _, _ in box] == ["A1", "C1", "k"]


def test_half_a_speed_range_is_named():
    text = default_design_case_text().replace('objective = "margin"',
                                              'objective = "margin"\nspeed_min = 500.0')
    with pytest.raises(InputError, match="design.speed_min is given without design.speed_max"):
        _case(TARGET + DISPERSION, text=text)


def test_the_shipped_scatter_case_parses():
    from importlib.resources import files

    from limstab.design.case import load_design_case

    case = load_design_case(str(files("limstab.design.cases") / "design_scatter.toml"))
    spec, note = robust_spec(case)
    assert note == "" and case.montecarlo.samples == 100
    assert [n for n, _, _ in spec.medium_box] == ["A1", "C1"]
    assert case.medium.name == case.target.layers[0].medium.name  # no mixed media


def _rows(flags):
    """Rows with the given (outcome, margin) per sample."""
    return {i: {"outcome": o, "margin": m} for i, (o, m) in enumerate(flags)}


def test_paired_counts_and_mcnemar_against_the_binomial_sum():
    """a: 9 samples with Delta > 0 where b has not, b: 2 the other way; 5 both, 4 neither;
    p = 2 sum_{k<=2} C(11, k) / 2^11, written out. A failed sample (no outcome) and a sample
    without a Delta are left out of the pairs they have no value for."""
    a = ([("stopped", 0.1)] * 9 + [("stopped", -0.1)] * 2 + [("stopped", 0.2)] * 5
         + [("perforated", -0.3)] * 4 + [(None, None), ("stopped", None)])
    b = ([("stopped", -0.1)] * 9 + [("stopped", 0.1)] * 2 + [("stopped", 0.2)] * 5
         + [("perforated", -0.3)] * 4 + [("stopped", 0.1), ("stopped", 0.1)])
    out = paired(_rows(a), _rows(b))
    m = out["margin_positive"]
    assert (m["both"], m["a_only"], m["b_only"], m["neither"]) == (5, 9, 2, 4)
    assert m["p_value"] == pytest.approx(2 * sum(comb(11, k) for k in range(3)) / 2**11,
                                         rel=1e-12)
    s = out["stopped"]  # the failed sample is out; the one without a Delta is in
    assert (s["both"], s["a_only"], s["b_only"], s["neither"]) == (17, 0, 0, 4)
    assert s["p_value"] == 1.0


FINNED = """
[body]
kind = "finned"
length = 1.0
beta_deg = {beta}
fins = 4
fin_vertex = {xf}
fin_gamma_deg = {gamma}
[mass]
mass = 9.0
"""


def _design(body, objective, margin):
    return FinDesign(fins=body.fins, body=body, objective=objective, objective_value=margin,
                     margin=margin, status="given", iterations=0, active=(), violation=0.0,
                     solve_time=0.0)


@pytest.mark.slow
def test_each_design_runs_what_limstab_montecarlo_runs_for_its_body():
    """Two given finned bodies (no NLP): each design's Monte Carlo is ``run_montecarlo`` of
    the impact case file with that body, the same target, impact and dispersion (the CLI's
    route): the same case (every field but the source text), samples and seed, so the same
    rows (a pure function of them: test_montecarlo, workers and resume); the designs'
    sample i has the same inputs; the pairs add up."""
    from dataclasses import replace

    from limstab.design.montecarlo import run as montecarlo

    case = _case(TARGET + DISPERSION + "[montecarlo]\nsamples = 2\nseed = 5\n")
    bodies = {}
    for name, xf, gamma in (("nominal", 0.55, 80.0), ("robust", 0.7, 84.0)):
        text = (FINNED.format(beta=repr(math.degrees(case.beta)), xf=xf, gamma=gamma)
                + TARGET.replace(STUDY_GRID, "")
                + DISPERSION)
        pc = parse_penetration_case(tomllib.loads(text))
        bodies[name] = (pc, _design(pc.body, "margin", 0.01))
    said, calls = [], []
    real = montecarlo.run_montecarlo

    def spy(pc, samples, seed=0, **kw):
        calls.append((pc, samples, seed))
        return real(pc, samples, seed=seed, **kw)

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(montecarlo, "run_montecarlo", spy)
        cmp = compare_designs(case, None, said.append,
                              designs={n: d for n, (_, d) in bodies.items()})
    assert cmp.failures == {} and set(cmp.runs) == {"nominal", "robust"}
    assert len(calls) == 2
    for (name, (pc, _)), (got, samples, seed) in zip(bodies.items(), calls):
        assert (samples, seed) == (2, 5)
        # the design's case names its [medium] as the medium of the nose angle; the file
        # gives the angle itself: not inputs of an impact (the layers are)
        same = {k: getattr(pc, k) for k in ("medium", "beta_source", "source", "text")}
        assert replace(got, **same) == pc, name
        assert all(r["error"] == "" for r in cmp.runs[name].rows.values())
    pc = bodies["nominal"][0]  # and the file's own run: its first sample, bit for bit
    assert real(pc, 1, seed=5).rows[0] == cmp.runs["nominal"].rows[0]
    inputs = sorted(case.dispersion)
    for i in range(2):
        a, b = cmp.runs["nominal"].rows[i], cmp.runs["robust"].rows[i]
        assert [a[k] for k in inputs] == [b[k] for k in inputs]
    for v in cmp.paired.values():
        assert v["both"] + v["a_only"] + v["b_only"] + v["neither"] == 2
    assert any("2/2 samples" in m for m in said)
    d = json.loads(json.dumps(cmp.to_dict()))
    assert d["designs"]["robust"]["fin_vertex"] == 0.7 and d["samples"] == 2


def test_the_report_page_of_the_comparison(tmp_path):
    """The design report of a hand-made result with a comparison: the page is there, in the
    contents, and prints each design's probabilities with their intervals."""
    import pypdf
    from limstab.design.montecarlo import MonteCarlo, summarize
    from limstab.design.montecarlo.robust_study import DesignComparison
    from limstab.models.bodies import FinnedBody
    from limstab.reports.design_report import write_design_report

    from .test_report import hand_made_result

    res = hand_made_result()
    case = _case(TARGET + DISPERSION)
    runs = {}
    for name, shift in (("nominal", -0.02), ("robust", 0.01)):
        rows = {i: {"sample": i, "outcome": "stopped" if i % 3 else "perforated",
                    "depth": 0.5 + 0.01 * i, "lateral": 0.02 * i, "X": 0.1 * i, "Y": 0.01 * i,
                    "residual_speed": None if i % 3 else 50.0, "peak_deceleration_g": 9e3,
                    "margin": shift + 0.002 * (i - 10), "error": ""} for i in range(20)}
        runs[name] = MonteCarlo(rows=rows, computed=20, wall_time=2.0, seed=0,
                                statistics=summarize(list(rows.values()), 2.0, 20))
    body = FinnedBody(1.0, case.beta, 4, 0.6, math.radians(80.0))
    designs = {n: _design(body, "margin", 0.03) for n in runs}
    cmp = DesignComparison(designs=designs, box=(("C1", 1e4, 3e4),), speeds=(250.0, 350.0),
                           worst={n: {"margin": -0.01, "medium": "m", "speed": 250.0}
                                  for n in runs}, runs=runs,
                           paired=paired(runs["nominal"].rows, runs["robust"].rows),
                           samples=20, seed=0, notes=("a note for the page",))
    from dataclasses import replace

    res = replace(res, case=case, scattered=cmp)
    path = tmp_path / "r.pdf"
    write_design_report(res, str(path))
    pages = [p.extract_text() for p in pypdf.PdfReader(str(path)).pages]
    page = next(p for p in pages if "Scattered impacts: the nominal and the robust design" in p)
    p_nom = runs["nominal"].statistics["margin_positive"]
    assert f"{p_nom['p']:.3f} ({p_nom['low']:.3f}\u2013{p_nom['high']:.3f})" in page
    assert "McNemar" in page and "a note for the page" in page and "Figure 13." in page
    assert "Monte Carlo" in pages[0]  # the contents line


def test_a_job_without_a_robust_design_runs_the_nominal_one_alone(monkeypatch):
    """No medium scatter: the comparison has the nominal design and its Monte Carlo, no pairs,
    and the note; a Monte Carlo that fails is a failure entry, not the end of the job."""
    from limstab.design.montecarlo import run as montecarlo

    case = _case(TARGET + '[dispersion]\n"impact.alpha_deg" = { dist = "normal", mean = 0.0, '
                 'std = 2.0 }\n[montecarlo]\nsamples = 2\n')
    calls = []

    def fake(pc, samples, seed, workers, progress):
        calls.append((pc.body, samples, seed))
        raise InputError("montecarlo: injected")

    monkeypatch.setattr(montecarlo, "run_montecarlo", fake)
    from limstab.models.bodies import FinnedBody

    body = FinnedBody(1.0, case.beta, 4, 0.6, math.radians(80.0))
    cmp = compare_designs(case, _design(body, "margin", 0.02))
    assert list(cmp.designs) == ["nominal"] and cmp.paired is None and cmp.worst == {}
    assert calls == [(body, 2, 0)]
    assert cmp.failures == {"Monte Carlo: nominal design": "montecarlo: injected"}
    assert "no robust design" in cmp.notes[0]


@pytest.mark.slow
def test_limstab_design_with_a_dispersion(tmp_path):
    """The job end to end on a case with [dispersion] (4 fins, 2 samples): the JSON carries
    both designs; the robust design's least Delta over the box by the numeric analysis equals
    its NLP objective (the NLP's resolution differs from the default by up to 2e-6 of Delta,
    theory section 5: bound 1e-5) and is at least the nominal design's (it maximizes it);
    the report has the page."""
    from limstab.design.cli import main

    text = default_design_case_text().replace("fins = [3, 4, 6]", "fins = [4]")
    case = tmp_path / "case.toml"
    # A1 fixed: a box of C1 alone, two corners, half the robust NLP's graph (it runs in the
    # virtual machine in a test run); the four corners of an (A1, C1) box are test_nlp's
    one = DISPERSION.replace('"target.layer[0].A1" = { dist = "uniform", low = 2160.0, high = '
                             '2640.0 }\n', "")
    assert one != DISPERSION
    case.write_text(text + TARGET + one + "[montecarlo]\nsamples = 2\n")
    pdf = tmp_path / "r.pdf"
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        rc = main(["design", str(case), "--json", "--quiet", "--report", str(pdf)])
    assert rc == 0, err.getvalue()
    res = json.loads(out.getvalue())
    mc = res["montecarlo"]
    assert mc["failures"] == {} and mc["samples"] == 2
    # the box is the soft-clay layer's, [medium] the default clay: said
    assert any("bounds the coefficients of [medium] (clay)" in n for n in mc["notes"])
    nom, rob = mc["designs"]["nominal"], mc["designs"]["robust"]
    assert nom["fin_vertex"] == res["best"]["fin_vertex"]
    assert rob["objective"] == "margin_robust"
    assert rob["worst"]["margin"] == pytest.approx(rob["objective_value"], abs=1e-5)
    assert rob["worst"]["margin"] >= nom["worst"]["margin"] - 1e-5
    for d in (nom, rob):
        assert d["summary"]["samples"] == 2 and d["summary"]["failed"] == 0
    assert pdf.read_bytes()[:5] == b"%PDF-"


def test_one_body_for_both_designs_runs_one_monte_carlo(monkeypatch):
    """The robust optimum on the same body as the nominal one (both on the gamma bound, x_f
    set by the area): one Monte Carlo for both, every pair concordant, and a note. Bodies
    further apart than SAME_BODY are two designs."""
    from limstab.design.montecarlo import MonteCarlo, robust_study, summarize
    from limstab.design.montecarlo import run as montecarlo
    from limstab.models.bodies import FinnedBody

    case = _case(TARGET + DISPERSION + "[montecarlo]\nsamples = 3\n")
    rows = {i: {"sample": i, "outcome": "stopped", "depth": 1.0, "lateral": 0.0, "X": 0.0,
                "Y": 0.0, "residual_speed": None, "peak_deceleration_g": 1e3,
                "margin": 0.01 * (i - 1), "error": ""} for i in range(3)}
    calls = []

    def fake(pc, samples, seed, workers, progress):
        calls.append(pc.body)
        return MonteCarlo(rows=rows, computed=3, wall_time=1.0, seed=seed,
                          statistics=summarize(list(rows.values()), 1.0, 3))

    monkeypatch.setattr(montecarlo, "run_montecarlo", fake)
    monkeypatch.setattr(robust_study, "box_worst", lambda body, medium, spec: {
        "margin": 0.0, "medium": medium.name, "speed": spec.speed_min})
    g = math.radians(85.0)
    a = FinnedBody(1.0, case.beta, 4, 0.6, g)
    b = FinnedBody(1.0, case.beta, 4, 0.6 * (1 + 1e-10), g)
    cmp = compare_designs(case, None, designs={"nominal": _design(a, "margin", 0.02),
                                               "robust": _design(b, "margin_robust", 0.01)})
    assert calls == [a] and cmp.runs["robust"] is cmp.runs["nominal"]
    assert all(v["a_only"] == v["b_only"] == 0 for v in cmp.paired.values())
    assert any("one Monte Carlo serves both" in n for n in cmp.notes)
    c = FinnedBody(1.0, case.beta, 4, 0.6 * (1 + 1e-6), g)
    calls.clear()
    compare_designs(case, None, designs={"nominal": _design(a, "margin", 0.02),
                                         "robust": _design(c, "margin_robust", 0.01)})
    assert calls == [a, c]


def _fake_runs(monkeypatch, calls):
    """run_montecarlo replaced by three stopped samples (the comparison's logic is under
    test, not the impacts)."""
    from limstab.design.montecarlo import MonteCarlo, summarize
    from limstab.design.montecarlo import run as montecarlo

    def fake(pc, samples, seed, workers, progress):
        calls.append(pc.body)
        rows = {i: {"sample": i, "outcome": "stopped", "depth": 1.0, "lateral": 0.0,
                    "X": 0.0, "Y": 0.0, "residual_speed": None, "peak_deceleration_g": 1e3,
                    "margin": 0.01, "error": ""} for i in range(samples)}
        return MonteCarlo(rows=rows, computed=samples, wall_time=1.0, seed=seed,
                          statistics=summarize(list(rows.values()), 1.0, samples))

    monkeypatch.setattr(montecarlo, "run_montecarlo", fake)


def test_which_designs_are_solved_and_what_a_failure_leaves(monkeypatch):
    """The case's objective margin: the robust design is solved (margin_robust, the best's fin
    count, the derived box); the case's objective margin_robust: the nominal one is (margin,
    no box). A design that cannot be solved, or whose least Delta cannot be computed, is a
    failure entry, and the rest of the comparison stands."""
    from limstab.design.montecarlo import robust_study
    from limstab.design.nlp import DesignError
    from limstab.models.bodies import FinnedBody
    from limstab.models.simulation import IntegrationError

    solved, calls = [], []
    body = FinnedBody(1.0, 0.03, 4, 0.6, math.radians(80.0))
    other = FinnedBody(1.0, 0.03, 4, 0.65, math.radians(82.0))

    def solve(N, beta, medium, V, spec):
        solved.append((N, spec.objective, spec.fins, spec.medium_box))
        return _design(other, spec.objective, 0.01)

    monkeypatch.setattr(robust_study, "solve_fins", solve)
    monkeypatch.setattr(robust_study, "box_worst", lambda b, m, s: {"margin": 0.0,
                                                                    "medium": m.name,
                                                                    "speed": s.speed_min})
    _fake_runs(monkeypatch, calls)
    case = _case(TARGET + DISPERSION + "[montecarlo]\nsamples = 3\n")
    cmp = compare_designs(case, _design(body, "margin", 0.02))
    assert solved == [(4, "margin_robust", (4,), derived_box(case))]
    assert cmp.designs["robust"].body is other and calls == [body, other]
    assert "case's objective (margin)" in cmp.nominal_objective and "target.layer[0]" in \
        cmp.box_source
    # the case's own objective is the robust one
    text = default_design_case_text().replace(
        'objective = "margin"', 'objective = "margin_robust"\nspeed_min = 500.0\n'
        'speed_max = 650.0')
    rcase = _case(TARGET + DISPERSION + "[design.medium_box]\nC1 = [1.0e5, 2.0e5]\n",
                  text=text)
    solved.clear()
    cmp = compare_designs(rcase, _design(body, "margin_robust", 0.02))
    assert solved == [(4, "margin", (4,), ())]
    assert cmp.designs["robust"].body is body and cmp.designs["nominal"].body is other
    assert "robust one" in cmp.nominal_objective and "[design.medium_box]" in cmp.box_source

    def fail(N, beta, medium, V, spec):
        raise DesignError("IPOPT: Infeasible_Problem_Detected (injected)")

    def worst_fails(b, m, s):
        raise IntegrationError("stability: injected")

    monkeypatch.setattr(robust_study, "solve_fins", fail)
    monkeypatch.setattr(robust_study, "box_worst", worst_fails)
    calls.clear()
    cmp = compare_designs(case, _design(body, "margin", 0.02))
    assert cmp.failures == {"robust design": "IPOPT: Infeasible_Problem_Detected (injected)",
                            "least Delta over the box: nominal design": "stability: injected"}
    assert list(cmp.runs) == ["nominal"] and cmp.paired is None and calls == [body]


def test_the_plain_output_and_the_page_of_one_design(tmp_path, monkeypatch, capsys):
    """limstab design without --json prints a line per design's Monte Carlo; the report
    page of a comparison with one design and a failed Monte Carlo says "not computed"."""
    from dataclasses import replace

    import pypdf
    from limstab.design import job
    from limstab.design.cli import main
    from limstab.design.montecarlo.robust_study import DesignComparison
    from limstab.models.bodies import FinnedBody

    from .test_report import hand_made_result

    calls = []
    _fake_runs(monkeypatch, calls)
    case = _case(TARGET + '[dispersion]\n"impact.alpha_deg" = { dist = "normal", mean = 0.0, '
                 'std = 2.0 }\n[montecarlo]\nsamples = 3\n')
    body = FinnedBody(1.0, case.beta, 4, 0.6, math.radians(80.0))
    cmp = compare_designs(case, _design(body, "margin", 0.02))
    # (the hand-made trajectories are for the report only: no simulations in the JSON)
    res = replace(hand_made_result(), case=case, scattered=cmp, trajectories={})
    monkeypatch.setattr(job, "run_design", lambda *a, **kw: res)
    pdf = tmp_path / "r.pdf"
    assert main(["design", "--quiet", "--report", str(pdf)]) == 0
    out = capsys.readouterr().out
    assert "Monte Carlo nominal  (3 samples): P(Delta > 0) = 1 [" in out
    failed = DesignComparison(designs=cmp.designs, box=(), speeds=None, worst={}, runs={},
                              paired=None, samples=3, seed=0, notes=cmp.notes,
                              failures={"Monte Carlo: nominal design": "injected"})
    write_path = tmp_path / "f.pdf"
    from limstab.reports.design_report import write_design_report

    write_design_report(replace(res, scattered=failed), str(write_path))
    text = " ".join(p.extract_text() for p in pypdf.PdfReader(str(write_path)).pages)
    assert "there is no robust design" in text and "not computed" in text
    assert "Monte Carlo: nominal design: not computed: injected" in " ".join(text.split())
