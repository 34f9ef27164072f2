"""Benchmarks of the design job (issue 4): ``python tests/benchmarks/run.py design``.

Prints, in one run (default design case, 2-core machine):

(a) the fin NLP per fin count: graph build (expanded SX, once per process and structure)
    and solve time (all starts), against the same NLP solved on the MX graph in CasADi's
    virtual machine (no expansion); targets: a solve under 1 s after the first build;
(b) the (m, S) map at 50 x 50 points (first call with its builds, then a warm call),
    against the plain route of the same numbers: one linear analysis per curve point in a
    Python loop (timed on a sample and scaled to the map's evaluation count); target 60 s;
(c) the whole default ``limstab design`` (a subprocess, compiled-code cache warm); target
    60 s.
"""

from __future__ import annotations

import math
import subprocess
import sys
import tempfile
import time

import numpy as np
from limstab.design import nlp
from limstab.design.case import load_design_case
from limstab.design.job import MAP_POINTS
from limstab.design.studies import margin_map
from limstab.models.bodies import FinnedBody
from limstab.models.stability import linear_stability


def main():
    case = load_design_case(None)
    sp, med, V, beta = case.spec, case.medium, case.velocity, case.beta
    print("(a) fin NLP, default case (objective margin)")
    print(f"{'N':>3s} {'build s':>8s} {'solve s':>8s} {'starts':>6s} {'iter':>5s} {'Delta':>9s}")
    for N in sp.fins:
        nlp._SOLVERS.clear()
        t0 = time.perf_counter()
        nlp.build_problem(N, beta, med, V, sp)
        tb = time.perf_counter() - t0
        r = nlp.solve_fins(N, beta, med, V, sp)
        print(f"{N:3d} {tb:8.2f} {r.solve_time:8.3f} {r.starts:6d} {r.iterations:5d} "
              f"{r.objective_value:+9.5f}")
    # the same NLP on the MX graph (virtual machine): patch the expand option for one build
    N = sp.fins[1] if len(sp.fins) > 1 else sp.fins[0]
    nlp._SOLVERS.clear()
    orig = nlp.ca.nlpsol

    def no_expand(name, plugin, problem, opts):
        return orig(name, plugin, problem, {**opts, "expand": False})

    nlp.ca.nlpsol = no_expand
    try:
        r_mx = nlp.solve_fins(N, beta, med, V, sp)
    finally:
        nlp.ca.nlpsol = orig
        nlp._SOLVERS.clear()
    r_sx = nlp.solve_fins(N, beta, med, V, sp)
    print(f"N = {N}: MX graph (VM) solve {r_mx.solve_time:.2f} s vs expanded "
          f"{r_sx.solve_time:.3f} s: {r_mx.solve_time / r_sx.solve_time:.0f}x; "
          f"same optimum to {abs(r_mx.objective_value - r_sx.objective_value):.1e}")

    print(f"\n(b) the (m, S) map, {MAP_POINTS} x {MAP_POINTS}, fins {sp.fins}")
    S_cone = math.pi * (sp.length * math.tan(beta)) ** 2
    s_top = max(nlp.area_range(N, beta, sp)[1] for N in sp.fins)
    areas = np.linspace(0.8 * S_cone, min(2 * sp.base_area, s_top), MAP_POINTS)  # as the job
    masses = np.geomspace(sp.mass / 4, 4 * sp.mass, MAP_POINTS)
    t0 = time.perf_counter()
    mm = margin_map(beta, med, V, sp.length, masses, areas, fins=sp.fins, gamma_max=sp.gamma_max)
    t_first = time.perf_counter() - t0
    t0 = time.perf_counter()
    margin_map(beta, med, V, sp.length, masses, areas, fins=sp.fins, gamma_max=sp.gamma_max)
    t_warm = time.perf_counter() - t0
    # the plain route: one linear analysis per curve point (same rule, VM; it gives h and c,
    # so Delta at every mass), in a Python loop
    N = sp.fins[-1]
    gs = np.linspace(math.radians(60), sp.gamma_max, 20)
    xf = nlp.fin_vertex_on_curve(N, beta, sp.length, np.full(gs.size, sp.base_area), gs)
    pts = [(float(x), float(g)) for x, g in zip(xf, gs) if np.isfinite(x)]
    t0 = time.perf_counter()
    for x, g in pts:
        b = FinnedBody(sp.length, beta, N, x, g)
        mp = b.mass_properties(mass=1.0)
        linear_stability(b, med, mp, V, res=nlp.NLP_RESOLUTION)
    t_pt = (time.perf_counter() - t0) / len(pts)
    t_loop = t_pt * mm.evaluations
    print(f"first call (with builds) {t_first:.1f} s, warm {t_warm:.1f} s; "
          f"{mm.evaluations} curve points, Delta* > 0 at {100 * mm.positive_fraction:.0f} %")
    print(f"plain loop of linear analyses: {t_pt * 1e3:.1f} ms a point -> {t_loop:.0f} s for "
          f"the same points: {t_loop / t_warm:.1f}x the warm map, {t_loop / t_first:.1f}x "
          f"the first call")

    print("\n(c) the whole default `limstab design` (subprocess)")
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "limstab.design.cli", "design", "--quiet", "--report",
                        f"{d}/r.pdf"], check=True, capture_output=True)
        print(f"{time.perf_counter() - t0:.1f} s")


if __name__ == "__main__":
    main()
