"""Linear stability (models/stability.py, models/motion.py) against the explicit form of
theory section 7, the frictionless-cone closed forms, finite differences and exact
identities.

Tolerances: the CasADi Jacobian and the explicit form are two algebraic routes from the same
load derivatives, so they agree to round-off (1e-10 relative). The load coefficients of the
frictionless cone are Gauss quadratures of smooth integrands (measured error ~1e-10 at the
default resolution): 1e-8. Central finite differences of step h = 1e-4 (rad, or in q) have a
truncation error ~h^2 f''' / 6 ~ 1e-9 relative and a round-off error ~1e-16 / h ~ 1e-12: 1e-6.
"""

import math

import numpy as np
import pytest
from limstab.models.bodies import Cone, FinnedBody, SkirtCone
from limstab.models.loads import loads_function
from limstab.models.medium import Medium, preset
from limstab.models.motion import plane_state
from limstab.models.stability import (
    analysis_planes,
    high_speed_medium,
    linear_stability,
    margin_vs_speed,
    speed_range,
    worst_plane,
)

CLAY = preset("clay")
FRICTIONLESS = Medium(A1=2700.0, C1=0.0, friction="none")
BETA = math.radians(10.0)


def explicit_A(r):
    L, m, J = r.length, r.mass, r.J
    return np.array([[L / m * (r.d0 - r.Y_a), -(1 + L * r.Y_q / m)],
                     [L**2 * r.M_a / J, L**2 * r.M_q / J + L * r.d0 / m]])


BODIES = {
    "cone": Cone(1.0, BETA),
    "finned4": FinnedBody(1.0, math.radians(3.0), 4, 0.5, math.radians(80.0)),
    "finned3": FinnedBody(1.0, math.radians(3.0), 3, 0.4, math.radians(70.0), 0.2),
    "skirt": SkirtCone(1.0, math.radians(3.0), 0.6, 0.012),
}


def path_jacobian(body, medium, mp, V, chi=0.0):
    """The second route to A: the CasADi Jacobian of the exact path equations at z = 0."""
    import casadi as ca
    from limstab.models.motion import path_equations

    pe = path_equations(body, medium.friction)
    z = ca.MX.sym("z", 2)
    dz, _ = pe(z, V, chi, body.params(), mp.x_c, medium.params(), mp.mass,
               mp.plane_inertia(chi))
    return np.array(ca.Function("A", [z], [ca.jacobian(dz, z)])(np.zeros(2)))


@pytest.mark.parametrize("name", BODIES)
@pytest.mark.parametrize("friction", ["none", "coulomb", "mixed"])
def test_jacobian_matches_explicit_form(name, friction):
    """The product's A (typed from the coefficients, plane_matrix) against the Jacobian of the
    exact path equations, and the explicit form written out here (all three are algebraic
    routes from the same load derivatives: round-off, 1e-10)."""
    body = BODIES[name]
    medium = CLAY.with_(friction=friction)
    mp = body.mass_properties(density=7850.0)
    r = linear_stability(body, medium, mp, 500.0)
    scale = np.abs(r.A).max()
    assert np.allclose(r.A, explicit_A(r), rtol=1e-10, atol=1e-12 * scale)
    assert np.allclose(r.A, path_jacobian(body, medium, mp, 500.0), rtol=1e-10,
                       atol=1e-12 * scale)


def test_frictionless_cone_closed_forms():
    body = Cone(1.0, BETA)
    mp = body.mass_properties(density=7850.0)
    r = linear_stability(body, FRICTIONLESS.with_(C1=4e5), mp, 300.0)
    L, R = 1.0, math.tan(BETA)
    P = 2700.0 * math.pi * R**2
    cb = math.cos(BETA) ** 2
    xh = mp.x_c / L
    ah = xh * cb
    closed = {"Y_a": P * cb, "Y_q": -2 * P * (1 / 3 - xh * cb / 2), "M_a": P * L * (2 / 3 - xh * cb),
              "M_q": -2 * P * L * (1 / 4 - 2 * ah / 3 + ah**2 / 2) / cb,
              "d0": P * math.sin(BETA) ** 2 + 4e5 * math.pi * R**2 / 300.0**2}
    for k, v in closed.items():
        assert getattr(r, k) == pytest.approx(v, rel=1e-8), k
    assert r.x_cp == pytest.approx(2 * L / (3 * cb), rel=1e-8)


