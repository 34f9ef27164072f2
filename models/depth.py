"""Depth of rectilinear penetration, ``H = int_0^V0 m V dV / D(V)`` [m] (theory section 3).

One home for the choice of route (:func:`penetration_depth`): a body whose whole loaded
surface has one inclination (the optimum cone, pyramids, finned bodies) has the drag law
``D = f(beta, V) S`` and the closed form :func:`limstab.models.optimum.depth`; any other body
(the cone with a skirt) is integrated by quadrature of the patch loads
(:func:`rectilinear_depth`).
"""

from __future__ import annotations

import math
from itertools import pairwise

import numpy as np

from . import optimum
from .errors import InputError
from .loads import patch_loads, planar_state
from .quadrature import gauss01

__all__ = ["DEPTH_SPEEDS", "axial_drag", "rectilinear_depth", "penetration_depth", "depth_method",
           "drag_expression", "depth_expression"]

DEPTH_SPEEDS = 64
"""Gauss speeds of the depth quadrature (:func:`rectilinear_depth`), over all pieces."""


def axial_drag(body, medium, V: float, x_c: float | None = None) -> float:
    """Drag ``D = F_x`` [N] of the patch loads in rectilinear motion at speed ``V`` [m/s]
    (``U_c = -V e_x``, ``Omega = 0``); ``x_c`` [m] is only the moment's reference point."""
    x_c = 0.5 * body.length if x_c is None else x_c
    F, _ = patch_loads(body, medium, x_c, *planar_state(V, 0.0, 0.0))
    return float(F[0])


def is_optimum_body(body) -> bool:
    """True if the whole surface loaded in rectilinear motion has one inclination (then the
    drag law is ``f(beta, V) S``)."""
    return len(body.loaded_inclinations) == 1


def depth_method(body) -> str:
    """One line saying which route :func:`penetration_depth` takes for ``body``."""
    if is_optimum_body(body):
        return "closed form (m/S) int V dV / f(beta, V) (optimum body, drag f(beta, V) S)"
    return (f"quadrature of m V / D(V), D from the patch loads at {DEPTH_SPEEDS} Gauss "
            "speeds (the loaded surface has more than one inclination)")


def penetration_depth(body, medium, mass: float, V0: float) -> float:
    """Depth [m] of rectilinear penetration from ``V0`` [m/s] to rest of a body of ``mass``
    [kg]: the closed form for an optimum body, :func:`rectilinear_depth` otherwise.

    Raises
    ------
    InputError
        The body never stops (``C1 = 0`` and friction vanishing at zero speed), or bad input.

    Examples
    --------
    A frictionless cone has ``H = m / (2 a S) ln(1 + a V0^2 / C1)``, ``a = A1 sin^2 beta``:

    >>> import math
    >>> from limstab.models import Cone, Medium
    >>> med = Medium(A1=2000.0, C1=1.0e6, friction="none")
    >>> cone = Cone(length=1.0, beta=math.radians(10.0))
    >>> H = penetration_depth(cone, med, mass=10.0, V0=300.0)
    >>> a = med.A1 * math.sin(cone.beta) ** 2
    >>> abs(H / (10.0 / (2 * a * cone.base_area) * math.log1p(a * 300.0**2 / med.C1)) - 1) < 1e-12
    True
    """
    # The closed form also decides whether any body stops in this medium (C1 > 0 or friction
    # that does not vanish at zero speed), whatever its shape; a body without a half-angle
    # (a projectile) is checked by the quadrature's own test of D(V) > 0 at rest.
    if hasattr(body, "beta"):
        H = optimum.depth(body.beta, V0, mass, body.base_area, medium)
    if not is_optimum_body(body):
        H = rectilinear_depth(body, medium, mass, V0)
    return float(H)


def _optimum_inclination(body, what: str):
    """The one loaded inclination of an optimum body with decision variables, or an
    InputError saying that ``what`` has no closed form for this body."""
    try:
        incl = body.loaded_inclinations
    except (TypeError, RuntimeError, NotImplementedError):
        incl = ()
    if len(incl) != 1:
        raise InputError(f"{what} as an expression needs an optimum body (one loaded "
                         f"inclination: a cone or a finned body), not a {body.kind}")
    return incl[0]


