"""Symbolic patch loads (models/loads.py) against closed forms and exact invariants.

Tolerances: at alpha = q = 0 and for small perturbations every surface element is in contact
and the integrands are smooth (polynomial or analytic) on each patch, so the Gauss rules are
accurate to round-off: 1e-11 relative. At large attitudes only part of the surface is loaded;
the contact pieces are clipped exactly, but the ring/strip integrals have kinks along the
meridian where the contact boundary crosses a patch edge, so the default rule is accurate to
~1e-6 there (the measured self-convergence, see test_refinement_converges).
"""

import math

import casadi as ca
import numpy as np
import pytest
from limstab.models.bodies import Cone, FinnedBody, SkirtCone
from limstab.models.loads import Resolution, loads_function, patch_loads, planar_state
from limstab.models.medium import Medium, preset

BETA = math.radians(10.0)
L = 1.0
V = 400.0
FRICTIONLESS = Medium(A1=2700.0, C1=4.0e5, friction="none")
MEDIA = {
    "none": FRICTIONLESS,
    "constant": Medium(A1=2700.0, C1=4.0e5, friction="constant", tau0=5e4),
    "coulomb": Medium(A1=2700.0, C1=4.0e5, friction="coulomb", k=0.1),
    "mixed": preset("clay"),
    "binomial": Medium(A1=2700.0, C1=4.0e5, friction="binomial", A2=300.0, C2=6e4),
}


def f_closed(beta, v, m: Medium):
    """f(beta, V) = sigma_n + sigma_tau cot(beta), theory section 3 (written out here; the
    binomial law by its normal velocity, not by the k', tau0' the code maps it to)."""
    un = v * math.sin(beta)
    sn = m.A1 * un**2 + m.C1
    st = {"none": 0.0, "constant": m.tau0, "coulomb": m.k * sn,
          "mixed": min(m.k * sn, m.tau_s), "binomial": m.A2 * un**2 + m.C2}[m.friction]
    return sn + st / math.tan(beta)


def optimum_bodies():
    t = math.tan(BETA)
    yield Cone(L, BETA)
    yield FinnedBody(L, BETA, 4, 0.5, math.radians(80))
    yield FinnedBody(L, BETA, 3, 0.3, math.radians(70), math.radians(17))
    yield FinnedBody(L, BETA, 2, 0.6, math.radians(85))
    yield FinnedBody(L, BETA, 6, 0.0, math.pi / 6)  # regular hexagonal pyramid
    yield FinnedBody(L, BETA, 4, 0.0, math.radians(30))  # ribbed body
    assert t > 0


@pytest.mark.parametrize("friction", list(MEDIA))
def test_optimum_bodies_have_least_drag(friction):
    """Every optimum body at alpha = 0: D = f(beta, V) S (theory section 3)."""
    m = MEDIA[friction]
    for body in optimum_bodies():
        Uc, Om = planar_state(V, 0.0, 0.0)
        F, M = patch_loads(body, m, 0.7 * L, Uc, Om)
        # fin faces and cone sectors have analytic (sqrt, arccos) edges along x: the default
        # 2 x 8-point rule integrates them to ~1e-11 (1e-9 leaves a margin of 100)
        assert F[0] == pytest.approx(f_closed(BETA, V, m) * body.base_area, rel=1e-9), body
        # no lateral force or moment (N-fold symmetry, N >= 2), relative to the drag
        assert np.abs(F[1:]).max() < 1e-12 * F[0]
        assert np.abs(M).max() < 1e-12 * F[0] * L


def test_frictionless_cone_closed_forms():
    c = Cone(L, BETA)
    m = FRICTIONLESS.with_(C1=0.0)
    Uc, Om = planar_state(V, 0.0, 0.0)
    F, _ = patch_loads(c, m, 0.75, Uc, Om)
    assert F[0] == pytest.approx(m.A1 * V**2 * math.sin(BETA) ** 2 * math.pi * c.base_radius**2,
                                 rel=1e-12)
    a = 1e-5  # F_y is odd in alpha: the secant slope has a relative error ~ a^2
    Uc, Om = planar_state(V, a, 0.0)
    F, M = patch_loads(c, m, 0.75, Uc, Om)
    x_cp = 0.75 + M[2] / F[1]
    assert x_cp == pytest.approx(2 * L / (3 * math.cos(BETA) ** 2), rel=1e-9)
    Ya = F[1] / (a * V**2)
    assert Ya == pytest.approx(m.A1 * math.pi * c.base_radius**2 * math.cos(BETA) ** 2, rel=1e-9)


