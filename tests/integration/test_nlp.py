"""The fin-design NLP (design/nlp.py) against a brute-force scan of the feasible set.

At fixed L, S and beta the feasible set of (x_f, gamma) is the curve base_area = S: the scan
walks it in gamma (x_f by bisection on the closed-form area, to 1e-12 m) and evaluates Delta
by the numeric linear analysis at the default resolution. The NLP's Delta is recomputed at
the default resolution too, so both are the same function; the scan's grid error near an
interior maximum is O(h^2) Delta'' ~ 1e-6 at 0.25 deg steps, and the NLP may only beat it:
``Delta_nlp >= max(scan) - 1e-9`` and ``Delta_nlp - max(scan) < 1e-4``.
"""

import math

import numpy as np
import pytest
from limstab.design.nlp import DesignError, DesignSpec, solve_fins
from limstab.models.bodies import FinnedBody
from limstab.models.bodies.finned import finned_base_area as _area
from limstab.models.errors import InputError
from limstab.models.medium import preset
from limstab.models.optimum import drag_optimum_angle
from limstab.models.stability import worst_plane

CLAY = preset("clay")
V = 600.0
BETA = drag_optimum_angle(V, CLAY)
SPEC = DesignSpec(mass=9.45, length=1.0, base_area=0.00496)

pytestmark = pytest.mark.slow  # an NLP solve takes ~6 s (Hessians through the load Jacobian)


def _x_f_for_area(N, gamma, spec):
    L = spec.length
    a = L * (1 - math.cos(max(gamma - math.pi / N, 0.0)))
    b = (1 - 1e-3) * L * (1 - math.cos(gamma))
    if a >= b or not _area(N, BETA, L, b, gamma) <= spec.base_area <= _area(N, BETA, L, a, gamma):
        return None
    for _ in range(80):
        m = 0.5 * (a + b)
        a, b = (m, b) if _area(N, BETA, L, m, gamma) > spec.base_area else (a, m)
    return 0.5 * (a + b)


@pytest.fixture(scope="module")
def solution():
    return solve_fins(4, BETA, CLAY, V, SPEC)


def test_nlp_reaches_the_brute_force_optimum(solution):
    best = -np.inf
    for gdeg in np.arange(70.0, 85.0 + 1e-9, 0.25):
        g = math.radians(gdeg)
        xf = _x_f_for_area(4, g, SPEC)
        if xf is None:
            continue
        body = FinnedBody(1.0, BETA, 4, xf, g)
        best = max(best, worst_plane(body, CLAY, body.mass_properties(mass=SPEC.mass), V).margin)
    assert solution.margin >= best - 1e-9
    assert solution.margin - best < 1e-4
    assert "fin_gamma_max" in solution.active  # the reference optima sit on the gamma bound


def test_constraints_hold_at_the_solution(solution):
    b = solution.body
    assert solution.violation < 1e-8
    assert b.base_area == pytest.approx(SPEC.base_area, rel=1e-8)
    assert b.fin_gamma <= SPEC.gamma_max + 1e-8
    assert b.ridge_start < b.length
    assert b.fin_gamma - math.acos(1 - b.fin_vertex / b.length) <= math.pi / 4 + 1e-8
    assert solution.margin == pytest.approx(solution.objective_value, rel=1e-5)  # NLP rule


def test_min_span_reaches_the_target_with_smaller_fins(solution):
    target = 0.5 * solution.margin
    spec = DesignSpec(mass=SPEC.mass, length=1.0, base_area=SPEC.base_area,
                      objective="min_span", margin_target=target)
    r = solve_fins(4, BETA, CLAY, V, spec)
    assert r.margin >= target * (1 - 1e-6)
    assert r.body.span < solution.body.span
    assert any(a.startswith("margin_target") for a in r.active)


def test_infeasible_base_area_names_the_limit():
    spec = DesignSpec(mass=9.45, length=1.0, base_area=0.5 * math.pi * math.tan(BETA) ** 2)
    with pytest.raises(DesignError, match=r"design.base_area .* allowed \("):
        solve_fins(4, BETA, CLAY, V, spec)


def test_sensitivities_match_re_solving(solution):
    """dDelta*/d(m, L, S) by the envelope theorem (CasADi) against central differences of
    re-solved optima. The optimum is smooth in the parameters (gamma stays on its bound,
    x_f interior), so the difference quotient has an O(h^2) error: relative steps of 1e-3
    give ~1e-6 relative, plus the solver tolerance 1e-10 / (2e-3) ~ 1e-7 of Delta: 1e-3
    relative is ample and still fails for a wrong sign or a missing term (the terms differ
    by orders of magnitude)."""
    from dataclasses import replace
    sens = solution.sensitivities
    for key, name in (("mass", "d_objective_d_mass"), ("length", "d_objective_d_length"),
                      ("base_area", "d_objective_d_base_area")):
        v = getattr(SPEC, key)
        h = 1e-3 * v
        up = solve_fins(4, BETA, CLAY, V, replace(SPEC, **{key: v + h})).objective_value
        dn = solve_fins(4, BETA, CLAY, V, replace(SPEC, **{key: v - h})).objective_value
        fd = (up - dn) / (2 * h)
        assert sens[name] == pytest.approx(fd, rel=1e-3), (key, sens[name], fd)