def drag_expression(body, medium, V):
    """Drag [N] in rectilinear motion at speed ``V`` [m/s] as a CasADi expression of the
    body's decision variables: for an optimum body the closed form ``f(beta, V) S``
    (:func:`limstab.models.optimum.resistance_expr`, theory section 3); for any other (the
    cone with a skirt) the axial patch load at the design NLP's quadrature
    (:data:`limstab.models.stability.NLP_RESOLUTION`). Both equal :func:`axial_drag` of the
    numeric body (tested)."""
    try:
        beta = _optimum_inclination(body, "the drag")
    except InputError:
        import casadi as ca

        from .loads import loads_function
        from .stability import NLP_RESOLUTION

        F, _ = loads_function(body, medium.friction, NLP_RESOLUTION)(
            ca.DM([-V, 0.0, 0.0]), ca.DM.zeros(3), body.parameter_vector(),
            0.5 * body.length, medium.params())
        return F[0]
    return optimum.resistance_expr(beta, V, medium.params(), medium.friction) * body.base_area


def depth_expression(body, medium, mass, V0):
    """Depth [m] of rectilinear penetration from ``V0`` [m/s] of an optimum body of ``mass``
    [kg] as a CasADi expression (the closed form :func:`limstab.models.optimum.depth_expr`);
    infinite where the body never stops (``C1 = 0`` and friction vanishing at rest)."""
    beta = _optimum_inclination(body, "the depth")
    return optimum.depth_expr(beta, V0, mass, body.base_area, medium.params(),
                              medium.friction)


def rectilinear_depth(body, medium, mass: float, V0: float, n: int = DEPTH_SPEEDS) -> float:
    """Depth of rectilinear penetration ``H = int_0^V0 m V dV / D(V)`` [m] by quadrature.

    ``D(V)`` [N] is the axial patch load at ``alpha = omega = 0``: any body shape. The interval
    is cut at the mixed model's switch speeds of the loaded surfaces
    (:func:`limstab.models.optimum.switch_speed`), where ``D`` has kinks. On each piece
    ``[v0, v1]``, ``D`` is binomial for a body whose loaded surfaces are cones and planes
    (``D = a V^2 + c``, theory section 3); the piece is integrated by Gauss-Legendre in
    ``tau = ln(D_fit(V) / D_fit(v0))``, with ``D_fit = a V^2 + c`` through two patch-load values,
    so that ``m V dV / D = (m / 2a) (D_fit / D) dtau``: exact when the law is binomial, and
    smooth (so spectrally convergent) otherwise. ``n`` Gauss speeds in all (at least 16 a
    piece).

    Parameters
    ----------
    body : a body family instance.  medium : Medium.  mass : [kg].  V0 : impact speed [m/s].

    Raises
    ------
    InputError
        The drag does not stay positive as V -> 0 (the body never stops).
    """
    cuts = sorted({v for b in body.loaded_inclinations
                   for v in (optimum.switch_speed(b, medium),) if 0.0 < v < V0})
    edges = [0.0, *cuts, V0]
    n_piece = max(16, n // (len(edges) - 1))
    nodes, weights = gauss01(n_piece)
    H = 0.0
    for v0, v1 in pairwise(edges):
        va = v0 if v0 > 0 else 0.5 * v1  # D(0) is a limit (no contact at rest): fit above 0
        Da, D1 = axial_drag(body, medium, va), axial_drag(body, medium, v1)
        a = (D1 - Da) / (v1**2 - va**2)
        c = D1 - a * v1**2
        D0 = a * v0**2 + c
        if not (a > 0 and D0 > 0):
            raise InputError(
                f"depth: the drag law D = a V^2 + c of this body has a = {a:g} N s^2/m^2, "
                f"D({v0:g} m/s) = {D0:g} N; the quadrature needs both positive")
        T = math.log1p(a * (v1**2 - v0**2) / D0)
        taus = T * nodes
        V = np.sqrt(v0**2 + D0 * np.expm1(taus) / a)
        ratio = [D0 * math.exp(tau) / axial_drag(body, medium, v)
                 for tau, v in zip(taus, V, strict=True)]
        H += mass / (2 * a) * T * float(np.dot(weights, ratio))
    return H