def test_skirt_has_more_drag_than_optimum_body():
    S = 1.6 * Cone(L, BETA).base_area
    for friction, m in MEDIA.items():
        s = SkirtCone(L, BETA, 0.6, S)
        F, _ = patch_loads(s, m, 0.7, *planar_state(V, 0.0, 0.0))
        assert F[0] > f_closed(BETA, V, m) * S * 1.05, friction


def test_finned_invariants_of_section_7():
    """Frictionless optimum body, N >= 3: Y_a = A1 cos^2(beta) S; x_f = 0 bodies have the OC's
    centre of pressure; N >= 3 coefficients do not depend on the fin phase."""
    m = FRICTIONLESS.with_(C1=0.0)
    a = 1e-5

    def ya_xcp(body, xc=0.7):
        # central difference: an odd-N body is not mirror-symmetric in the plane of motion,
        # so F_y has an alpha^2 term; the central secant's error is O(a^2) ~ 1e-10
        Fp, Mp = patch_loads(body, m, xc, *planar_state(V, a, 0.0))
        Fm, Mm = patch_loads(body, m, xc, *planar_state(V, -a, 0.0))
        Ya, Ma = (Fp[1] - Fm[1]) / (2 * a * V**2), (Mp[2] - Mm[2]) / (2 * a * V**2)
        return Ya, xc + Ma / Ya

    for body in (FinnedBody(L, BETA, 4, 0.5, math.radians(80)),
                 FinnedBody(L, BETA, 3, 0.2, math.radians(60), 0.4)):
        Ya, _ = ya_xcp(body)
        assert Ya == pytest.approx(m.A1 * math.cos(BETA) ** 2 * body.base_area, rel=1e-8)
    oc = 2 * L / (3 * math.cos(BETA) ** 2)
    for body in (FinnedBody(L, BETA, 6, 0.0, math.pi / 6), FinnedBody(L, BETA, 4, 0.0, 0.5)):
        assert ya_xcp(body)[1] == pytest.approx(oc, rel=1e-8)
    b0 = FinnedBody(L, BETA, 3, 0.4, math.radians(75), 0.0)
    b1 = FinnedBody(L, BETA, 3, 0.4, math.radians(75), 0.7)
    for s0, s1 in zip(ya_xcp(b0), ya_xcp(b1)):
        assert s0 == pytest.approx(s1, rel=1e-8)


@pytest.mark.parametrize("body", [Cone(L, BETA), FinnedBody(L, BETA, 4, 0.5, math.radians(80)),
                                  SkirtCone(L, BETA, 0.6, 0.15)], ids=lambda b: b.kind)
def test_constant_pressure_closes(body):
    """With sigma_n = p (A1 = 0) and no friction, the loads at (U_c, Omega) and at (-U_c,
    -Omega) are loaded on complementary parts of the surface: their sum is -p times the
    integral of nu over the closed surface, i.e. zero. Holds the clipping, the orientation of
    every patch and the closure of the patch set (base included)."""
    p = 1e6
    m = Medium(A1=1e-30, C1=p, friction="none")
    area_scale = p * body.base_area * 10
    for alpha, omega in [(0.3, 0.0), (1.2, 150.0), (2.5, -400.0)]:
        Uc, Om = planar_state(V, alpha, omega)
        F1, M1 = patch_loads(body, m, 0.7, Uc, Om)
        F2, M2 = patch_loads(body, m, 0.7, -Uc, -Om)
        assert np.abs(F1 + F2).max() < 1e-5 * area_scale
        assert np.abs(M1 + M2).max() < 1e-5 * area_scale * L
        assert np.abs(F1).max() > 1e-2 * area_scale  # not trivially zero


def test_refinement_converges():
    """Self-convergence at a large attitude with partial contact: refining the rule changes
    the loads by less each time (the measured figures go into the issue's note)."""
    body = FinnedBody(L, BETA, 4, 0.5, math.radians(80))
    m = MEDIA["coulomb"]
    state = planar_state(V, 0.3, 0.5 * V / L)
    res = [Resolution(2, 8, 8, 2), Resolution(4, 12, 12, 4), Resolution(8, 16, 16, 4)]
    out = [np.r_[patch_loads(body, m, 0.7, *state, r)] for r in res]
    scale = np.abs(out[-1]).max()
    e0 = np.abs(out[0] - out[-1]).max() / scale
    e1 = np.abs(out[1] - out[-1]).max() / scale
    assert e1 < e0
    assert e0 < 1e-4


