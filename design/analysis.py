"""Analysis of one case: geometry, mass properties, drag, depth and the loads at the motion state.

:func:`analyze` is a pure function of a validated :class:`design.case.Case`; it returns a dict of
plain floats, strings and lists (JSON-ready), SI units (:data:`RESULT_KEYS`).

* ``drag``: the axial force ``F_x`` of the patch loads (:func:`models.loads.patch_loads`) in
  rectilinear motion at ``motion.velocity`` (``alpha = omega = 0``). For a cone or a finned body
  (all loaded surface at inclination beta) it equals ``f(beta, V) S`` (PHYSICS.md section 3).
* ``depth``: rectilinear penetration depth from ``motion.velocity`` to rest,
  ``H = int_0^V0 m V dV / D(V)``. Cone and finned body: the closed form
  :func:`models.optimum.depth` (their drag law is ``f(beta, V) S``). Cone with a skirt: its drag
  is not ``f(beta) S``, so ``H`` is the quadrature of ``m V / D(V)`` with ``D`` from the patch
  loads (:func:`rectilinear_depth`). ``None`` with a note where the body never stops
  (``C1 = 0`` and friction vanishing at zero speed).
* ``force``, ``moment``: patch loads at the planar state ``U_c = -V (cos a, sin a, 0)``,
  ``Omega = omega e_z`` (PHYSICS.md section 1), body axes, moment about C.
* Stability of rectilinear motion (PHYSICS.md section 7, :mod:`design.stability`), in the
  worst plane of motion (the fin plane or the one normal to it for N = 2): ``x_cp`` [m],
  ``static_margin`` h, ``margin`` Delta at ``motion.velocity``, ``margin_high_speed`` (the
  high-velocity limit), ``critical_mass`` [kg] (null where none), ``damping`` (tr A per unit
  sbar), ``determinant`` (det A), ``eigenvalues`` ([re, im] per unit sbar = s/L), ``stable``
  (tr A < 0 and det A > 0 at ``motion.velocity``); the frozen-coefficient speed range
  ``[v_min, V]``: ``margin_min`` and ``v_at_margin_min`` [m/s], ``stable_speed_range``;
  ``damping_ratio``, ``wavelength`` [body lengths] (null for real eigenvalues) and
  ``efold_length`` [body lengths] of the dominant eigenvalue.
"""

from __future__ import annotations

import math
from itertools import pairwise

import numpy as np

from models import optimum
from models.bodies import SkirtCone
from models.loads import patch_loads, planar_state
from models.medium import InputError
from models.quadrature import gauss01

from .stability import speed_range, worst_plane

__all__ = ["analyze", "rectilinear_depth", "RESULT_KEYS", "DEPTH_SPEEDS"]

DEPTH_SPEEDS = 64
"""Gauss speeds of the depth quadrature (:func:`rectilinear_depth`), over all pieces."""

# key -> unit ("" dimensionless or text); the JSON object of `limstab analyze --json`
RESULT_KEYS = {
    "kind": "", "medium": "", "friction": "", "A1": "kg/m^3", "C1": "Pa",
    "length": "m", "beta": "rad", "beta_deg": "deg", "beta_source": "",
    "base_area": "m^2", "volume": "m^3",
    "mass": "kg", "density": "kg/m^3", "x_c": "m", "J": "kg m^2", "J_x": "kg m^2",
    "homogeneous": "",
    "velocity": "m/s", "alpha_deg": "deg", "omega": "rad/s",
    "drag": "N", "depth": "m", "depth_method": "",
    "force": "N", "moment": "N m",
    "plane_deg": "deg", "x_cp": "m", "static_margin": "", "margin": "",
    "margin_high_speed": "", "margin_c": "kg", "critical_mass": "kg", "damping": "1/L",
    "determinant": "1/L^2", "eigenvalues": "1/L", "stable": "",
    "damping_ratio": "", "wavelength": "L", "efold_length": "L",
    "v_min": "m/s", "margin_min": "", "v_at_margin_min": "m/s", "stable_speed_range": "",
    "notes": "",
}
SPEEDS = 128
"""Speeds of the frozen-coefficient Delta(V) over [v_min, V] (PHYSICS.md section 7: ~100 or
more, to resolve the mixed model's regime switches and the C1/V^2 term)."""


def _axial_drag(body, medium, x_c, V) -> float:
    """``F_x`` [N] of the patch loads at ``U_c = -V e_x``, ``Omega = 0``."""
    F, _ = patch_loads(body, medium, x_c, *planar_state(V, 0.0, 0.0))
    return float(F[0])


def _loaded_inclinations(body) -> tuple:
    """Inclinations [rad] of the surfaces loaded in rectilinear motion (where the mixed model
    switches, the drag law has a kink: the depth quadrature splits there)."""
    if isinstance(body, SkirtCone):
        return (body.beta, body.skirt_beta)
    return (body.beta,)


