"""Benchmarks of the design job (issue 4): ``python tests/benchmarks/run.py design``.

Prints, in one run (default design case, 2-core machine):

(a) the fin NLP per fin count: build and solve time (all starts) of the compiled library
    (background-compiled, from the cache), of the MX graph in CasADi's virtual machine (a
    first run's), and of the earlier route (the expanded graph with the exact Hessian);
(b) the (m, S) map at 50 x 50 points (first call with its builds, then a warm call),
    against the plain route of the same numbers: one linear analysis per curve point in a
    Python loop (timed on a sample and scaled to the map's evaluation count); target 60 s;
(c) the whole default ``limstab design`` (a subprocess, compiled-code cache warm); target
    60 s.
"""

from __future__ import annotations

import math
import os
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
from limstab.models.util import jit


def main():
    case = load_design_case(None)
    sp, med, V, beta = case.spec, case.medium, case.velocity, case.beta
    print("(a) fin NLP, default case (objective margin): build and solve (all starts) by three "
          "routes:\n    the product's: the library compiled in the background (from the cache; "
          "run twice on a new cache);\n    its first run: the MX graph in the virtual machine, "
          "L-BFGS;\n    the earlier route: the expanded SX graph with IPOPT's exact Hessian")
    print(f"{'N':>3s} {'route':>22s} {'build s':>8s} {'solve s':>8s} {'iter':>5s} "
          f"{'Delta':>10s}")
    exact = {"expand": True, "ipopt.hessian_approximation": "exact"}
    for N in sp.fins:
        rows = {}
        for route in ("compiled", "virtual machine", "expanded, exact Hessian"):
            nlp._SOLVERS.clear()
            saved = dict(nlp.IPOPT_OPTIONS)
            env = os.environ.get(jit.BACKGROUND_ENV)
            if route != "compiled":
                os.environ[jit.BACKGROUND_ENV] = "0"  # no library: the graph's own solver
            if route.startswith("expanded"):
                nlp.IPOPT_OPTIONS.update(exact)
            try:
                t0 = time.perf_counter()
                prob = nlp.build_problem(N, beta, med, V, sp)
                tb = time.perf_counter() - t0
                r = nlp.solve_fins(N, beta, med, V, sp)
            finally:
                nlp.IPOPT_OPTIONS.clear()
                nlp.IPOPT_OPTIONS.update(saved)
                if env is None:
                    os.environ.pop(jit.BACKGROUND_ENV, None)
                else:
                    os.environ[jit.BACKGROUND_ENV] = env
            label = route
            if route == "compiled" and prob.solver.get_function("nlp_grad_f").class_name() \
                    != "External":
                label = "compiled (not yet)"
            rows[route] = (tb, r.solve_time)
            print(f"{N:3d} {label:>22s} {tb:8.2f} {r.solve_time:8.3f} {r.iterations:5d} "
                  f"{r.objective_value:+10.7f}")
        (bc, sc), (bv, sv), (be, se) = rows.values()
        print(f"    build + solve: compiled {bc + sc:.2f} s, virtual machine {bv + sv:.2f} s "
              f"({(bv + sv) / (bc + sc):.1f}x), expanded exact {be + se:.2f} s "
              f"({(be + se) / (bc + sc):.1f}x)")
    nlp._SOLVERS.clear()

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