@pytest.mark.parametrize("name", ["cone", "finned4", "skirt"])
def test_coefficients_against_finite_differences(name):
    body = BODIES[name]
    mp = body.mass_properties(density=7850.0)
    V, h = 400.0, 1e-4
    r = linear_stability(body, CLAY, mp, V)
    f = loads_function(body, "mixed")

    def lat(a, q):
        U, O = plane_state(V, a, q, body.length)
        F, M = f(U, O, body.params(), mp.x_c, CLAY.params())
        return np.array([float(F[1]), float(M[2])]) / V**2

    da = (lat(h, 0) - lat(-h, 0)) / (2 * h)
    dq = (lat(0, h) - lat(0, -h)) / (2 * h)
    scale = max(abs(r.Y_a), abs(r.M_a))
    assert abs(da[0] - r.Y_a) < 1e-6 * scale and abs(da[1] - r.M_a) < 1e-6 * scale
    assert abs(dq[0] - r.Y_q) < 1e-6 * scale and abs(dq[1] - r.M_q) < 1e-6 * scale


def _scaled(body, mp, mass):
    """Same shape, x_c and radius of gyration, another mass."""
    s = mass / mp.mass
    return body.mass_properties(mass=mass, x_c=mp.x_c, J=mp.J * s).__class__(
        mass=mass, density=mp.density * s, volume=mp.volume, x_c=mp.x_c,
        inertia=mp.inertia * s, homogeneous=False)


@pytest.mark.parametrize("name", ["cone", "finned4", "skirt"])
def test_margin_decomposition_and_critical_mass(name):
    """Delta = h + c/m at fixed shape and k (two masses, two routes); Delta(m_cr) = 0."""
    body = BODIES[name]
    mp = body.mass_properties(density=7850.0)
    r = linear_stability(body, CLAY, mp, 500.0)
    assert r.margin == pytest.approx(r.static_margin + r.c / r.mass, rel=1e-10, abs=1e-12)
    for factor in (0.3, 3.0):
        r2 = linear_stability(body, CLAY, _scaled(body, mp, mp.mass * factor), 500.0)
        assert r2.margin == pytest.approx(r.static_margin + r.c / r2.mass, rel=1e-9, abs=1e-12)
        assert r2.c == pytest.approx(r.c, rel=1e-9)
    if r.critical_mass is not None:
        r3 = linear_stability(body, CLAY, _scaled(body, mp, r.critical_mass), 500.0)
        assert abs(r3.margin) < 1e-9 * abs(r.static_margin)


def test_seed_claim_2_lighter_or_forward_c_raises_margin():
    body = BODIES["finned4"]
    mp = body.mass_properties(density=7850.0)
    margins = [linear_stability(body, CLAY, _scaled(body, mp, mp.mass * f), 500.0).margin
               for f in (2.0, 1.0, 0.5, 0.25)]
    assert np.all(np.diff(margins) > 0)
    by_xc = []
    for xc in (0.8, 0.7, 0.6, 0.5):  # toward the vertex, same m and J about C
        m2 = body.mass_properties(density=7850.0, x_c=xc)
        by_xc.append(linear_stability(body, CLAY, m2, 500.0).margin)
    assert np.all(np.diff(by_xc) > 0)


def test_reciprocity_for_pressure_and_constant_friction_not_coulomb():
    body = Cone(1.0, BETA)
    mp = body.mass_properties(density=7850.0)
    for medium in (FRICTIONLESS, Medium(A1=2700.0, C1=4e5, friction="constant", tau0=5e4)):
        r = linear_stability(body, medium, mp, 300.0)
        assert r.length * r.Y_q == pytest.approx(-r.M_a, rel=1e-9)
    r = linear_stability(body, FRICTIONLESS.with_(friction="coulomb", k=0.2), mp, 300.0)
    assert abs(r.length * r.Y_q + r.M_a) > 1e-3 * abs(r.M_a)


