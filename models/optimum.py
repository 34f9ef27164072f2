"""Optimum angle, least drag and depth of optimum bodies, theory section 3.

An element of inclination ``beta`` [rad] to the axis has ``U.nu = V sin(beta)`` in rectilinear
motion, so its axial resistance per unit of base (projected) area is ::

    f(beta, V) = sigma_n + sigma_tau cot(beta),   sigma_n = A1 V^2 sin^2(beta) + C1   [Pa]

and the depth of rectilinear penetration from the impact speed V0 to rest is ::

    H = (m/S) * int_0^V0 V dV / f(beta, V)                                             [m]

CasADi is the spine: :func:`resistance_expr` and :func:`depth_expr` build the expressions of
``beta``, ``V`` and the medium parameter vector ``mp = Medium.params() = [A1, C1, k, tau0,
tau_s]``; the numeric functions evaluate compiled ``casadi.Function`` objects (cached per friction
model in ``_FUNCS``) and take every derivative from CasADi (no finite differences).

Facts used below (derived in the docstrings, checked in ``tests/unit/test_optimum.py``):

* **Mixed friction is a minimum of two smooth branches.** ``f = min(f_coul, f_cap)`` with
  ``f_coul = sigma_n (1 + k cot beta)`` and ``f_cap = sigma_n + tau_s cot beta`` (constant friction
  ``tau_s``), because ``sigma_tau = min(k sigma_n, tau_s)`` and ``cot beta > 0``. Hence
  ``min_beta f = min(min f_coul, min f_cap)``: ``beta_D`` is the minimizer of the better branch and
  automatically lies where that branch is active. The kink (``k sigma_n = tau_s``) is concave
  (the slope drops by ``2 k A1 V^2 cos^2 beta`` across it), so ``beta_D`` is never on the kink.
* **Zero-speed friction decides the degenerate cases.** Let ``tau_floor = sigma_tau(sigma_n = C1)``
  (the friction stress at ``U.nu -> 0``): ``tau0`` (constant), ``k C1`` (Coulomb),
  ``min(k C1, tau_s)`` (mixed), 0 (none). Since ``f >= C1 + tau_floor cot beta``:
  if ``tau_floor > 0``, ``f -> inf`` and ``H -> 0`` as ``beta -> 0``; if ``tau_floor = 0``,
  ``f > C1`` with ``f -> C1`` and ``H -> m V0^2 / (2 S C1)`` from below as ``beta -> 0``: the
  infimum (supremum) is not attained and there is no optimum angle (an infinitely slender body).
  The depth is infinite iff ``f(beta, 0) = C1 + tau_floor cot beta = 0``, i.e. ``C1 = 0`` and
  ``tau_floor = 0``.
* **The flat-nose end.** As ``beta -> pi/2``, ``cot beta -> 0`` and ``f -> A1 V^2 + C1`` for every
  friction model, with slope ``-sigma_tau < 0``: with friction, f always decreases toward the
  flat nose, and at low speed (or strong friction) the flat-nose limit beats the slender local
  minimum. Constant friction: ``f(beta) < A1 V^2 + C1`` for some beta iff
  ``tau0 cot beta < A1 V^2 cos^2 beta`` for some beta, i.e. iff ``tau0 < A1 V^2 / 2``
  (``max sin(beta) cos(beta) = 1/2``, at 45 deg). For constant friction with ``C1 = 0`` even ``H -> inf`` as ``beta -> pi/2`` (a flat
  face feels no friction and no strength term), although only within ``exp(-const)`` of 90 deg.
  The optimum angles are therefore searched on ``(0, BETA_MAX]`` with ``BETA_MAX = 89.9 deg``; an
  optimum at ``BETA_MAX`` is reported as "no optimum angle" (flat-nose limit).
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from .medium import FRICTION_MODELS, InputError, Medium, check_finite, tangential_stress
from .stress import NEVER_SWITCHES, switch_velocity

__all__ = [
    "BETA_MAX",
    "CRITERIA",
    "resistance_expr",
    "resistance",
    "depth_expr",
    "depth",
    "switch_speed",
    "zero_speed_friction",
    "drag_optimum_angle",
    "depth_optimum_angle",
    "least_drag",
    "optimum_angle",
]

BETA_MAX = math.radians(89.9)
"""Upper end [rad] of the optimum-angle search (the flat-nose end), module docstring."""

CRITERIA = ("drag", "depth")

_N_SCAN = 4001  # bracketing scan, geometric in beta (about 0.4 % relative spacing)
_FUNCS: dict = {}  # (kind, friction) -> casadi.Function


# -- symbolic expressions -------------------------------------------------------------------

def _check_friction(friction: str) -> None:
    if friction not in FRICTION_MODELS:
        raise InputError(f"medium.friction = {friction!r} is unknown; allowed: "
                         + ", ".join(repr(f) for f in FRICTION_MODELS))


def resistance_expr(beta, V, mp, friction: str, smooth: float = 0.0):
    """Axial resistance per unit base area ``f(beta, V)`` [Pa] as a CasADi expression.

    ``f = sigma_n + sigma_tau cot(beta)``, ``sigma_n = A1 V^2 sin^2(beta) + C1``
    (theory section 3). Works with SX/MX symbols and with numbers.

    Parameters
    ----------
    beta : float or CasADi expression
        Surface inclination to the axis [rad], in (0, pi/2).
    V : float or CasADi expression
        Speed [m/s].
    mp : vector
        ``[A1, C1, k, tau0, tau_s]`` (:meth:`models.medium.Medium.params`).
    friction : str
        Friction model; ``smooth`` as in :func:`models.medium.tangential_stress`.
    """
    _check_friction(friction)
    s = ca.sin(beta)
    sn = mp[0] * V**2 * s**2 + mp[1]
    if friction == "none":
        return sn
    st = tangential_stress(sn, friction, mp[2], mp[3], mp[4], smooth)
    return sn + st * ca.cos(beta) / s


def _log_segment(a, c, w1, w2):
    """``int V dV / (a V^2 + c)`` from ``V^2 = w1`` to ``V^2 = w2``:
    ``ln((c + a w2) / (c + a w1)) / (2a)``, written with log1p (exact for w1 = w2); where the
    ratio overflows (a strength of 1e-307 Pa, found by the property tests: depth = inf), as a
    difference of logarithms."""
    ratio = a * (w2 - w1) / (c + a * w1)
    big = ratio > 1e300
    return ca.if_else(big, ca.log(c + a * w2) - ca.log(c + a * w1),
                      ca.log1p(ca.if_else(big, 0.0, ratio))) / (2 * a)


def depth_expr(beta, V0, mass, base_area, mp, friction: str):
    """Depth of rectilinear penetration ``H`` [m] as a CasADi expression (closed form).

    ``H = (m/S) int_0^V0 V dV / f(beta, V)`` (theory section 3). For a binomial
    ``f = a V^2 + c``: ``H = m / (2 a S) ln(1 + a V0^2 / c)``, with ``a = A1 s^2``,
    ``c = C1`` (none), ``c = C1 + tau0 cot`` (constant), ``a, c`` times ``1 + k cot`` (Coulomb),
    ``a = (A1 + A2 cot) s^2``, ``c = C1 + C2 cot`` (binomial).
    Mixed: Coulomb below the switch speed ``V_sw^2 = (tau_s - k C1) / (k A1 s^2)`` (where
    ``k sigma_n = tau_s``), constant friction ``tau_s`` above it; ``V_sw = 0`` if
    ``k C1 >= tau_s`` (cap active at every speed). The switch enters through ``casadi.if_else``
    (``V_sw`` is clamped to ``[0, V0]``); H is C^1 in ``beta`` (the integrand is continuous at
    ``V_sw``). Infinite (division by zero) where ``C1 = 0`` and the friction vanishes at zero
    speed; the numeric :func:`depth` rejects that case first.

    Parameters: beta [rad], V0 impact speed [m/s], mass [kg], base_area [m^2], mp =
    Medium.params(), friction.
    """
    _check_friction(friction)
    A1, C1, k, tau0, tau_s = (mp[i] for i in range(5))
    s = ca.sin(beta)
    cot = ca.cos(beta) / s
    a = A1 * s**2
    W0 = V0**2
    if friction == "none":
        h = _log_segment(a, C1, 0, W0)
    elif friction == "constant":
        h = _log_segment(a, C1 + tau0 * cot, 0, W0)
    elif friction == "coulomb":
        g = 1 + k * cot
        h = _log_segment(a * g, C1 * g, 0, W0)
    elif friction == "binomial":  # k = A2/A1, tau0 = C2 - k C1: c = C1 + C2 cot
        g = 1 + k * cot
        h = _log_segment(a * g, C1 * g + tau0 * cot, 0, W0)
    else:  # mixed
        g = 1 + k * cot
        capped_at_v0 = k * (a * W0 + C1) > tau_s
        w = ca.if_else(capped_at_v0, ca.fmax(tau_s - k * C1, 0) / (k * a), W0)
        h = _log_segment(a * g, C1 * g, 0, w) + _log_segment(a, C1 + tau_s * cot, w, W0)
    return mass / base_area * h


# -- compiled functions ---------------------------------------------------------------------

def _function(kind: str, friction: str) -> ca.Function:
    """Cached ``casadi.Function`` ``(beta, V, mp) -> (y, dy/dbeta, d2y/dbeta2)``.

    ``kind = "f"``: ``y = f(beta, V)`` [Pa]; ``kind = "h"``: ``y = H S / m`` [m^3/kg] with
    ``V`` the impact speed.
    """
    key = (kind, friction)
    F = _FUNCS.get(key)
    if F is None:
        beta, V = ca.SX.sym("beta"), ca.SX.sym("V")
        mp = ca.SX.sym("mp", 5)
        y = resistance_expr(beta, V, mp, friction) if kind == "f" else \
            depth_expr(beta, V, 1.0, 1.0, mp, friction)
        dy = ca.jacobian(y, beta)
        d2y = ca.jacobian(dy, beta)
        F = ca.Function(f"optimum_{kind}_{friction}", [beta, V, mp], [y, dy, d2y],
                        ["beta", "V", "mp"], ["y", "dy", "d2y"])
        _FUNCS[key] = F
    return F


def _evaluate(kind: str, friction: str, beta, V, mp, order: int = 0):
    """Evaluate the compiled function on broadcast numpy inputs; floats for scalar inputs."""
    b, v = np.broadcast_arrays(np.asarray(beta, dtype=float), np.asarray(V, dtype=float))
    shape = b.shape
    out = _function(kind, friction)(b.reshape(1, -1), v.reshape(1, -1), mp)
    res = [np.asarray(o, dtype=float).reshape(shape) for o in out[: order + 1]]
    if shape == ():
        res = [float(r) for r in res]
    return res[0] if order == 0 else tuple(res)


# -- validation -----------------------------------------------------------------------------

def _check_medium(medium) -> Medium:
    if not isinstance(medium, Medium):
        raise InputError(f"medium must be a models.medium.Medium, got {type(medium).__name__}")
    return medium


def _check_beta(beta):
    b = np.asarray(beta, dtype=float)
    bad = ~(np.isfinite(b) & (b > 0) & (b < math.pi / 2))
    if np.any(bad):
        v = float(np.ravel(b)[np.argmax(np.ravel(bad))])
        raise InputError(f"body.beta_deg = {math.degrees(v):g} is out of range; "
                         "allowed range (0, 90) deg (beta in (0, pi/2) rad)")
    return b


def _check_positive(name: str, value):
    x = np.asarray(value, dtype=float)
    if x.ndim == 0:
        return check_finite(name, float(x), 0.0, None, lo_open=True)
    for v in np.ravel(x):
        check_finite(name, v, 0.0, None, lo_open=True)
    return x


# -- numeric API ----------------------------------------------------------------------------

def resistance(beta, V, medium: Medium):
    """Axial resistance per unit base area ``f(beta, V)`` [Pa], theory section 3.

    ``f = sigma_n + sigma_tau cot(beta)``, ``sigma_n = A1 V^2 sin^2(beta) + C1``;
    mixed friction ``sigma_tau = min(k sigma_n, tau_s)``.

    Examples
    --------
    >>> import math
    >>> from limstab.models.medium import preset
    >>> f"{float(resistance(math.radians(10.0), 600.0, preset('clay'))):.4e}"  # Pa
    '3.0013e+07'

    Parameters
    ----------
    beta : float or array
        Inclination [rad] in (0, pi/2).
    V : float or array
        Speed [m/s] > 0 (broadcast with beta).
    medium : Medium

    Returns
    -------
    float or ndarray
        f [Pa].
    """
    medium = _check_medium(medium)
    _check_beta(beta)
    _check_positive("motion.velocity", V)
    return _evaluate("f", medium.friction, beta, V, medium.params())


def zero_speed_friction(medium: Medium) -> float:
    """``tau_floor = sigma_tau(sigma_n = C1)`` [Pa]: the friction stress as ``U.nu -> 0``.

    ``tau0`` (constant), ``k C1`` (Coulomb), ``min(k C1, tau_s)`` (mixed), ``C2`` (binomial),
    0 (none). It decides
    the degenerate cases of theory section 3 (module docstring).
    """
    medium = _check_medium(medium)
    return float(medium.tangential_stress(medium.C1))


def _check_finite_depth(medium: Medium) -> None:
    if medium.C1 == 0 and zero_speed_friction(medium) == 0:
        raise InputError(
            f"infinite depth: with C1 = 0 and {medium.friction!r} friction (tau0 = 0 for "
            "constant friction) the resistance vanishes like a V^2 as V -> 0, so "
            "int V dV / f diverges logarithmically and the body never stops in this model "
            "(no optimum angle for the depth criterion either); give medium.C1 > 0 or friction "
            "that does not vanish at zero speed")


def depth(beta, V0, mass, base_area, medium: Medium):
    """Depth of rectilinear penetration ``H`` [m] from impact speed ``V0`` to rest.

    ``H = (m/S) int_0^V0 V dV / f(beta, V)`` in closed form (:func:`depth_expr`), theory
    section 3. Piecewise for mixed friction (switch speed :func:`switch_speed`).

    Parameters
    ----------
    beta : float or array
        Inclination [rad] in (0, pi/2).
    V0 : float or array
        Impact speed [m/s] > 0.
    mass : float
        Body mass [kg] > 0.
    base_area : float
        Base area S [m^2] > 0.
    medium : Medium

    Raises
    ------
    InputError
        Bad input, or infinite depth (``C1 = 0`` and friction vanishing at zero speed).
    """
    medium = _check_medium(medium)
    _check_beta(beta)
    _check_positive("motion.velocity", V0)
    m = _check_positive("mass.mass", mass)
    S = _check_positive("body.base_area", base_area)
    _check_finite_depth(medium)
    return m / S * _evaluate("h", medium.friction, beta, V0, medium.params())


def switch_speed(beta, medium: Medium) -> float:
    """Speed [m/s] where the mixed model switches at inclination ``beta`` [rad].

    ``k (A1 V_sw^2 sin^2 beta + C1) = tau_s``, so ``V_sw^2 = (tau_s - k C1) / (k A1 sin^2 beta)``.
    Coulomb friction below ``V_sw``, the cap ``tau_s`` above. Returns 0 if ``k C1 >= tau_s`` (cap
    at every speed) and ``inf`` if the cap is never reached (not mixed, ``k A1`` at most
    :data:`~limstab.models.stress.KA_FLOOR`, or a switch beyond the load graphs'
    :data:`~limstab.models.stress.NEVER_SWITCHES`: the rule of :func:`switch_velocity`).
    """
    medium = _check_medium(medium)
    b = float(_check_beta(beta))
    if medium.friction != "mixed":
        return math.inf
    # the normal velocity of the switch, by the load graphs' own rule (a k A1 too small to
    # switch, 5e-324 say, is no switch: k A1 sin^2 beta underflowed to a division by zero)
    u_sw = float(switch_velocity(ca.DM(medium.params())))
    return math.inf if u_sw >= NEVER_SWITCHES else u_sw / math.sin(b)


# -- optimum angles -------------------------------------------------------------------------

def _no_slender_optimum(criterion: str, medium: Medium) -> InputError:
    what = ("f(beta, V) decreases toward its infimum C1 (not attained)" if criterion == "drag"
            else "H grows toward its supremum m V0^2 / (2 S C1) (not attained)")
    return InputError(
        f"there is no optimum angle ({criterion} criterion) for this medium: with "
        f"{medium.friction!r} friction and C1 = {medium.C1:g} Pa the friction stress vanishes "
        f"at zero normal speed, so {what} as beta -> 0 (an infinitely slender body); "
        "give body.beta_deg (or fix beta by a prescribed length and base area)")


def _flat_nose(criterion: str, speed: float) -> InputError:
    return InputError(
        f"there is no optimum angle ({criterion} criterion) in (0, {math.degrees(BETA_MAX):g}] "
        f"deg at V = {speed:g} m/s: the {'resistance is least' if criterion == 'drag' else 'depth is greatest'} "
        "toward the flat-nose limit beta -> 90 deg, where the friction term vanishes "
        "(speed too low for the friction and strength of this medium); give body.beta_deg")


def _safeguarded_newton(g, a: float, b: float) -> float | None:
    """Root of ``g`` (returns ``(g, g')``) in ``[a, b]`` by Newton steps kept inside a shrinking
    sign-change bracket (bisection when a step leaves it). ``None`` if no sign change."""
    ga, gb = g(a)[0], g(b)[0]
    if ga == 0:
        return a
    if gb == 0:
        return b
    if ga * gb > 0:
        return None
    x = 0.5 * (a + b)
    for _ in range(200):
        gx, dgx = g(x)
        if gx == 0:
            return x
        if (gx < 0) == (ga < 0):
            a, ga = x, gx
        else:
            b = x
        xn = x - gx / dgx if dgx != 0 else math.nan
        if not (a < xn < b):
            xn = 0.5 * (a + b)
        if abs(xn - x) <= 4 * np.finfo(float).eps * abs(x) or b - a <= 4 * np.finfo(float).eps * b:
            return xn
        x = xn
    return x


def _minimize_branch(kind: str, friction: str, V: float, mp, sign: float, lo: float):
    """Minimize ``sign * y(beta)`` over ``[lo, BETA_MAX]`` for one smooth branch.

    A geometric scan brackets the global minimizer, Newton on ``dy/dbeta = 0`` (CasADi
    derivatives) refines it. Returns ``(beta, sign*y)``; ``beta = BETA_MAX`` at the flat-nose end.
    """
    grid = np.geomspace(lo, BETA_MAX, _N_SCAN)
    y = sign * _evaluate(kind, friction, grid, V, mp)
    i = int(np.argmin(y))
    if i == _N_SCAN - 1:
        return BETA_MAX, float(y[-1])
    a = grid[i - 1] if i > 0 else 0.5 * grid[0]
    b = grid[i + 1]

    def g(x):
        _, d1, d2 = _evaluate(kind, friction, x, V, mp, order=2)
        return sign * d1, sign * d2

    x = _safeguarded_newton(g, a, b)
    if x is None:  # numerically flat bracket: bounded Brent on the compiled function
        from scipy.optimize import minimize_scalar  # lazy: 0.6 s of import time

        res = minimize_scalar(lambda t: sign * _evaluate(kind, friction, t, V, mp),
                              bounds=(a, b), method="bounded",
                              options={"xatol": 1e-14 * b})
        x = float(res.x)
    return x, sign * _evaluate(kind, friction, x, V, mp)


def _drag_branches(medium: Medium):
    """Smooth branches ``(friction, mp)`` whose pointwise minimum is ``f`` (module docstring)."""
    mp = medium.params()
    if medium.friction != "mixed":
        return [(medium.friction, mp)]
    cap = mp.copy()
    cap[3] = mp[4]  # constant friction tau0 := tau_s
    return [("coulomb", mp), ("constant", cap)]


def drag_optimum_angle(V, medium: Medium) -> float:
    """Drag-optimum angle ``beta_D(V) = argmin_beta f(beta, V)`` [rad], theory section 3.

    Mixed friction: the better of the Coulomb and the capped (constant ``tau_s``) branch
    minima (``f`` is their pointwise minimum). Each branch: geometric scan of
    ``[lo, BETA_MAX]``, where ``lo = atan(tau_floor / (f(BETA_MAX) - C1)) / 2`` is an analytic
    lower bound (``f >= C1 + tau_floor cot beta``), then Newton on ``df/dbeta`` with CasADi
    derivatives. Constant friction: the result solves ``2 A1 V^2 sin^3 b cos b = tau0``.

    Parameters
    ----------
    V : float
        Speed [m/s] > 0.
    medium : Medium

    Raises
    ------
    InputError
        No optimum angle: friction vanishing at zero speed (``tau_floor = 0``, detected
        analytically: f -> C1 as beta -> 0), or the minimum lies at the flat-nose end
        ``BETA_MAX``.
    """
    medium = _check_medium(medium)
    V = check_finite("motion.velocity", V, 0.0, None, lo_open=True)
    if zero_speed_friction(medium) == 0:
        raise _no_slender_optimum("drag", medium)
    best = None
    for friction, mp in _drag_branches(medium):
        floor = float(tangential_stress(mp[1], friction, mp[2], mp[3], mp[4]))
        f_top = _evaluate("f", friction, BETA_MAX, V, mp)
        lo = 0.5 * math.atan(floor / (f_top - mp[1]))
        cand = _minimize_branch("f", friction, V, mp, 1.0, lo)
        if best is None or cand[1] < best[1]:
            best = cand
    if best[0] >= BETA_MAX:
        raise _flat_nose("drag", V)
    return float(best[0])


def depth_optimum_angle(V0, medium: Medium) -> float:
    """Depth-optimum angle ``beta_H(V0) = argmax_beta H`` [rad], theory section 3.

    Independent of mass and base area (``H`` is proportional to ``m/S``). Geometric scan of
    ``[lo, BETA_MAX]`` with the analytic lower bound ``lo`` from
    ``H S/m <= V0^2 / (2 (C1 + tau_floor cot beta))``, then Newton on ``dH/dbeta`` (CasADi
    derivatives of the closed form; ``H`` is C^1 in beta also for mixed friction).

    Parameters
    ----------
    V0 : float
        Impact speed [m/s] > 0.
    medium : Medium

    Raises
    ------
    InputError
        Infinite depth; no optimum angle (``tau_floor = 0``: H grows as beta -> 0); or the
        maximum lies at the flat-nose end ``BETA_MAX``.
    """
    medium = _check_medium(medium)
    V0 = check_finite("motion.velocity", V0, 0.0, None, lo_open=True)
    _check_finite_depth(medium)
    floor = zero_speed_friction(medium)
    if floor == 0:
        raise _no_slender_optimum("depth", medium)
    mp = medium.params()
    h_top = _evaluate("h", medium.friction, BETA_MAX, V0, mp)
    lo = 0.5 * math.atan(floor / (V0**2 / (2 * h_top) - medium.C1))
    beta, _ = _minimize_branch("h", medium.friction, V0, mp, -1.0, lo)
    if beta >= BETA_MAX:
        raise _flat_nose("depth", V0)
    return float(beta)


def least_drag(V, base_area, medium: Medium) -> float:
    """Least drag ``D* = f(beta_D, V) S`` [N] of a body of base area S [m^2] at speed V [m/s].

    Reached by every optimum body (all loaded surface at inclination ``beta_D``), theory
    section 3.
    """
    S = check_finite("body.base_area", base_area, 0.0, None, lo_open=True)
    beta = drag_optimum_angle(V, medium)
    return float(resistance(beta, V, medium)) * S


def optimum_angle(criterion: str, V, medium: Medium) -> float:
    """Optimum angle [rad] by ``criterion``: ``"drag"`` -> :func:`drag_optimum_angle` at speed V,
    ``"depth"`` -> :func:`depth_optimum_angle` at impact speed V [m/s]."""
    if criterion == "drag":
        return drag_optimum_angle(V, medium)
    if criterion == "depth":
        return depth_optimum_angle(V, medium)
    raise InputError(f"body.criterion = {criterion!r} is unknown; allowed: "
                     + ", ".join(repr(c) for c in CRITERIA))
