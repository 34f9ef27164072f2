"""The comparison bodies (design.comparison): the skirt NLPs against a second route (bisection
and a scan on the default-rule linear analysis), the ribbed body against its closed-form area.

Tolerances: the NLP evaluates Delta at NLP_RESOLUTION, which is 2e-6 relative to the default
rule (measured, design/nlp.py), so its x_s root carries dx = 2e-6 Delta / (dDelta/dx_s)
~ 1e-6 L here; the scan's maximum is located to its spacing h = 2e-3 L and, as the maximum
is quadratic, its value to ~ Delta'' h^2 / 8 ~ 1e-5.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from limstab.design.case import load_design_case
from limstab.design.comparison import (
    X_S_MAX,
    X_S_MIN,
    MarginUnreachable,
    pyramid_area,
    ribbed_body,
    solve_skirt,
)
from limstab.models.bodies import SkirtCone
from limstab.models.bodies.finned import finned_base_area as _area
from limstab.models.stability import worst_plane

CASE = load_design_case(None)
SP = CASE.spec


def _margin(xs):
    b = SkirtCone(SP.length, CASE.beta, xs, SP.base_area)
    return worst_plane(b, CASE.medium, b.mass_properties(mass=SP.mass), CASE.velocity).margin


def test_best_margin_skirt_against_scan():
    best = solve_skirt("best_margin", CASE.beta, CASE.medium, CASE.velocity, SP.mass,
                       SP.length, SP.base_area)
    xs = np.linspace(0.90, X_S_MAX, 41) * SP.length
    vals = [_margin(x) for x in xs]
    k = int(np.argmax(vals))
    assert 0 < k < len(xs) - 1  # an interior maximum: Delta is not monotone in x_s
    assert abs(best.body.skirt_start - xs[k]) <= xs[1] - xs[0]
    assert _margin(best.body.skirt_start) >= max(vals) - 1e-5
    assert best.margin == pytest.approx(_margin(best.body.skirt_start), rel=1e-5)
    assert not best.active


def test_least_drag_skirt_against_bisection():
    target = 0.06
    sk = solve_skirt("least_drag", CASE.beta, CASE.medium, CASE.velocity, SP.mass, SP.length,
                     SP.base_area, target)
    lo, hi = X_S_MIN * SP.length, 0.9 * SP.length  # Delta rises on [lo, hi] (scan above)
    assert _margin(lo) < target < _margin(hi)
    while hi - lo > 1e-7:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if _margin(mid) < target else (lo, mid)
    assert sk.body.skirt_start == pytest.approx(hi, abs=1e-5 * SP.length)
    assert "margin_target" in sk.active
    # least drag: a slightly shorter skirt is cheaper but misses the target
    assert _margin(sk.body.skirt_start - 1e-3) < target


def test_unreachable_skirt_margin_names_the_largest():
    with pytest.raises(MarginUnreachable, match="the largest is"):
        solve_skirt("least_drag", CASE.beta, CASE.medium, CASE.velocity, SP.mass, SP.length,
                    SP.base_area, 0.5)


@pytest.mark.parametrize("N", [3, 4, 6])
def test_ribbed_body_area_and_pyramid(N):
    beta, L = CASE.beta, SP.length
    s_oc, s_pyr = math.pi * (L * math.tan(beta)) ** 2, pyramid_area(N, beta, L)
    assert _area(N, beta, L, 0.0, math.pi / N) == pytest.approx(s_pyr, rel=1e-12)
    S = 0.5 * (s_oc + s_pyr)
    b = ribbed_body(N, beta, L, S)
    assert b.fin_vertex == 0.0 and b.base_area == pytest.approx(S, rel=1e-9)
    assert ribbed_body(N, beta, L, 1.01 * s_pyr) is None
    assert ribbed_body(N, beta, L, 0.99 * s_oc) is None
    assert ribbed_body(N, beta, L, s_pyr).fin_gamma == pytest.approx(math.pi / N, rel=1e-9)


def test_the_skirt_falls_back_to_the_exact_hessian():
    """S just above the cone's area (m = 9 kg): Delta is flat in x_s and L-BFGS does not
    converge; the job's skirt comes from the exact Hessian, and no point of a scan of x_s
    (the numeric analysis at the default resolution, the second route; the NLP's rule
    differs by ~1e-6 of Delta) does better."""
    from limstab.design.comparison import _skirt_solver

    S = 1.002 * math.pi * (SP.length * math.tan(CASE.beta)) ** 2
    par = [9.0, SP.length, S, 0.0]
    lbfgs, _ = _skirt_solver("best_margin", CASE.beta, CASE.medium, CASE.velocity, 0)
    lbfgs(x0=0.5 * (X_S_MIN + X_S_MAX) * SP.length, p=par, lbx=X_S_MIN * SP.length,
          ubx=X_S_MAX * SP.length)
    assert lbfgs.stats()["return_status"] == "Maximum_Iterations_Exceeded"
    best = solve_skirt("best_margin", CASE.beta, CASE.medium, CASE.velocity, 9.0, SP.length, S)
    assert best.status == "Solve_Succeeded"

    def margin(xs):
        b = SkirtCone(SP.length, CASE.beta, xs, S)
        return worst_plane(b, CASE.medium, b.mass_properties(mass=9.0), CASE.velocity).margin

    scan = [margin(x) for x in np.linspace(X_S_MIN, X_S_MAX, 9) * SP.length]
    assert margin(best.body.skirt_start) >= max(scan) - 1e-5 * abs(max(scan))


def test_the_base_area_of_arrays_is_that_of_each_point():
    """The numeric route (one mapped Function call) against the symbolic expression
    evaluated point by point: the same operations, so equal bits; broadcasting, and an empty
    scan (a map with no feasible point) gives an empty array."""
    import casadi as ca

    rng = np.random.default_rng(3)
    xf, g = rng.uniform(0.0, 1.0, (2, 3)), rng.uniform(0.05, 1.5, (2, 3))
    S = _area(4, CASE.beta, 1.0, xf, g)
    a, b = ca.SX.sym("a"), ca.SX.sym("b")
    sym = ca.Function("S", [a, b], [_area(4, CASE.beta, 1.0, a, b)])
    assert S.shape == (2, 3)
    np.testing.assert_array_equal(S, [[float(sym(x, y)) for x, y in zip(r, s)]
                                      for r, s in zip(xf, g)])
    assert _area(4, CASE.beta, 1.0, xf, 1.2).shape == (2, 3)
    assert _area(4, CASE.beta, 1.0, np.zeros(0), np.zeros(0)).shape == (0,)