def test_slender_frictionless_cone_limits():
    """h = 2/(3 cos^2 beta) - 3/4 -> -1/12 exactly (homogeneous cone, x_c = 3L/4), and
    m_cr -> 2 A1 volume with a relative correction O(beta^2): halving beta quarters it (to
    the O(beta^4) term, ~2 % at these angles)."""
    dev = []
    for deg in (1.0, 0.5):
        beta = math.radians(deg)
        body = Cone(1.0, beta)
        mp = body.mass_properties(density=3000.0)
        r = linear_stability(body, FRICTIONLESS, mp, 300.0)
        assert r.static_margin == pytest.approx(2 / (3 * math.cos(beta) ** 2) - 0.75, rel=1e-8)
        dev.append(r.critical_mass / (2 * 2700.0 * mp.volume) - 1)
    assert 0 < dev[1] < dev[0] < 1e-2
    assert dev[0] / dev[1] == pytest.approx(4.0, rel=0.02)


@pytest.mark.parametrize("fins", [3, 4, 6])
def test_plane_of_motion_does_not_matter_for_three_or_more_fins(fins):
    body = FinnedBody(1.0, math.radians(3.0), fins, 0.4, math.radians(75.0), 0.1)
    mp = body.mass_properties(density=7850.0)
    ref = linear_stability(body, CLAY, mp, 500.0, chi=0.0)
    for chi in (0.37, 1.1, 2.5):
        r = linear_stability(body, CLAY, mp, 500.0, chi=chi)
        assert np.allclose(r.A, ref.A, rtol=1e-9, atol=1e-12)
    assert analysis_planes(body) == (0.0,)


def test_two_fins_analyse_both_planes_and_report_the_worse():
    body = FinnedBody(1.0, math.radians(3.0), 2, 0.3, math.radians(80.0))
    mp = body.mass_properties(density=7850.0)
    a, b = (linear_stability(body, CLAY, mp, 500.0, chi) for chi in analysis_planes(body))
    assert abs(a.margin - b.margin) > 1e-3 * abs(a.margin)  # the planes differ
    assert worst_plane(body, CLAY, mp, 500.0).margin == min(a.margin, b.margin)


def _finite_difference_margin(body, medium, mp, V, h=1e-5):
    """Delta and tr A by a second route: the load derivatives by central differences of the
    patch loads in alpha and q (theory section 7), A from its closed form."""
    from limstab.models.loads import patch_loads

    L = body.length

    def lat(a, q):
        F, M = patch_loads(body, medium, mp.x_c, *plane_state(V, a, q, L))
        return np.array([F[1], M[2]]) / V**2

    d0 = patch_loads(body, medium, mp.x_c, *plane_state(V, 0.0, 0.0, L))[0][0] / V**2
    (Ya, Ma), (Yq, Mq) = ((lat(h, 0) - lat(-h, 0)) / (2 * h), (lat(0, h) - lat(0, -h)) / (2 * h))
    m, J = mp.mass, mp.J
    A = np.array([[L / m * (d0 - Ya), -(1 + L * Yq / m)],
                  [L**2 * Ma / J, L**2 * Mq / J + L * d0 / m]])
    return J * np.linalg.det(A) / (L**3 * abs(Ya)), np.trace(A)


