"""The main job, ``limstab design``: the NLP for each fin count, the comparison bodies, the
confirming simulations; a pure function of a :class:`design.case.DesignCase` returning a
:class:`DesignResult` (the report is written by :mod:`reports.design_report`).

Comparison bodies (same m, L and S, nose at the same optimum angle):

* the cone with a skirt of least drag that reaches the designed body's Delta (the fair
  comparison: what does the same margin cost in drag?). Its one free parameter is the skirt
  start ``x_s``; Delta rises monotonically with ``x_s`` at fixed S (the skirt steepens and its
  lift moves aft) and the drag with it, so the least-drag skirt is the root of
  ``Delta(x_s) = Delta_fin``, found by bisection on the CasADi linear analysis; and the skirt
  with the best Delta (largest ``x_s`` allowed, ``x_s -> L``: reported at ``x_s = 0.98 L``);
* the optimum cone of the same length and mass (its base area is the least an optimum body of
  this length can have; it is the body the fins are added to).

Drag comparisons use the drag-optimum nose (the case's ``criterion = "drag"``); with
``criterion = "depth"`` the noses are depth-optimum and the depth column is the fair one
(PHYSICS.md section 9, item 4): the result says which.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from models import optimum
from models.bodies import Cone, FinnedBody, SkirtCone
from models.medium import InputError

from .analysis import rectilinear_depth
from .nlp import DesignError, FinDesign, solve_fins
from .simulation import simulate
from .stability import worst_plane

__all__ = ["DesignResult", "run_design", "body_summary"]


@dataclass(frozen=True)
class DesignResult:
    """What ``limstab design`` found: ``best`` and ``per_fin_count`` (FinDesign, or an error
    string per fin count), ``rows`` (comparison table: name -> summary dict), the bodies, the
    simulated trajectories, and ``notes``."""

    case: object
    best: FinDesign
    per_fin_count: dict
    rows: dict
    bodies: dict = field(repr=False)
    trajectories: dict = field(repr=False)
    notes: tuple = ()


def body_summary(body, case) -> dict:
    """Drag [N] (alpha = 0, at the design speed), depth [m], h, Delta, m_cr [kg], density,
    x_c, span of a homogeneous body of the case's mass."""
    medium, V, m = case.medium, case.velocity, case.spec.mass
    mp = body.mass_properties(mass=m)
    lin = worst_plane(body, medium, mp, V)
    from models.loads import patch_loads, planar_state
    drag = float(patch_loads(body, medium, mp.x_c, *planar_state(V, 0.0))[0][0])
    try:
        if isinstance(body, SkirtCone):
            depth = rectilinear_depth(body, medium, m, V, mp.x_c)
        else:
            depth = optimum.depth(body.beta, V, m, body.base_area, medium)
    except InputError:
        depth = None
    out = {"kind": body.kind, "beta_deg": math.degrees(body.beta), "drag": drag, "depth": depth,
           "static_margin": lin.static_margin, "margin": lin.margin,
           "critical_mass": lin.critical_mass, "stable": bool(lin.stable),
           "base_area": body.base_area, "density": mp.density, "x_c": mp.x_c,
           "span": float(getattr(body, "span", body.length * math.tan(body.beta)))}
    if isinstance(body, FinnedBody):
        out.update({"fins": body.fins, "fin_vertex": body.fin_vertex,
                    "fin_gamma_deg": math.degrees(body.fin_gamma)})
    if isinstance(body, SkirtCone):
        out.update({"skirt_start": body.skirt_start,
                    "skirt_beta_deg": math.degrees(body.skirt_beta)})
    return out


def _skirt_margin(xs, case):
    sp = case.spec
    b = SkirtCone(sp.length, case.beta, xs, sp.base_area)
    return worst_plane(b, case.medium, b.mass_properties(mass=sp.mass), case.velocity).margin


def least_drag_skirt(case, target: float):
    """The skirt cone (same m, L, S) whose Delta equals ``target``: bisection on ``x_s`` to
    1e-6 L (Delta(x_s) increasing); None if even ``x_s = 0.98 L`` stays below."""
    L = case.spec.length
    lo, hi = 0.02 * L, 0.98 * L
    if _skirt_margin(hi, case) < target:
        return None
    if _skirt_margin(lo, case) >= target:
        return SkirtCone(L, case.beta, lo, case.spec.base_area)
    while hi - lo > 1e-6 * L:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if _skirt_margin(mid, case) < target else (lo, mid)
    return SkirtCone(L, case.beta, hi, case.spec.base_area)


