"""The comparison bodies of ``limstab design`` (same m, L and S, nose at the same angle beta).

* **Cone with a skirt** (:class:`models.bodies.SkirtCone`), one free parameter, the skirt
  start ``x_s``, chosen by the same NLP machinery as the fins (IPOPT through CasADi, exact
  derivatives of the CasADi linear analysis, :func:`design.nlp.margin_expression`):

  - ``least_drag``: minimize the drag at alpha = 0 subject to ``Delta(x_s) >= target`` (the
    finned body's Delta: what does the same margin cost in drag?);
  - ``best_margin``: maximize ``Delta(x_s)``.

  Both over ``x_s in [X_S_MIN, X_S_MAX] L``: a skirt starting before 2 % of L is a cone of
  the larger angle, one starting after 98 % of L a base flange (the drag grows without bound
  as ``x_s -> L``). Delta is not monotone in ``x_s``: it rises with ``x_s`` (the skirt
  steepens and its lift moves aft) to an interior maximum near the base (x_s = 0.963 L in the
  default case) and falls after it, so the least-drag skirt is started from the best one,
  where the margin constraint holds.
* **Ribbed body** (the fin-less optimum body): ``x_f = 0``, the ridges start at the vertex,
  ``gamma`` set by the base area (one root, the area grows with gamma; bisection on the closed
  form); it exists for ``S <= S_pyramid = N (L tan beta)^2 tan(pi/N)``, and at equality it is
  the regular N-sided pyramid. Reported for each fin count where it exists; it is a body of
  its own, so its gamma is not held to the fins' ``gamma_max``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np
from limstab.models.bodies import FinnedBody, SkirtCone
from limstab.models.bodies.base import Constraint
from limstab.models.bodies.cone import cone_base_area
from limstab.models.bodies.finned import finned_base_area
from limstab.models.bodies.finned import pyramid_base_area as pyramid_area
from limstab.models.depth import drag_expression
from limstab.models.errors import InputError
from limstab.models.medium import Medium

from .nlp import (
    IPOPT_OPTIONS,
    BodyDesign,
    DesignError,
    Objective,
    SolverError,
    margin_expression,
    recall,
    remember,
)

__all__ = ["SkirtDesign", "MarginUnreachable", "solve_skirt", "skirt_objective", "ribbed_body",
           "pyramid_area", "X_S_MIN", "X_S_MAX"]

X_S_MIN, X_S_MAX = 0.02, 0.98
"""Bounds of the skirt start, in units of L (module docstring)."""
SKIRT_OBJECTIVES = ("least_drag", "best_margin")


class MarginUnreachable(DesignError):
    """No cone with a skirt of this m, L, S reaches the target Delta (the message names the
    largest it can reach). A comparison outcome, unlike an IPOPT failure (a SolverError)."""


@dataclass(frozen=True)
class SkirtDesign(BodyDesign):
    """The skirt NLP's solution (:class:`~limstab.design.nlp.BodyDesign`): the ``body`` (a
    :class:`SkirtCone`), the objective value (drag [N] or Delta), Delta at the NLP's
    quadrature, IPOPT's status and iterations, the ``active`` bounds."""


_SOLVERS: dict = {}
SKIRT_HESSIANS = ({"ipopt.max_iter": 60},
                  {"expand": True, "ipopt.hessian_approximation": "exact"})
"""The skirt NLP's IPOPT options, tried in turn: the fin NLP's (:data:`design.nlp.
IPOPT_OPTIONS`: the MX graph, L-BFGS; measured on the default case, both skirts in about a
third of the time of the exact Hessian, docs: performance; 8-18 iterations), then the exact
Hessian on the expanded graph where L-BFGS does not converge in 60 iterations (measured: the
best-margin skirt of a base area just above the cone's, where Delta is flat in x_s and its
maximum on the bound x_s = 0.98 L: tests/integration/test_comparison.py)."""


def _skirt_margin(body, mass, medium, V):
    """Delta of the homogeneous (symbolic) skirt cone at the NLP's quadrature."""
    return margin_expression(body, medium.friction, body.parameter_vector(), medium.params(),
                             mass, V)


def skirt_objective(name: str, body, mass, medium: Medium, V: float, target=None) -> Objective:
    """The comparison's objective ``name`` (:data:`SKIRT_OBJECTIVES`) of a skirt cone whose
    fields may be decision variables, of ``mass`` [kg] at ``V`` [m/s]: ``least_drag``
    minimizes the drag over ``A1 V^2 S`` subject to ``Delta - target >= 0`` (the row
    ``margin_target``); ``best_margin`` maximizes Delta. The skirt NLP below and a script on
    :class:`limstab.Opti` use the same function.

    Example
    -------
    >>> import math
    >>> import limstab as ls
    >>> from limstab.design.comparison import skirt_objective
    >>> clay = ls.preset("clay")
    >>> opti = ls.Opti()
    >>> body = ls.SkirtCone(1.0, math.radians(1.69), opti.variable(0.9), 0.005)
    >>> [r.name for r in skirt_objective("least_drag", body, 9.0, clay, 600.0, 0.05).rows]
    ['margin_target']
    """
    if name not in SKIRT_OBJECTIVES:
        raise InputError(f"skirt objective = {name!r}: allowed {', '.join(SKIRT_OBJECTIVES)}")
    if name == "least_drag" and target is None:
        raise InputError("skirt objective = 'least_drag' needs the target Delta (target)")
    delta = _skirt_margin(body, mass, medium, V)
    if name == "best_margin":
        return Objective(ca.MX(0, 1), -delta, ())
    drag0 = body.base_area_ * float(medium.A1) * V**2  # a scale [N]: A1 V^2 S
    return Objective(ca.MX(0, 1), drag_expression(body, medium, V) / drag0,
                     (Constraint("margin_target", delta - target, 0.0, ca.inf,
                                 "Delta >= the designed body's"),))