def test_margin_vs_speed_against_finite_differences_and_high_speed_limit():
    """The mapped frozen Delta(V) and tr A(V) (the loads' CasADi Jacobian, on one thread per
    core) against central differences of the patch loads with A from the theory's closed
    form: truncation O(h^2) ~ 1e-10 and round-off ~ 1e-16 / h ~ 1e-11 of the loads, so 1e-6
    relative; and against one call per speed (to round-off)."""
    body = BODIES["finned4"]
    mp = body.mass_properties(density=7850.0)
    speeds = np.array([50.0, 200.0, 800.0])
    margins, traces = margin_vs_speed(body, CLAY, mp, speeds)
    for v, d, t in zip(speeds, margins, traces):
        one = linear_stability(body, CLAY, mp, float(v))
        # the same coefficients; Delta and tr A by numpy in another order: round-off
        assert d == pytest.approx(one.margin, rel=1e-13)
        assert t == pytest.approx(one.trace, rel=1e-13)
        d_fd, t_fd = _finite_difference_margin(body, CLAY, mp, v)
        assert d == pytest.approx(d_fd, rel=1e-6)
        assert t == pytest.approx(t_fd, rel=1e-6)
    # as V grows the clay coefficients tend to those of the high-velocity medium (C1/V^2 -> 0,
    # capped friction / V^2 -> 0): the differences fall like 1/V^2
    hi = linear_stability(body, high_speed_medium(CLAY), mp, 1.0)
    d1 = abs(linear_stability(body, CLAY, mp, 1e4).margin - hi.margin)
    d2 = abs(linear_stability(body, CLAY, mp, 2e4).margin - hi.margin)
    assert d2 < 0.3 * d1 and d2 < 1e-3 * abs(hi.margin)


def test_the_binomial_high_speed_limit_keeps_a2_and_drops_c2():
    """High-velocity limit of binomial friction (theory section 7): C1, C2 -> 0, A2 stays.
    The margin at speed V tends to the limit's like 1/V^2 (C1/V^2 and C2/V^2); a limit that
    dropped A2 as well would differ by a V-independent amount and fail the ratio."""
    body = BODIES["finned4"]
    mp = body.mass_properties(density=7850.0)
    med = CLAY.with_(friction="binomial", A2=0.3 * CLAY.A1, C2=2 * CLAY.tau_s)
    lim = high_speed_medium(med)
    assert (lim.friction, lim.C1, lim.C2, lim.A2) == ("binomial", 0.0, 0.0, med.A2)
    hi = linear_stability(body, lim, mp, 1.0)
    d1 = abs(linear_stability(body, med, mp, 1e4).margin - hi.margin)
    d2 = abs(linear_stability(body, med, mp, 2e4).margin - hi.margin)
    # Delta is analytic in 1/V^2: d1/d2 = 4 (1 + O(C1 / (A1 V^2))), measured 3.99999; 1e-3
    # leaves round-off room (d2 ~ 2e-7 of a margin 0.04 computed to ~1e-13)
    assert d1 / d2 == pytest.approx(4.0, rel=1e-3)


def test_frozen_criterion_fails_at_low_speed_through_the_strength_term():
    """d0 = D / V^2 contains C1 S / V^2 -> infinity as V -> 0, so tr A > 0 there: every
    body is frozen-unstable at low speed (only the sign is held: at 0.1 V_min the ratio
    tr A m / (2 L d0) was 0.58, the other terms of tr A are not yet negligible) (Delta itself dips negative in a band above
    that and turns positive again as V -> 0; see models/stability.py). Above V_min this
    stable body stays stable."""
    body = BODIES["finned4"]
    mp = body.mass_properties(density=7850.0)
    sr = speed_range(body, CLAY, mp, 600.0, n=32)
    assert sr.stable and sr.margin_min > 0
    low = linear_stability(body, CLAY, mp, 0.1 * sr.v_min)
    assert low.trace > 0 and not low.stable
    band = margin_vs_speed(body, CLAY, mp, np.geomspace(0.2 * sr.v_min, sr.v_min, 16))[0]
    assert band.min() < 0


def test_bad_input_is_named():
    from limstab.models.medium import InputError
    body = BODIES["cone"]
    mp = body.mass_properties(density=7850.0)
    with pytest.raises(InputError, match="motion.velocity"):
        linear_stability(body, CLAY, mp, -5.0)
    with pytest.raises(InputError, match="speeds"):
        margin_vs_speed(body, CLAY, mp, [100.0, float("nan")])