def test_min_span_length_sensitivity_matches_re_solving():
    from dataclasses import replace
    spec = DesignSpec(mass=SPEC.mass, length=1.0, base_area=SPEC.base_area,
                      objective="min_span", margin_target=0.03)
    r = solve_fins(4, BETA, CLAY, V, spec)
    h = 1e-3
    up = solve_fins(4, BETA, CLAY, V, replace(spec, length=1.0 + h)).objective_value
    dn = solve_fins(4, BETA, CLAY, V, replace(spec, length=1.0 - h)).objective_value
    assert r.sensitivities["d_objective_d_length"] == pytest.approx((up - dn) / (2 * h), rel=1e-3)


def test_many_fins_do_not_crash_the_template():
    spec = DesignSpec(mass=SPEC.mass, length=1.0, base_area=SPEC.base_area, fins=(12,))
    r = solve_fins(12, BETA, CLAY, V, spec)  # S is inside the 12-fin range: it must solve
    assert r.body.fins == 12 and r.margin > 0 and r.status == "Solve_Succeeded"


BOX = (("A1", 0.9 * CLAY.A1, 1.1 * CLAY.A1), ("C1", 0.7 * CLAY.C1, 1.3 * CLAY.C1))
ROBUST = DesignSpec(mass=9.45, length=1.0, base_area=0.00496, objective="margin_robust",
                    speed_min=400.0, speed_max=600.0, medium_box=BOX)


def _worst(body, spec):
    """The worst Delta over the box's corners and the NLP's speeds, by the numeric linear
    analysis at the default resolution (the second route)."""
    from limstab.design.nlp import WORST_SPEEDS

    mp = body.mass_properties(mass=spec.mass)
    return min(worst_plane(body, med, mp, float(v)).margin for med in spec.corner_media(CLAY)
               for v in np.geomspace(spec.speed_min, spec.speed_max, WORST_SPEEDS))


def test_robust_design_against_a_scan_of_the_worst_corner():
    """margin_robust: the NLP's objective is the worst Delta over the 4 corners of the (A1,
    C1) box and 6 speeds, recomputed by the numeric analysis (the NLP's resolution differs
    from the default by up to 2e-6 of Delta, theory section 5: bound 1e-5), and no point of
    a scan of the feasible curve does better (the optimum sits on the gamma bound, which the
    scan includes)."""
    media = ROBUST.corner_media(CLAY)
    assert len(media) == 4 and {(m.A1, m.C1) for m in media} == {
        (a, c) for a in BOX[0][1:] for c in BOX[1][1:]}
    sol = solve_fins(4, BETA, CLAY, V, ROBUST)
    worst = _worst(sol.body, ROBUST)
    assert sol.objective_value == pytest.approx(worst, rel=1e-5)
    best = -np.inf
    for gdeg in (70.0, 75.0, 80.0, 82.5, 85.0):
        xf = _x_f_for_area(4, math.radians(gdeg), ROBUST)
        if xf is not None:
            best = max(best, _worst(FinnedBody(1.0, BETA, 4, xf, math.radians(gdeg)), ROBUST))
    assert sol.objective_value >= best - 1e-5 * abs(best)
    assert sol.objective_value - best < 1e-4
    # the box's worst corner is below the nominal medium's worst speed (a margin_worst design)
    nominal = min(worst_plane(sol.body, CLAY, sol.body.mass_properties(mass=9.45), v).margin
                  for v in (400.0, 600.0))
    assert worst < nominal


@pytest.mark.parametrize("box, message", [
    ((), "design.medium_box is missing"),
    ((("A2", 1.0, 2.0),), "design.medium_box.A2 is unknown"),
    ((("C1", 5.0, 1.0),), r"design.medium_box.C1\[1\]"),
    ((("A1", 0.0, 1.0),), r"design.medium_box.A1\[0\]"),
    ((("k", 0.1, 0.2), ("k", 0.1, 0.3)), "twice"),
])
def test_robust_spec_names_a_bad_box(box, message):
    with pytest.raises(InputError, match=message):
        DesignSpec(mass=9.45, length=1.0, base_area=0.00496, objective="margin_robust",
                   speed_min=400.0, speed_max=600.0, medium_box=box)


def test_case_file_medium_box():
    """[design.medium_box] in a case file: pairs in SI, the objective's other keys; a pair
    that is not [low, high] is named."""
    import tomllib
    from limstab.design.case import default_design_case_text, parse_design_case

    text = default_design_case_text().replace(
        'objective = "margin"', 'objective = "margin_robust"\nspeed_min = 400.0\n'
        'speed_max = 600.0')
    case = parse_design_case(tomllib.loads(text + "\n[design.medium_box]\n"
                                           "A1 = [2430.0, 2970.0]\nC1 = [3e5, 5e5]\n"))
    assert case.spec.medium_box == (("A1", 2430.0, 2970.0), ("C1", 3e5, 5e5))
    with pytest.raises(InputError, match=r"design.medium_box.C1 = \[300000.0\] must be"):
        parse_design_case(tomllib.loads(text + "\n[design.medium_box]\nC1 = [3e5]\n"))