def rectilinear_depth(body, medium, mass: float, V0: float, x_c: float,
                      n: int = DEPTH_SPEEDS) -> float:
    """Depth of rectilinear penetration ``H = int_0^V0 m V dV / D(V)`` [m] by quadrature.

    ``D(V)`` [N] is the axial patch load at ``alpha = omega = 0``: any body shape. The interval
    is cut at the mixed model's switch speeds of the loaded surfaces
    (:func:`models.optimum.switch_speed`), where ``D`` has kinks. On each piece
    ``[v0, v1]``, ``D`` is binomial for a body whose loaded surfaces are cones and planes
    (``D = a V^2 + c``, PHYSICS.md section 3); the piece is integrated by Gauss-Legendre in
    ``tau = ln(D_fit(V) / D_fit(v0))``, with ``D_fit = a V^2 + c`` through two patch-load values,
    so that ``m V dV / D = (m / 2a) (D_fit / D) dtau``: exact when the law is binomial, and
    smooth (so spectrally convergent) otherwise. ``n`` Gauss speeds in all (at least 16 a
    piece).

    Parameters
    ----------
    body : a body family instance.  medium : Medium.  mass : [kg].  V0 : impact speed [m/s].
    x_c : centre of mass [m] (does not enter the force).

    Raises
    ------
    InputError
        The drag does not stay positive as V -> 0 (the body never stops).
    """
    cuts = sorted({v for b in _loaded_inclinations(body)
                   for v in (optimum.switch_speed(b, medium),) if 0.0 < v < V0})
    edges = [0.0, *cuts, V0]
    n_piece = max(16, n // (len(edges) - 1))
    nodes, weights = gauss01(n_piece)
    H = 0.0
    for v0, v1 in pairwise(edges):
        va = v0 if v0 > 0 else 0.5 * v1  # D(0) is a limit (no contact at rest): fit above 0
        Da, D1 = _axial_drag(body, medium, x_c, va), _axial_drag(body, medium, x_c, v1)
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
        ratio = [D0 * math.exp(tau) / _axial_drag(body, medium, x_c, v)
                 for tau, v in zip(taus, V, strict=True)]
        H += mass / (2 * a) * T * float(np.dot(weights, ratio))
    return H


def analyze(case) -> dict:
    """Analyze a case (:class:`design.case.Case`): a dict of :data:`RESULT_KEYS` in SI.

    Pure: the same case gives the same numbers; nothing is written or printed. ``depth`` is
    ``None`` (with an entry in ``notes``) where the body never stops.
    """
    body, medium, motion = case.body, case.medium, case.motion
    mp = case.mass_properties()
    V = motion.velocity
    S = body.base_area
    notes = []
    drag = _axial_drag(body, medium, mp.x_c, V)
    F, M = patch_loads(body, medium, mp.x_c, *planar_state(V, motion.alpha, motion.omega))

    depth = None
    if isinstance(body, SkirtCone):
        method = (f"quadrature of m V / D(V), D from the patch loads at {DEPTH_SPEEDS} Gauss "
                  "speeds (the skirt's drag is not f(beta) S)")
    else:
        method = "closed form (m/S) int V dV / f(beta, V) (optimum body, drag f(beta, V) S)"
    try:
        # The closed form also decides whether any body stops in this medium (C1 > 0 or
        # friction that does not vanish at zero speed), whatever its shape.
        depth = optimum.depth(body.beta, V, mp.mass, S, medium)
        if isinstance(body, SkirtCone):
            depth = rectilinear_depth(body, medium, mp.mass, V, mp.x_c)
    except InputError as e:
        depth = None
        notes.append(f"depth = null: {e}")
    lin = worst_plane(body, medium, mp, V)
    sr = speed_range(body, medium, mp, V, v_min=case.simulation.v_min, n=SPEEDS)
    if sr.margin_min < 0 < lin.margin:
        notes.append(f"the frozen Delta turns negative at {sr.v_at_min:.4g} m/s, within "
                     f"the speed range [{sr.v_min:.4g}, {V:g}] m/s")
    if not mp.homogeneous:
        notes.append("inhomogeneous mass distribution: x_c, J or J_x prescribed in [mass]")

    return {
        "kind": body.kind,
        "medium": medium.name,
        "friction": medium.friction,
        "A1": medium.A1,
        "C1": medium.C1,
        "length": float(body.length),
        "beta": float(body.beta),
        "beta_deg": math.degrees(body.beta),
        "beta_source": case.beta_source,
        "base_area": S,
        "volume": mp.volume,
        "mass": mp.mass,
        "density": mp.density,
        "x_c": mp.x_c,
        "J": mp.J,
        "J_x": mp.J_x,
        "homogeneous": mp.homogeneous,
        "velocity": V,
        "alpha_deg": math.degrees(motion.alpha),
        "omega": motion.omega,
        "drag": drag,
        "depth": None if depth is None else float(depth),
        "depth_method": method,
        "force": [float(v) for v in F],
        "moment": [float(v) for v in M],
        "plane_deg": math.degrees(lin.chi),
        "x_cp": lin.x_cp,
        "static_margin": lin.static_margin,
        "margin": lin.margin,
        "margin_high_speed": sr.high.margin,
        "margin_c": lin.c,
        "critical_mass": lin.critical_mass,
        "damping": lin.trace,
        "determinant": lin.det,
        "eigenvalues": [[float(e.real), float(e.imag)] for e in lin.eigenvalues],
        "stable": bool(lin.stable),
        "damping_ratio": lin.damping_ratio,
        "wavelength": lin.wavelength,
        "efold_length": lin.efold_length,
        "v_min": sr.v_min,
        "margin_min": sr.margin_min,
        "v_at_margin_min": sr.v_at_min,
        "stable_speed_range": sr.stable,
        "notes": notes,
    }