def test_jacobian_matches_finite_differences():
    """CasADi derivatives of the loads (state and geometry) against central differences (a
    test-only second route; step 1e-6 relative gives ~1e-8 relative agreement)."""
    body = FinnedBody(L, BETA, 4, 0.5, math.radians(80))
    m = MEDIA["coulomb"]
    fn = loads_function(body, "coulomb")
    Uc, Om = ca.MX.sym("Uc", 3), ca.MX.sym("Om", 3)
    p = ca.MX.sym("p", 5)
    F, M = fn(Uc, Om, p, 0.7, m.params())
    x = ca.vertcat(Uc, Om, p)
    J = ca.Function("J", [x], [ca.jacobian(ca.vertcat(F, M), x)])
    g = ca.Function("g", [x], [ca.vertcat(F, M)])
    U0, O0 = planar_state(V, 0.05, 20.0)
    x0 = np.r_[U0, O0, body.params()]
    Jn = np.array(J(x0))
    for i in [0, 1, 5, 6, 8, 9]:
        h = 1e-6 * max(abs(x0[i]), 1.0)
        e = np.zeros_like(x0)
        e[i] = h
        fd = (np.array(g(x0 + e)) - np.array(g(x0 - e))).ravel() / (2 * h)
        scale = np.abs(Jn[:, i]).max() + 1e-300
        assert np.abs(fd - Jn[:, i]).max() < 1e-5 * scale, i


@pytest.mark.parametrize("body, medium, d_alpha_deg, omega", [
    (Cone(1.0, math.radians(1.69)), "clay", -0.275, 0.0),
    (FinnedBody(1.0, math.radians(1.69), 4, 0.5, math.radians(80.0)), "concrete", -0.175, 5.0),
], ids=["cone-mixed", "finned-none"])
def test_strength_dominated_states_near_alpha_equal_beta(body, medium, d_alpha_deg, omega):
    """At 100 m/s with alpha near beta the strength C1 dominates (u_n ~ V sin beta is small),
    the traction jumps from 0 to C1 at the contact boundary, and the boundary runs near a
    generator. Two ways this state defeated the default rule (found by an oblique impact that
    skidded along a concrete slab): a mixed-friction ring's pieces below the switch velocity,
    most of the ring at low speed, had n/2 Gauss points (3.4e-4 error, the cone); the contact
    boundary crossing a finned sector's edge was not a station (8e-4, the finned body). Both
    are mended; default against a fine rule: 1e-6 (measured 3e-10 and, with the graded axial
    rule, 2e-14)."""
    m = preset(medium)
    a = body.beta + math.radians(d_alpha_deg)
    U, Om = [-100.0 * math.cos(a), 100.0 * math.sin(a), 0.0], [0.0, 0.0, omega]
    F, M = patch_loads(body, m, 0.786, U, Om)
    Ff, Mf = patch_loads(body, m, 0.786, U, Om, Resolution(12, 24, 24, 8))
    assert np.linalg.norm(F - Ff) < 1e-6 * np.linalg.norm(Ff)
    assert np.linalg.norm(M - Mf) < 1e-6 * np.linalg.norm(Ff) * body.length


@pytest.mark.parametrize("body", [
    Cone(1.0, math.radians(1.69)),
    FinnedBody(1.0, math.radians(1.69), 4, 0.5, math.radians(80.0)),
], ids=["cone", "finned"])
def test_band_alpha_near_beta_in_a_strong_medium(body):
    """The band ``|alpha - beta| <= 0.3 deg``, small and moderate pitch rates, 100 m/s in
    concrete (strength-dominated): default rule against a fine one, over a grid of states.
    Two defects lived here: a contact station just beyond a piece's end (a square-root branch
    point the smoothstep rule resolved slowly: 1.6e-4 on the finned body), and a fin face whose
    ``U.nu`` is nearly uniform across its strips, whose stations were the unswept contact line's
    and not the kernel's (1.4e-3 at 0.025 deg, 0.12 rad/s). Graded rule and swept stations:
    measured 4e-13 (finned) and 6e-12 (cone); the bound 1e-9 is the fine rule's own error with
    room."""
    m = preset("concrete")
    worst = 0.0
    for d_alpha in np.r_[np.linspace(-0.3, 0.3, 9), 0.025]:
        a = body.beta + math.radians(d_alpha)
        for omega in (0.0, 0.12, 5.0):
            U, Om = [-100.0 * math.cos(a), 100.0 * math.sin(a), 0.0], [0.0, 0.0, omega]
            F = patch_loads(body, m, 0.786, U, Om)[0]
            Ff = patch_loads(body, m, 0.786, U, Om, Resolution(12, 24, 24, 8))[0]
            worst = max(worst, np.linalg.norm(F - Ff) / np.linalg.norm(Ff))
    assert worst < 1e-9