def _skirt_solver(objective: str, beta: float, medium: Medium, V: float, attempt: int = 0):
    key = (objective, beta, medium, V, attempt)
    hit = recall(_SOLVERS, key)
    if hit is not None:
        return hit
    par = ca.MX.sym("par", 4)  # m [kg], L [m], S [m^2], target Delta
    m, L, S, target = par[0], par[1], par[2], par[3]
    xs = ca.MX.sym("x_s")
    body = SkirtCone(L, beta, xs, S)
    obj = skirt_objective(objective, body, m, medium, V, target)
    g = ca.vertcat(*[r.expr for r in obj.rows]) if obj.rows else ca.MX.zeros(0, 1)
    nlp = {"x": xs, "p": par, "f": obj.minimize, "g": g}
    solver = ca.nlpsol(f"skirt_{objective}", "ipopt", nlp,
                       {**IPOPT_OPTIONS, **SKIRT_HESSIANS[attempt]})
    evals = ca.Function("skirt_eval", [xs, par], [_skirt_margin(body, m, medium, V),
                                                   drag_expression(body, medium, V)])
    return remember(_SOLVERS, key, (solver, evals))


def solve_skirt(objective: str, beta: float, medium: Medium, V: float, mass: float,
                length: float, base_area: float, target: float | None = None,
                best: SkirtDesign | None = None) -> SkirtDesign:
    """The cone with a skirt of mass [kg], length [m], base area [m^2] that minimizes the drag
    at ``V`` [m/s] with ``Delta >= target`` (``least_drag``) or maximizes Delta
    (``best_margin``); ``best``: the ``best_margin`` solution if already solved (the start of
    ``least_drag``). Raises :class:`MarginUnreachable` if ``target`` cannot be reached
    (naming the largest Delta a skirt can have), :class:`design.nlp.SolverError` if IPOPT
    fails."""
    if objective not in SKIRT_OBJECTIVES:
        raise ValueError(f"skirt objective {objective!r}: allowed {SKIRT_OBJECTIVES}")
    lo, hi = X_S_MIN * length, X_S_MAX * length
    par = [mass, length, base_area, 0.0 if target is None else float(target)]
    if objective == "least_drag":
        if target is None:
            raise ValueError("least_drag needs a target Delta")
        best = best or solve_skirt("best_margin", beta, medium, V, mass, length, base_area)
        if best.margin < target:
            raise MarginUnreachable(f"no cone with a skirt of this m, L, S reaches Delta = "
                              f"{target:+.5f}: the largest is {best.margin:+.5f} (x_s = "
                              f"{best.body.skirt_start:.4g} m)")
        x0 = best.body.skirt_start  # feasible; Delta falls towards smaller x_s, and so does drag
        bounds = {"lbg": 0.0, "ubg": ca.inf}
    else:
        x0 = 0.5 * (lo + hi)
        bounds = {}
    for attempt in range(len(SKIRT_HESSIANS)):
        solver, evals = _skirt_solver(objective, beta, medium, V, attempt)
        sol = solver(x0=x0, p=par, lbx=lo, ubx=hi, **bounds)
        st = solver.stats()
        if st["return_status"] in ("Solve_Succeeded", "Solved_To_Acceptable_Level"):
            break
    else:
        raise SolverError(f"design: IPOPT failed for the cone with a skirt ({objective}): "
                          f"{st['return_status']}; the skirt is a comparison row, the design "
                          "stands without it")
    x = float(sol["x"])
    delta, drag = (float(v) for v in evals(x, par))
    tol = 1e-7 * length
    active = tuple(n for n, v in (("skirt_start_min", abs(x - lo) < tol),
                                  ("skirt_start_max", abs(x - hi) < tol),
                                  ("margin_target", objective == "least_drag"
                                   and abs(delta - target) < 1e-7)) if v)
    value = drag if objective == "least_drag" else delta
    return SkirtDesign(body=SkirtCone(length, beta, x, base_area), objective=objective,
                       objective_value=value, margin=delta, status=st["return_status"],
                       iterations=int(st["iter_count"]), active=active)


def ribbed_body(N: int, beta: float, length: float, base_area: float) -> FinnedBody | None:
    """The ribbed optimum body (``x_f = 0``) with N ribs of base area [m^2]; None if none
    exists (``S`` outside ``(pi (L tan beta)^2, pyramid_area]``)."""
    s_pyr = pyramid_area(N, beta, length)
    s_oc = float(cone_base_area(beta, length))
    if not s_oc < base_area <= s_pyr * (1 + 1e-12):
        return None
    a, b = 1e-9, math.pi / N
    for _ in range(80):  # the area grows with gamma at x_f = 0
        mid = 0.5 * (a + b)
        a, b = (mid, b) if finned_base_area(N, beta, length, 0.0, mid) < base_area else (a, mid)
    return FinnedBody(length, beta, N, 0.0, float(np.clip(0.5 * (a + b), 1e-9, math.pi / N)))