def _mesh_coefficients(mesh, body, mp, medium, V, chi, h=1e-5):
    """``(d0, Y_a, M_a, Y_q, M_q)`` of the mesh route (models/mesh_loads.py: its own surface,
    numpy tractions, facets clipped at the exact contact line): the drag at alpha = 0 and
    central differences of the lateral loads (step 1e-5: the clipped mesh loads are smooth
    in alpha and q, truncation ~1e-11, round-off ~1e-16 / h ~ 1e-11)."""
    from limstab.models.mesh_loads import mesh_loads

    ey, ez = np.array([0.0, math.cos(chi), math.sin(chi)]), np.array([0.0, -math.sin(chi),
                                                                      math.cos(chi)])

    def loads(a, q):
        U, O = (np.array(v, float).ravel() for v in plane_state(V, a, q, body.length, chi))
        return mesh_loads(mesh, medium, mp.x_c, U, O, contact="clip")

    def lat(a, q):
        F, M = loads(a, q)
        return np.array([F @ ey, M @ ez]) / V**2

    da = (lat(h, 0.0) - lat(-h, 0.0)) / (2 * h)
    dq = (lat(0.0, h) - lat(0.0, -h)) / (2 * h)
    return np.array([loads(0.0, 0.0)[0][0] / V**2, da[0], da[1], dq[0], dq[1]])


def _margin_of(r, coefficients):
    import dataclasses

    d0, Ya, Ma, Yq, Mq = coefficients
    r2 = dataclasses.replace(r, d0=d0, Y_a=Ya, M_a=Ma, Y_q=Yq, M_q=Mq)
    return dataclasses.replace(r2, A=explicit_A(r2)).margin


@pytest.mark.parametrize("area_ratio, resolutions", [
    (4.0, (32, 64, 128)),
    pytest.param(4.0, (128, 256, 512), marks=pytest.mark.slow),
    pytest.param(1.2, (128, 256, 512), marks=pytest.mark.slow),
], ids=["S4-coarse", "S4", "S1.2"])
def test_two_rib_bodies_margin_against_the_mesh_route(area_ratio, resolutions):
    """Issue 24 reported Delta of N = 2 ribbed bodies (x_f = 0) in a speed scan 4-6e-4 off an
    independent route while x_cp agreed. The mesh route is independent of the patch
    quadrature (its own surface and tractions); its error is second order in the element
    size, so Richardson's extrapolation R(n) = (4 c(2n) - c(n)) / 3 of its coefficients
    converges faster, and |R(2n) - R(n)| bounds the error of R(n) once it does (measured: the
    error of R falls 8-16 times per halving). Both planes, clay, just above the speed where
    the whole surface switches to the friction cap (V sin beta = u_sw: Delta jumps there),
    at 100 and 700 m/s. The patch route's Delta is inside that bound and, at the finest
    meshes, within the 1e-6 the issue asked (measured: at most 8e-8 relative, bound 1e-6;
    the 4e-4 is not there)."""
    import casadi as ca
    from limstab.design.comparison import ribbed_body
    from limstab.models.mesh import body_mesh
    from limstab.models.stress import switch_velocity

    beta = BETA
    body = ribbed_body(2, beta, 1.0, area_ratio * math.pi * math.tan(beta) ** 2)
    mp = body.mass_properties(density=7850.0)
    v_switch = float(switch_velocity(ca.DM(CLAY.params()))) / math.sin(beta)
    meshes = [body_mesh(body, n) for n in resolutions]
    fine = resolutions[0] >= 128
    for chi in analysis_planes(body):
        for V in (1.05 * v_switch, 100.0, 700.0):
            r = linear_stability(body, CLAY, mp, V, chi)
            c = [_mesh_coefficients(m, body, mp, CLAY, V, chi) for m in meshes]
            R1, R2 = (4 * c[1] - c[0]) / 3, (4 * c[2] - c[1]) / 3
            d1, d2 = _margin_of(r, R1), _margin_of(r, R2)
            bound = abs(d2 - d1) + 1e-9 * abs(r.margin)
            assert abs(d2 - r.margin) <= bound, (chi, V)
            if fine:
                assert abs(d2 - r.margin) < 1e-6 * abs(r.margin), (chi, V)