@pytest.mark.parametrize("k", [0.0, 3.3e-284, 1e-201, 1e-12, 0.3])
def test_switch_velocity_is_the_closed_form_with_finite_derivatives(k):
    """``u_sw = sqrt((tau_s - k C1) / (k A1))`` (or never, beyond 1e30 m/s), and its Jacobian
    in the medium's parameters is finite at any k >= 0: hypothesis seed 4242 found a NaN
    lateral derivative at k = 3.3e-284, where the slope -ratio / (k A1) overflowed."""
    from limstab.models.stress import KA_FLOOR, NEVER_SWITCHES, switch_velocity

    mp = ca.SX.sym("mp", 5)
    u = switch_velocity(mp)
    f = ca.Function("f", [mp], [u, ca.jacobian(u, mp)])
    A1, C1, tau_s = 200.0, 0.0, 1000.0
    value, jac = f([A1, C1, k, 0.0, tau_s])
    exact = math.sqrt(tau_s / (k * A1)) if k * A1 > KA_FLOOR else math.inf
    assert float(value) == (pytest.approx(exact, rel=1e-14) if exact <= NEVER_SWITCHES
                            else NEVER_SWITCHES)
    assert np.all(np.isfinite(np.array(jac)))


@pytest.mark.parametrize("body", [Cone(L, BETA), FinnedBody(L, BETA, 3, 0.3, math.radians(70))],
                         ids=["cone", "finned"])
def test_binomial_friction_is_coulomb_and_constant_friction_where_it_is_them(body):
    """The binomial law ``A2 u_n^2 + C2`` is Coulomb's ``k sigma_n`` for ``A2 = k A1``,
    ``C2 = k C1``, and constant friction ``tau0`` for ``A2 = 0``, ``C2 = tau0``: the loads at
    an attitude with a pitch rate (partial contact) agree to round-off (1e-12 of the drag;
    one graph each, the same quadrature)."""
    coul, const = MEDIA["coulomb"], MEDIA["constant"]
    pairs = [(coul, coul.with_(friction="binomial", A2=coul.k * coul.A1, C2=coul.k * coul.C1)),
             (const, const.with_(friction="binomial", A2=0.0, C2=const.tau0))]
    state = planar_state(V, math.radians(6.0), 40.0)
    for ref, binomial in pairs:
        F0, M0 = patch_loads(body, ref, 0.6, *state, compiled=False)
        F1, M1 = patch_loads(body, binomial, 0.6, *state, compiled=False)
        scale = abs(F0[0])
        assert np.abs(F1 - F0).max() < 1e-12 * scale
        assert np.abs(M1 - M0).max() < 1e-12 * scale * L


@pytest.mark.parametrize("V", [0.405, 0.41, 1.0])
def test_uniform_ring_at_the_contact_level_has_finite_derivatives(V):
    """A ring whose ``U.nu = a`` is uniform (``b = d = 0``: a projectile's rings next to its
    shank, ``n_x ~ -4e-9``, in axial motion) is never partially loaded. At 0.41 m/s, ``a =
    V |n_x|`` fell within the regularized amplitude of the contact level, the kernel took it
    for partial and differentiated ``atan2(0, 0)``: the Newton matrix of an axial impact was
    NaN in every column and the penetration's depth NaN (tests/unit/test_calibrate.py). The
    loads' Jacobian at the impacts' Newton resolution is finite at these speeds."""
    from limstab.models.bodies import Projectile
    from limstab.models.impact import NEWTON_RESOLUTION

    medium = Medium(A1=2300.0, C1=3e8, friction="coulomb", k=0.1)
    body = Projectile(0.0305, 0.3048, "ogive", crh=3.0)
    f = loads_function(body, "coulomb", NEWTON_RESOLUTION)
    x = ca.MX.sym("x", 6)
    F, M = f(x[0:3], x[3:6], body.params(), 0.1, medium.params())
    J = ca.Function("J", [x], [ca.jacobian(ca.vertcat(F, M), x)])
    assert np.all(np.isfinite(np.array(J(np.r_[-V, 0.0, 0.0, 0.0, 0.0, 0.0]))))
