"""Optimum angles, least drag and depth (models/optimum.py, theory section 3).

Every number is checked against a second route written here independently of the module:
numpy formulas of f and H, brute-force scans, scipy quadrature and closed-form conditions.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from limstab.models import optimum as opt
from limstab.models.medium import InputError, Medium
from scipy.integrate import quad

from tests.property.strategies import budget

A1, C1, TAU0, TAU_S = 2700.0, 4.2e5, 5e4, 5e4
KS = (0.05, 0.1, 0.3)
SPEEDS = (100.0, 300.0, 1000.0)

# 200k-point brute-force scan of (0.1 deg, 89.9 deg)
N_SCAN = 200_000
GRID = np.linspace(math.radians(0.1), math.radians(89.9), N_SCAN)
STEP = GRID[1] - GRID[0]  # 7.8e-6 rad


def clay(friction, k=0.1, C1_=C1, tau0=TAU0):
    return Medium(A1=A1, C1=C1_, friction=friction, k=k, tau0=tau0, tau_s=TAU_S)


MEDIA = [clay("constant")] + [clay(f, k) for f in ("coulomb", "mixed") for k in KS] \
    + [Medium(A1=A1, C1=C1, friction="binomial", A2=0.1 * A1, C2=TAU0)]
IDS = ["constant"] + [f"{f}-k{k}" for f in ("coulomb", "mixed") for k in KS] + ["binomial"]


# -- independent numpy routes -------------------------------------------------------------

def f_np(beta, V, m: Medium):
    """f = sigma_n + sigma_tau cot(beta), written out per friction model."""
    un2 = V**2 * np.sin(beta) ** 2
    sn = m.A1 * un2 + m.C1
    st = {"none": 0.0 * sn, "constant": m.tau0 + 0.0 * sn, "coulomb": m.k * sn,
          "mixed": np.minimum(m.k * sn, m.tau_s), "binomial": m.A2 * un2 + m.C2}[m.friction]
    return sn + st / np.tan(beta)


def h_np(beta, V0, m: Medium):
    """H S / m in closed form with explicit regime branches (mixed: switch speed by hand)."""
    s2, cot = np.sin(beta) ** 2, 1.0 / np.tan(beta)
    a = m.A1 * s2

    def seg(a_, c_, v1, v2):  # int_v1^v2 V dV / (a V^2 + c)
        return np.log((c_ + a_ * v2**2) / (c_ + a_ * v1**2)) / (2 * a_)

    if m.friction == "none":
        return seg(a, m.C1, 0.0, V0)
    if m.friction == "constant":
        return seg(a, m.C1 + m.tau0 * cot, 0.0, V0)
    if m.friction == "binomial":  # f = (A1 + A2 cot) s^2 V^2 + C1 + C2 cot
        return seg((m.A1 + m.A2 * cot) * s2, m.C1 + m.C2 * cot, 0.0, V0)
    g = 1 + m.k * cot
    coul = seg(a * g, m.C1 * g, 0.0, V0)
    if m.friction == "coulomb":
        return coul
    if m.k * m.C1 >= m.tau_s:  # cap at every speed
        return seg(a, m.C1 + m.tau_s * cot, 0.0, V0)
    vsw = np.sqrt((m.tau_s / m.k - m.C1) / a)
    v = np.minimum(vsw, V0)
    two = seg(a * g, m.C1 * g, 0.0, v) + seg(a, m.C1 + m.tau_s * cot, v, V0)
    return np.where(vsw >= V0, coul, two)


def h_quad(beta, V0, m: Medium):
    """H S / m by adaptive quadrature of V / f, split at the mixed switch speed."""
    pts = None
    if m.friction == "mixed" and m.k * m.C1 < m.tau_s:
        vsw = math.sqrt((m.tau_s / m.k - m.C1) / (m.A1 * math.sin(beta) ** 2))
        if vsw < V0:
            pts = [vsw]
    val, err = quad(lambda V: V / f_np(beta, V, m), 0.0, V0, points=pts,
                    epsabs=0.0, epsrel=1e-13, limit=200)
    assert err <= 1e-11 * val
    return val


# -- drag-optimum angle ---------------------------------------------------------------------

@pytest.mark.parametrize("medium", MEDIA, ids=IDS)
def test_drag_optimum_against_brute_scan(medium):
    for V in SPEEDS:
        beta = opt.drag_optimum_angle(V, medium)
        f = f_np(GRID, V, medium)
        i = int(np.argmin(f))
        assert 0 < i < N_SCAN - 1
        # the grid minimizer is the grid point nearest to the true one (locally quadratic f,
        # asymmetry ~ STEP/beta): |beta - beta_grid| <= STEP/2; allow one STEP
        assert abs(beta - GRID[i]) <= STEP
        # global optimality: the exact minimum lies below every grid value (rounding 1e-13),
        # and above the grid minimum by at most f'' STEP^2 / 8 (grid error in f)
        fb = f_np(beta, V, medium)
        assert fb <= f[i] * (1 + 1e-13)
        f2 = (f[i + 1] - 2 * f[i] + f[i - 1]) / STEP**2
        assert f[i] - fb <= f2 * STEP**2 / 8 * 1.01 + 1e-13 * f[i]
        # least drag: D* = f(beta_D) S, against the grid minimum (same error bound in f)
        S = 0.02
        D = opt.least_drag(V, S, medium)
        assert D <= f[i] * S * (1 + 1e-13)
        assert f[i] * S - D <= (f2 * STEP**2 / 8 * 1.01 + 1e-13 * f[i]) * S


@pytest.mark.parametrize("V", [20.0, *SPEEDS, 5000.0])
def test_constant_friction_closed_form(V):
    """2 A1 V^2 sin^3 b cos b = tau0 (df/dbeta = 0), independent of C1."""
    b = opt.drag_optimum_angle(V, clay("constant"))
    # Newton to machine precision: residual ~ eps times the size of either term
    assert 2 * A1 * V**2 * math.sin(b) ** 3 * math.cos(b) == pytest.approx(TAU0, rel=1e-12)
    assert b < math.radians(60)  # the root of the minimum, not the maximum (tan^2 b < 3)
    b0 = opt.drag_optimum_angle(V, clay("constant", C1_=0.0))
    assert b0 == pytest.approx(b, rel=1e-13)


def test_drag_optimum_small_at_high_speed():
    angles = [opt.drag_optimum_angle(V, clay("constant")) for V in (50, 100, 300, 1000, 3000)]
    assert all(a1 > a2 for a1, a2 in zip(angles, angles[1:], strict=False))
    assert angles[-1] < math.radians(1)


def test_mixed_is_min_of_branches_and_kink_is_concave():
    """f = min(f_coulomb, f_cap): beta_D is the better branch minimum; the kink is concave."""
    for k in (0.05, 0.1):
        m = clay("mixed", k)
        for V in SPEEDS:
            bc = opt.drag_optimum_angle(V, clay("coulomb", k))
            bt = opt.drag_optimum_angle(V, clay("constant", tau0=TAU_S))
            fc, ft = f_np(bc, V, clay("coulomb", k)), f_np(bt, V, clay("constant", tau0=TAU_S))
            b = opt.drag_optimum_angle(V, m)
            assert b == pytest.approx(bc if fc < ft else bt, rel=1e-12)
            # one-sided slopes at the switch angle sin^2 b_sw = (tau_s/k - C1)/(A1 V^2):
            # Coulomb side minus cap side = 2 k A1 V^2 cos^2 b_sw > 0 (exact derivatives)
            bsw = math.asin(math.sqrt((TAU_S / k - C1) / (A1 * V**2)))
            x = ca.SX.sym("x")
            fc_e = opt.resistance_expr(x, V, m.params(), "coulomb")
            ft_e = opt.resistance_expr(x, V, clay("constant", tau0=TAU_S).params(), "constant")
            d = ca.Function("d", [x], [ca.jacobian(fc_e, x) - ca.jacobian(ft_e, x)])
            assert float(d(bsw)) == pytest.approx(2 * k * A1 * V**2 * math.cos(bsw) ** 2,
                                                  rel=1e-9)
    # beta_D(V) jumps where the two branch minima swap (k = 0.05 near 853 m/s)
    m = clay("mixed", 0.05)
    lo, hi = opt.drag_optimum_angle(840.0, m), opt.drag_optimum_angle(870.0, m)
    assert hi > 1.5 * lo


# -- depth ------------------------------------------------------------------------------------

DEPTH_CASES = [
    (clay("none"), 0.3),
    (clay("constant"), 0.05),
    (clay("constant", C1_=0.0), 0.05),
    (clay("coulomb", 0.1), 0.1),
    (clay("mixed", 0.05), 0.1),    # switch inside (0, V0)
    (clay("mixed", 0.1), 0.2),     # switch inside (0, V0)
    (clay("mixed", 0.3), 0.1),     # k C1 >= tau_s: cap at every speed
    (Medium(A1=A1, C1=C1, friction="mixed", k=0.01, tau_s=TAU_S), 0.05),  # Coulomb only
    (Medium(A1=A1, C1=C1, friction="binomial", A2=0.2 * A1, C2=TAU0), 0.1),
    (Medium(A1=A1, C1=0.0, friction="binomial", A2=0.05 * A1, C2=TAU0), 0.1),
]


@pytest.mark.parametrize("medium,beta", DEPTH_CASES,
                         ids=["none", "constant", "constant-C1=0", "coulomb", "mixed-0.05",
                              "mixed-0.1", "mixed-capped", "mixed-coulomb-only", "binomial",
                              "binomial-C1=0"])
def test_depth_against_quadrature(medium, beta):
    mass, S, V0 = 12.0, 0.01, 500.0
    vsw = opt.switch_speed(beta, medium)
    if medium.friction == "mixed":
        expected = {0.05: "inside", 0.1: "inside", 0.3: "zero", 0.01: "above"}[medium.k]
        assert {"inside": 0 < vsw < V0, "zero": vsw == 0.0, "above": vsw > V0}[expected]
    H = opt.depth(beta, V0, mass, S, medium)
    # quad to 1e-13 relative against the closed form (log1p; rounding ~1e-15)
    assert H == pytest.approx(mass / S * h_quad(beta, V0, medium), rel=1e-8)
    assert H == pytest.approx(mass / S * h_np(beta, V0, medium), rel=1e-12)
    # symbolic form with MX symbols gives the same number
    b, v, mm, ss = (ca.MX.sym(n) for n in ("b", "v", "m", "s"))
    p = ca.MX.sym("p", 5)
    F = ca.Function("H", [b, v, mm, ss, p], [opt.depth_expr(b, v, mm, ss, p, medium.friction)])
    assert float(F(beta, V0, mass, S, medium.params())) == pytest.approx(H, rel=1e-14)


def test_depth_arrays_and_resistance_arrays():
    m = clay("mixed", 0.1)
    betas = np.array([0.05, 0.1, 0.3])
    H = opt.depth(betas, 400.0, 10.0, 0.01, m)
    assert H.shape == (3,)
    np.testing.assert_allclose(H, 1000.0 * h_np(betas, 400.0, m), rtol=1e-12)
    f = opt.resistance(betas[:, None], np.array([100.0, 300.0]), m)
    assert f.shape == (3, 2)
    np.testing.assert_allclose(f, f_np(betas[:, None], np.array([100.0, 300.0]), m),
                               rtol=1e-14)
    assert isinstance(opt.resistance(0.1, 100.0, m), float)


# -- depth-optimum angle ----------------------------------------------------------------------

DEPTH_OPT = [clay("constant"), clay("constant", C1_=0.0), clay("coulomb", 0.1),
             clay("mixed", 0.05), clay("mixed", 0.1), clay("mixed", 0.3)]


@pytest.mark.parametrize("medium", DEPTH_OPT,
                         ids=["constant", "constant-C1=0", "coulomb", "mixed-0.05",
                              "mixed-0.1", "mixed-0.3"])
def test_depth_optimum_against_brute_scan(medium):
    for V0 in (100.0, 500.0):
        b = opt.depth_optimum_angle(V0, medium)
        h = h_np(GRID, V0, medium)
        i = int(np.argmax(h))
        assert 0 < i < N_SCAN - 1
        assert abs(b - GRID[i]) <= STEP  # grid resolution, as for beta_D
        assert h_np(b, V0, medium) >= h[i] * (1 - 1e-13)
        # local check by quadrature: a step of 1e-3 rad lowers H by ~H'' 1e-6 / 2, about
        # 1e-5 relative here, far above the 1e-13 quadrature error
        hq = h_quad(b, V0, medium)
        assert hq > h_quad(b - 1e-3, V0, medium)
        assert hq > h_quad(b + 1e-3, V0, medium)
        # independent of mass and base area by construction; the optimum is deeper than D
        bd = opt.drag_optimum_angle(V0, medium)
        assert hq >= h_quad(bd, V0, medium)


def test_beta_h_differs_from_beta_d_and_depends_on_c1():
    m = clay("constant")
    bd, bh = opt.drag_optimum_angle(300.0, m), opt.depth_optimum_angle(300.0, m)
    assert abs(bh - bd) > math.radians(0.5)
    # C1 does not enter beta_D for constant friction, but it enters beta_H
    m0 = clay("constant", C1_=0.0)
    assert opt.drag_optimum_angle(300.0, m0) == pytest.approx(bd, rel=1e-13)
    assert abs(opt.depth_optimum_angle(300.0, m0) - bh) > math.radians(0.01)
    assert opt.optimum_angle("drag", 300.0, m) == bd
    assert opt.optimum_angle("depth", 300.0, m) == bh


# -- degenerate cases and input errors --------------------------------------------------------

@pytest.mark.parametrize("medium", [clay("none"), clay("none", C1_=0.0),
                                    clay("coulomb", C1_=0.0), clay("mixed", C1_=0.0),
                                    clay("constant", tau0=0.0), clay("coulomb", k=0.0)],
                         ids=["none", "none-C1=0", "coulomb-C1=0", "mixed-C1=0",
                              "constant-tau0=0", "coulomb-k=0"])
def test_no_optimum_angle(medium):
    with pytest.raises(InputError, match="optimum angle"):
        opt.drag_optimum_angle(300.0, medium)
    with pytest.raises(InputError, match="optimum angle"):
        opt.depth_optimum_angle(300.0, medium)
    with pytest.raises(InputError, match="body.beta_deg"):
        opt.optimum_angle("drag", 300.0, medium)


@pytest.mark.parametrize("medium", [clay("none", C1_=0.0), clay("coulomb", C1_=0.0),
                                    clay("mixed", C1_=0.0), clay("constant", C1_=0.0, tau0=0.0)])
def test_infinite_depth(medium):
    with pytest.raises(InputError, match="infinite"):
        opt.depth(0.1, 300.0, 10.0, 0.01, medium)
    with pytest.raises(InputError, match="infinite"):
        opt.depth_optimum_angle(300.0, medium)


def test_flat_nose_limit_at_low_speed():
    """At 5 m/s in clay f is least toward beta -> 90 deg (f -> A1 V^2 + C1): no optimum."""
    m = clay("constant")
    f = f_np(GRID, 5.0, m)
    assert int(np.argmin(f)) == N_SCAN - 1
    with pytest.raises(InputError, match="optimum angle.*flat-nose"):
        opt.drag_optimum_angle(5.0, m)
    with pytest.raises(InputError, match="optimum angle.*flat-nose"):
        opt.depth_optimum_angle(5.0, m)


def test_flat_nose_threshold_constant_friction():
    """Constant friction: a slender minimum beats the flat-nose limit iff tau0 < A1 V^2 / 2
    (f - A1 V^2 - C1 = A1 V^2 cot(b) (tau0 / (A1 V^2) - sin b cos b)); at the threshold the
    minimum sits at 45 deg."""
    m = clay("constant")
    v_star = math.sqrt(2 * TAU0 / A1)
    b = opt.drag_optimum_angle(1.001 * v_star, m)
    # eps = 0.5/1.001^2: the minimizer moves off 45 deg by O(1 - 2 eps) rad (0.06 deg here)
    assert abs(math.degrees(b) - 45.0) < 0.5
    assert f_np(b, 1.001 * v_star, m) < A1 * (1.001 * v_star) ** 2 + C1
    # below: the flat-nose end wins. The search stops at BETA_MAX = 89.9 deg, where f exceeds
    # its limit by ~ tau0 (pi/2 - BETA_MAX) = 1.7e-3 tau0, so the decision is exact only to
    # O(1e-3) in eps: test 1 % below the threshold
    with pytest.raises(InputError, match="flat-nose"):
        opt.drag_optimum_angle(0.99 * v_star, m)


def test_input_errors():
    m = clay("constant")
    with pytest.raises(InputError, match="body.criterion.*'drag', 'depth'"):
        opt.optimum_angle("range", 300.0, m)
    for bad in (0.0, -1.0, math.nan, math.inf):
        with pytest.raises(InputError, match="motion.velocity"):
            opt.drag_optimum_angle(bad, m)
        with pytest.raises(InputError, match="motion.velocity"):
            opt.depth(0.1, bad, 1.0, 1.0, m)
    for bad in (0.0, -0.1, math.pi / 2, 2.0, math.nan):
        with pytest.raises(InputError, match=r"body.beta_deg.*\(0, 90\)"):
            opt.resistance(bad, 100.0, m)
        with pytest.raises(InputError, match="body.beta_deg"):
            opt.depth(bad, 100.0, 1.0, 1.0, m)
    with pytest.raises(InputError, match="mass.mass"):
        opt.depth(0.1, 100.0, 0.0, 1.0, m)
    with pytest.raises(InputError, match="body.base_area"):
        opt.depth(0.1, 100.0, 1.0, -1.0, m)
    with pytest.raises(InputError, match="body.base_area"):
        opt.least_drag(100.0, 0.0, m)


def test_functions_cached_per_friction_model():
    m = clay("mixed", 0.1)
    opt.resistance(0.1, 100.0, m)
    F = opt._FUNCS[("f", "mixed")]
    opt.resistance(0.2, 200.0, m)
    assert opt._FUNCS[("f", "mixed")] is F


# -- property ---------------------------------------------------------------------------------

@settings(max_examples=budget(50), deadline=None)
@given(friction=st.sampled_from(["constant", "coulomb", "mixed"]),
       k=st.floats(0.02, 0.3), V=st.floats(50.0, 2000.0),
       beta=st.floats(math.radians(0.01), math.radians(89.9)))
def test_property_beta_d_is_global_minimum(friction, k, V, beta):
    m = clay(friction, k)
    b = opt.drag_optimum_angle(V, m)
    # exact minimum: no angle does better, up to rounding of f (1e-13 relative)
    assert f_np(b, V, m) <= f_np(beta, V, m) * (1 + 1e-13)


def test_switch_speed_written_out_and_a_subnormal_k():
    """The switch speed solves ``k (A1 V^2 sin^2 beta + C1) = tau_s`` (written out here), and a
    ``k`` whose ``k A1`` is at or below the load graphs' floor never switches: ``k = 5e-324``
    (found by the property tests) divided by an underflowed ``k A1 sin^2 beta`` before."""
    m = clay("mixed", 0.1)
    beta = 0.1
    v = opt.switch_speed(beta, m)
    stress = m.k * (m.A1 * (v * math.sin(beta)) ** 2 + m.C1)
    assert stress == pytest.approx(m.tau_s, rel=1e-14)
    tiny = m.with_(k=5e-324)
    assert opt.switch_speed(beta, tiny) == math.inf
    H = opt.depth(beta, 300.0, 1.0, 0.01, tiny)
    assert H == pytest.approx(opt.depth(beta, 300.0, 1.0, 0.01, m.with_(k=0.0)), rel=1e-12)
