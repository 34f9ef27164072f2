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