def run_design(case, progress=None) -> DesignResult:
    """Solve the design case (module docstring). ``progress(msg)`` is called as it goes."""
    say = progress or (lambda msg: None)
    spec, medium, V = case.spec, case.medium, case.velocity
    S_oc = math.pi * (spec.length * math.tan(case.beta)) ** 2
    if not spec.base_area > S_oc:
        raise DesignError(
            f"design.base_area = {spec.base_area:.6g} m^2 is below the least base area of an "
            f"optimum body of length {spec.length:g} m at beta = {math.degrees(case.beta):.4g} "
            f"deg, the optimum cone's pi (L tan beta)^2 = {S_oc:.6g} m^2: allowed "
            f"({S_oc:.6g}, ...) m^2 (the largest depends on the fin count)")
    per = {}
    for N in spec.fins:
        say(f"NLP: {N} fins ...")
        try:
            per[N] = solve_fins(N, case.beta, medium, V, spec)
            r = per[N]
            say(f"  {N} fins: x_f = {r.body.fin_vertex:.4f} m, gamma = "
                f"{math.degrees(r.body.fin_gamma):.3f} deg, Delta = {r.margin:+.4f} "
                f"({r.status}, {r.iterations} iterations, {r.solve_time:.1f} s)")
        except InputError as e:  # DesignError, or a geometry the fin count cannot have
            per[N] = str(e)
            say(f"  {N} fins: {e}")
    solved = [r for r in per.values() if isinstance(r, FinDesign)]
    if not solved:
        raise DesignError("design: no fin count gives a solution: "
                          + "; ".join(f"{n} fins: {m}" for n, m in per.items()))
    if spec.objective == "min_span":
        best = min(solved, key=lambda r: r.body.span)
    else:
        best = max(solved, key=lambda r: r.objective_value)
    say("comparison bodies ...")
    bodies = {"finned": best.body, "cone": Cone(spec.length, case.beta)}
    notes = []
    sk = least_drag_skirt(case, best.margin)
    if sk is not None:
        bodies["skirt (same Delta)"] = sk
    else:
        notes.append("no cone with a skirt of this m, L, S reaches the designed Delta")
    bodies["skirt (best Delta)"] = SkirtCone(spec.length, case.beta, 0.98 * spec.length,
                                             spec.base_area)
    rows = {name: body_summary(b, case) for name, b in bodies.items()}
    if case.criterion == "depth":
        notes.append("noses at the depth-optimum angle: compare the depth column")
    else:
        notes.append("noses at the drag-optimum angle: compare the drag column (a skirt with "
                     "a drag-optimum nose can go slightly deeper, PHYSICS.md section 9)")
    say("simulations ...")
    trajs = {}
    for name in ("finned", "cone", "skirt (same Delta)"):
        if name in bodies:
            b = bodies[name]
            sim = case.simulation
            trajs[name] = simulate(b, medium, b.mass_properties(mass=spec.mass), V,
                                   sim.alpha0, sim.omega0, dof=sim.dof,
                                   chi=sim.roll if sim.dof == 6 else 0.0, v_stop=sim.v_stop,
                                   v_min=sim.v_min, depth_H=rows[name]["depth"])
            say(f"  {name}: {trajs[name].verdict}, depth {trajs[name].final_depth:.4g} m")
    return DesignResult(case=case, best=best, per_fin_count=per, rows=rows, bodies=bodies,
                        trajectories=trajs, notes=tuple(notes))


def _sensitivities(best: FinDesign) -> dict:
    """dDelta*/d(m [kg], L [m], S [m^2]) (margin objectives) or dspan*/d(...) (min_span), at
    the optimum of the best fin count (:attr:`design.nlp.FinDesign.sensitivities`)."""
    q = "margin" if best.objective != "min_span" else "span"
    s = best.sensitivities
    return {f"d{q}_dmass": s["d_objective_d_mass"], f"d{q}_dlength": s["d_objective_d_length"],
            f"d{q}_dbase_area": s["d_objective_d_base_area"]}


def result_json(res: DesignResult, report: str | None) -> dict:
    """The JSON object of ``limstab design --json`` (SI units)."""
    best = res.rows["finned"]
    keys = ("fins", "fin_vertex", "fin_gamma_deg", "span", "margin", "static_margin",
            "critical_mass", "drag", "depth", "base_area", "density", "x_c")
    per = {}
    for N, r in res.per_fin_count.items():
        if isinstance(r, FinDesign):
            s = body_summary(r.body, res.case)
            per[str(N)] = {**{k: s[k] for k in keys}, "status": r.status,
                           "active_constraints": list(r.active), "iterations": r.iterations}
        else:
            per[str(N)] = {"error": r}
    sk = res.rows.get("skirt (same Delta)")
    skirt = None if sk is None else {k: sk[k] for k in ("skirt_start", "skirt_beta_deg",
                                                        "margin", "static_margin", "drag",
                                                        "depth")}
    sims = {name: t.summary() for name, t in res.trajectories.items()}
    return {"status": res.best.status, "objective": res.best.objective,
            "objective_value": res.best.objective_value,
            "active_constraints": list(res.best.active),
            "best": {k: best[k] for k in keys},
            "per_fin_count": per, "skirt": skirt,
            "comparison": res.rows,
            "simulations": {k: {kk: v[kk] for kk in ("verdict", "depth", "max_alpha_deg",
                                                     "final_speed")} for k, v in sims.items()},
            "sensitivities": _sensitivities(res.best),
            "notes": list(res.notes),
            "report": report}