def test_a_box_corner_that_is_no_medium_is_named():
    spec = DesignSpec(mass=9.45, length=1.0, base_area=0.00496, objective="margin_robust",
                      speed_min=400.0, speed_max=600.0, medium_box=(("k", 0.1, 9.0),))
    with pytest.raises(InputError, match=r"design.medium_box: the corner k = 9 .*medium.k"):
        spec.corner_media(CLAY)
    with pytest.raises(InputError, match="friction model 'none' has no k"):
        spec.corner_media(preset("concrete"))


@pytest.mark.parametrize("N", [2, 3])
def test_the_compiled_nlp_gives_the_virtual_machines_optimum(N, tmp_path, monkeypatch):
    """The first solve runs IPOPT on the MX graph in the virtual machine and compiles the
    NLP's library in the background; the next build loads it (External Functions) and
    solves the same expressions in compiled code. Evaluation order may differ by round-off,
    which IPOPT's iterations carry at most to its tolerance (1e-10 on the scaled optimality
    conditions): the optimum to 1e-9 of Delta and 1e-8 L. -O0 keeps the test's compile
    short (about 10 s; the product compiles at -O1). N = 2: three variables (the epigraph
    over the two planes) and a Delta row per plane."""
    from limstab.design import nlp

    cache = tmp_path / "cache"
    monkeypatch.setenv("LIMSTAB_CACHE", str(cache))
    monkeypatch.setenv("LIMSTAB_BACKGROUND_COMPILE", "1")
    monkeypatch.setattr(nlp, "NLP_OPT", "-O0")
    monkeypatch.setattr(nlp, "_SOLVERS", {})
    vm = solve_fins(N, BETA, CLAY, V, SPEC)
    assert nlp.build_problem(N, BETA, CLAY, V, SPEC).solver.get_function(
        "nlp_grad_f").class_name() == "MXFunction"
    _wait_for_library(cache, "fin_nlp_k")
    nlp._SOLVERS.clear()
    assert nlp.build_problem(N, BETA, CLAY, V, SPEC).solver.get_function(
        "nlp_grad_f").class_name() == "External"
    compiled = solve_fins(N, BETA, CLAY, V, SPEC)
    assert compiled.objective_value == pytest.approx(vm.objective_value, rel=1e-9)
    assert compiled.body.fin_vertex == pytest.approx(vm.body.fin_vertex, abs=1e-8)
    assert compiled.body.fin_gamma == pytest.approx(vm.body.fin_gamma, abs=1e-8)
    assert compiled.active == vm.active and compiled.status == vm.status
    for k, v in vm.sensitivities.items():
        assert compiled.sensitivities[k] == pytest.approx(v, rel=1e-6)


def _wait_for_library(cache, prefix, timeout=600.0):
    """Wait until the background compile has put a key library ``prefix*.so`` in ``cache``."""
    import os
    import time

    t0 = time.monotonic()
    while not any(n.startswith(prefix) and n.endswith(".so") for n in os.listdir(cache)):
        assert time.monotonic() - t0 < timeout, f"the background compile of {prefix} did not finish"
        time.sleep(0.5)


def test_the_compiled_margin_terms_are_the_expanded_graphs(tmp_path, monkeypatch):
    """The (m, S) map's (h, c): the expanded SX graph of the first run against the compiled
    MX graph of the next (the same operations, in another order: round-off, 1e-12 of the
    largest value), at random points of the feasible region, for 2 fins (two planes) and 4."""
    from limstab.design import nlp
    from limstab.design.nlp import fin_vertex_on_curve

    cache = tmp_path / "cache"
    monkeypatch.setenv("LIMSTAB_CACHE", str(cache))
    monkeypatch.setenv("LIMSTAB_BACKGROUND_COMPILE", "1")
    monkeypatch.setattr(nlp, "NLP_OPT", "-O0")
    monkeypatch.setattr(nlp, "_MARGIN_TERMS", {})
    rng = np.random.default_rng(7)
    for N in (2, 4):
        g = rng.uniform(math.radians(60.0), math.radians(85.0), 6)
        x = fin_vertex_on_curve(N, BETA, 1.0, np.full(6, SPEC.base_area), g)
        z = np.vstack([x, g])[:, np.isfinite(x)]
        assert z.shape[1] >= 3
        first = nlp.margin_terms_function(N, BETA, CLAY, V)
        assert first.class_name() == "SXFunction"
        vm = [np.array(v) for v in first.map(z.shape[1])(z, 1.0)]
        _wait_for_library(cache, f"margin_terms_{N}_k")
        nlp._MARGIN_TERMS.clear()
        second = nlp.margin_terms_function(N, BETA, CLAY, V)
        assert second.class_name() == "External"
        for a, b in zip((np.array(v) for v in second.map(z.shape[1])(z, 1.0)), vm):
            assert a.shape == b.shape == (2 if N == 2 else 1, z.shape[1])
            np.testing.assert_allclose(a, b, rtol=0, atol=1e-12 * np.abs(b).max())
