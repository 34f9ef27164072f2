"""Closed-form linear coefficients of the optimum cone, derived symbolically step by step.

Run ``python -m limstab.models.derivations [none|coulomb]`` to print the derivation; the tests compare
its result with the CasADi Jacobian of the exact patch loads (tests/unit/test_derivations.py).
This module needs ``sympy`` (the ``derive`` / ``test`` extras): the derivation is symbolic
integration, which sympy does and CasADi (a numeric AD tool) does not.

The steps (theory sections 1, 2, 5, 7), for a cone of half-angle ``beta`` and length ``L``
in a medium with ``sigma_n = A1 un^2 + C1`` and no or Coulomb friction (``k sigma_n``):

1. Surface: ``P(x, phi) = (x, x tan(b) cos(phi), x tan(b) sin(phi))``, outward normal
   ``nu = (-sin b, cos b cos phi, cos b sin phi)``, area element
   ``dS = x tan(b) / cos(b) dx dphi``, ``0 <= x <= L``, ``0 <= phi < 2 pi``.
2. State: ``U_c = -V (cos a, sin a, 0)``, ``Omega = (0, 0, q V / L)``; ``R = P - (x_c, 0, 0)``,
   ``U = U_c + Omega x R``.
3. Small perturbation: ``a = eps a1``, ``q = eps q1``; every integrand ``g`` is replaced by
   ``g(0) + eps g'(0)``. At ``eps = 0``, ``un = V sin b > 0`` on the whole lateral surface
   (full contact, so no clipping enters the linear terms) and the base moves away from the
   medium (unloaded).
4. Traction ``t = -sigma_n nu - k sigma_n U_t / |U_t|``, ``U_t = U - un nu``; moment density
   ``R x t``.
5. Integrate over ``phi`` (trigonometric polynomials after step 3: each monomial
   ``cos^m sin^n`` in closed form), then over ``x`` (a polynomial).
6. Coefficients per ``V^2``: ``d0 = F_x / V^2`` at ``eps = 0``; ``Y_a = dF_y/da``,
   ``Y_q = dF_y/dq``, ``M_a = dM_z/da``, ``M_q = dM_z/dq``, divided by ``V^2``.
"""

from __future__ import annotations

import sys

__all__ = ["derive", "coefficients", "main"]


def _sympy():
    try:
        import sympy as sp
    except ImportError as e:  # pragma: no cover - sympy is in the test and derive extras
        raise ImportError("models.derivations needs sympy: pip install 'limstab[derive]'") from e
    return sp


def derive(friction: str = "coulomb", out=None) -> dict:
    """The closed forms ``{d0, Y_a, Y_q, M_a, M_q}`` (sympy expressions in ``A1, C1, k, V,
    beta, L, x_c``) for ``friction`` ``"none"`` or ``"coulomb"``; with ``out`` (a text
    stream) every step is printed."""
    if friction not in ("none", "coulomb"):
        raise ValueError(f"friction = {friction!r}: the derivation covers 'none' and 'coulomb'")
    sp = _sympy()
    say = (lambda *a: print(*a, file=out)) if out is not None else (lambda *a: None)
    A1, C1, k, V, b, L, xc = _symbols()
    if friction == "none":
        k = sp.Integer(0)
    x, phi, eps, a1, q1 = sp.symbols("x phi epsilon alpha_1 q_1", real=True)

    say("Step 1. Surface of the cone, outward normal and area element")
    P = sp.Matrix([x, x * sp.tan(b) * sp.cos(phi), x * sp.tan(b) * sp.sin(phi)])
    nu = sp.Matrix([-sp.sin(b), sp.cos(b) * sp.cos(phi), sp.cos(b) * sp.sin(phi)])
    dS = x * sp.tan(b) / sp.cos(b)
    say("  P  =", list(P))
    say("  nu =", list(nu))
    say("  dS = (", dS, ") dx dphi")

    say("Step 2. Planar state and the velocity of a surface point")
    alpha, q = eps * a1, eps * q1
    Uc = -V * sp.Matrix([sp.cos(alpha), sp.sin(alpha), 0])
    Om = sp.Matrix([0, 0, q * V / L])
    R = P - sp.Matrix([xc, 0, 0])
    U = Uc + Om.cross(R)
    un = sp.simplify(U.dot(nu))
    say("  U.nu =", un)

    def lin(g):
        g0 = sp.simplify(g.subs(eps, 0))
        g1 = sp.simplify(sp.diff(g, eps).subs(eps, 0))
        return g0, g1

    un0, un1 = lin(un)
    say("Step 3. First order in eps (alpha = eps alpha_1, q = eps q_1)")
    say("  U.nu = ", un0, " + eps *", un1)

    say("Step 4. Traction and moment density, to first order in eps")
    sn0 = A1 * un0**2 + C1
    sn1 = 2 * A1 * un0 * un1  # d(sigma_n)/d eps
    say("  sigma_n = A1 (U.nu)^2 + C1 =", sn0, " + eps *", sp.simplify(sn1))
    t0 = -sn0 * nu
    t1 = -sn1 * nu
    if friction == "coulomb":
        # U_t = U - (U.nu) nu and its unit vector e = U_t/|U_t|: at eps = 0 the medium slides
        # along the generator, U_t0 = -V cos(b) (cos b, sin b cos phi, sin b sin phi), with
        # |U_t0| = V cos(b) > 0 (0 < b < pi/2); the first-order change of a unit vector is
        # the part of dU_t normal to it: de = (dU_t - e0 (e0 . dU_t)) / |U_t0|.
        Ut = U - un * nu
        Ut0 = Ut.subs(eps, 0).applyfunc(sp.simplify)
        Ut1 = sp.diff(Ut, eps).subs(eps, 0).applyfunc(sp.simplify)
        nt = V * sp.cos(b)
        e0 = (Ut0 / nt).applyfunc(sp.simplify)
        e1 = ((Ut1 - e0 * e0.dot(Ut1)) / nt).applyfunc(sp.simplify)
        say("  U_t(eps = 0) / |U_t| =", list(e0))
        say("  d(U_t/|U_t|)/d eps   =", list(e1))
        t0 = t0 - k * sn0 * e0
        t1 = t1 - k * (sn1 * e0 + sn0 * e1)
    R0 = R.subs(eps, 0)
    m1 = R0.cross(t1)  # R does not depend on the state
    say("  t = -sigma_n nu" + (" - k sigma_n U_t/|U_t|" if friction == "coulomb" else "")
        + ";  moment density R x t, R = P - (x_c, 0, 0)")

    say("Step 5. Linearized integrands, integrated over phi in [0, 2 pi], then x in [0, L]")

    def integrate(g):
        # a polynomial in cos(phi), sin(phi) and x (step 3 removed every root and quotient
        # of the state): each monomial integrates in closed form (_trig_moment), then x^n
        # over [0, L]; the same integral as sympy's integrate (a test), without its search:
        # derive("coulomb") 12 s instead of 70 s
        c, s = sp.symbols("c_phi s_phi")
        g = sp.expand(sp.expand_trig(g * dS).subs({sp.cos(phi): c, sp.sin(phi): s}))
        poly = sp.Poly(g, c, s, x)
        if poly.free_symbols_in_domain & {phi, c, s, x}:  # pragma: no cover - a wrong step
            raise ValueError("derive: an integrand that is not a trigonometric polynomial")
        return sum(coef * _trig_moment(m, n) * L ** (p + 1) / (p + 1)
                   for (m, n, p), coef in poly.terms())

    Fx = integrate(t0[0])
    Fy = integrate(t1[1])
    Mz = integrate(m1[2])

    def grouped(e):  # for reading: one factored coefficient per perturbation
        parts = sp.collect(sp.expand(e), [a1, q1], evaluate=False)
        return " + ".join(f"{v} * ({sp.factor(c)})" if v != 1 else f"({sp.factor(c)})"
                          for v, c in parts.items())

    say("  F_x(eps = 0)        =", grouped(Fx))
    say("  dF_y/deps           =", grouped(Fy))
    say("  dM_z/deps           =", grouped(Mz))

    say("Step 6. Coefficients per V^2 (alpha, q components of the eps-derivatives), written")
    say("        as A1 * (dynamic part) + (C1 / V^2) * (strength part)")
    raw = {"d0": Fx, "Y_a": sp.diff(Fy, a1), "Y_q": sp.diff(Fy, q1),
           "M_a": sp.diff(Mz, a1), "M_q": sp.diff(Mz, q1)}
    res = {}
    for key, v in raw.items():
        e = sp.expand(v / V**2)
        dyn = sp.factor(sp.trigsimp(e.coeff(A1)))
        stre = sp.factor(sp.trigsimp(sp.expand(e.coeff(C1) * V**2)))
        res[key] = A1 * dyn + C1 / V**2 * stre
        say(f"  {key:4s} = A1 * ({dyn})" + (f"\n         + C1/V^2 * ({stre})" if stre != 0 else ""))
    return res


def _trig_moment(m: int, n: int):
    """``int_0^{2 pi} cos(phi)^m sin(phi)^n dphi``: zero unless ``m`` and ``n`` are even,
    else ``2 Gamma((m+1)/2) Gamma((n+1)/2) / Gamma((m+n)/2 + 1)`` (the Beta function over
    the four quadrants); exact (sympy rationals times pi)."""
    sp = _sympy()
    if m % 2 or n % 2:
        return sp.Integer(0)
    return sp.simplify(2 * sp.gamma(sp.Rational(m + 1, 2)) * sp.gamma(sp.Rational(n + 1, 2))
                       / sp.gamma(sp.Rational(m + n, 2) + 1))


_CACHE: dict = {}


def _symbols():
    """``A1, C1, k, V, beta, L, x_c`` with their assumptions (the same objects every call)."""
    sp = _sympy()
    return (sp.Symbol("A1", positive=True), sp.Symbol("C1", nonnegative=True),
            sp.Symbol("k", nonnegative=True), sp.Symbol("V", positive=True),
            sp.Symbol("beta", positive=True), sp.Symbol("L", positive=True),
            sp.Symbol("x_c", positive=True))


def coefficients(friction: str, A1: float, C1: float, k: float, V: float, beta: float,
                 L: float, x_c: float) -> dict:
    """Numbers from :func:`derive`: ``d0, Y_a, Y_q`` [kg/m], ``M_a, M_q`` [kg] (SI inputs,
    ``beta`` [rad])."""
    sp = _sympy()
    if friction not in _CACHE:
        exprs = derive(friction)
        syms = _symbols()
        _CACHE[friction] = {key: sp.lambdify(syms, e, "math") for key, e in exprs.items()}
    return {key: float(f(A1, C1, k, V, beta, L, x_c)) for key, f in _CACHE[friction].items()}


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    frictions = argv or ["none", "coulomb"]
    for fr in frictions:
        print(f"=== optimum cone, friction: {fr} ===")
        derive(fr, out=sys.stdout)
        print()
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
