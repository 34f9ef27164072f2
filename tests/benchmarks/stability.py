"""Benchmarks of the stability analysis and the Cauchy problem (issue 3).

Run with the load benchmarks by ``python tests/benchmarks/run.py`` (or alone:
``python tests/benchmarks/run.py stability``). Prints, in one run:

(d) the linear analysis of one body: building the CasADi graph of A (Jacobian of the path
    equations), one evaluation in the virtual machine, and one of the compiled linear system;
(e) a planar penetration to rest and a 6-DOF one, for a stable body (the default finned body)
    and for the expensive case (the unstable steel optimum cone in clay whose path turns):
    limstab's route (LSODA over the compiled patch-load right-hand side, Jacobian from CasADi)
    next to the same integration (LSODA, same tolerances) over a straightforward numpy
    right-hand side of the same LIM integral on a 20 000-triangle mesh
    (:func:`models.mesh_loads.mesh_loads_numpy`, LSODA's own Jacobian estimate), with the
    depth each reaches; and the whole ``limstab simulate`` process (compiled code cached).
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
from limstab.design.case import load_case
from limstab.models.bodies import Cone
from limstab.models.medium import preset
from limstab.models.mesh_loads import mesh_loads_numpy
from limstab.models.motion import linear_system
from limstab.models.optimum import drag_optimum_angle
from limstab.models.simulation import simulate
from limstab.models.stability import linear_stability
from scipy.integrate import solve_ivp

WALL_MAX = 120.0
"""s: the numpy route is stopped here (the element-wise contact indicator makes its right-hand
side discontinuous where the contact boundary sweeps over elements, and LSODA's steps shrink)."""
CONE_CASE = """
[medium]
preset = "clay"
[body]
kind = "cone"
length = 1.0
criterion = "drag"
[mass]
density = 7850.0
[motion]
velocity = 600.0
"""


class _TimeUp(Exception):
    pass


def numpy_planar(body, medium, mp, V0, alpha0, mesh, rtol=1e-8, atol=1e-9, v_stop=0.6,
                 dof=3, wall_max=WALL_MAX):
    """The same planar / spatial motion over a numpy mesh right-hand side (LSODA); stopped
    after ``wall_max`` seconds (then the depth is None and the time a lower bound)."""
    L = float(body.length)
    T = L / V0
    pars = medium.params()
    xc, m = mp.x_c, mp.mass
    I = mp.inertia
    Iinv = np.linalg.inv(I)
    if dof == 3:
        J = mp.J
        scale = np.array([L, L, 1.0, V0, V0, V0 / L])
        X0 = np.array([0, 0, 0, -V0 * math.cos(alpha0), -V0 * math.sin(alpha0), 0.0])

        def f(X):
            th, u, v, w = X[2], X[3], X[4], X[5]
            F, M = mesh_loads_numpy(mesh, [u, v, 0.0], [0.0, 0.0, w], xc, pars, medium.friction)
            c, s = math.cos(th), math.sin(th)
            return np.array([u * c - v * s, u * s + v * c, w, F[0] / m + w * v, F[1] / m - w * u,
                             M[2] / J])
        vel = slice(3, 5)
    else:
        scale = np.r_[np.full(3, L), np.ones(4), np.full(3, V0), np.full(3, V0 / L)]
        X0 = np.r_[np.zeros(3), 1.0, 0, 0, 0, -V0 * math.cos(alpha0), -V0 * math.sin(alpha0), 0,
                   0, 0, 0]

        def f(X):
            qw, qx, qy, qz = X[3:7]
            U, Om = X[7:10], X[10:13]
            F, M = mesh_loads_numpy(mesh, U, Om, xc, pars, medium.friction)
            Rm = np.array([[1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qw * qz), 2 * (qx * qz + qw * qy)],
                           [2 * (qx * qy + qw * qz), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qw * qx)],
                           [2 * (qx * qz - qw * qy), 2 * (qy * qz + qw * qx), 1 - 2 * (qx * qx + qy * qy)]])
            ox, oy, oz = Om
            dq = 0.5 * np.array([-qx * ox - qy * oy - qz * oz, qw * ox + qy * oz - qz * oy,
                                 qw * oy + qz * ox - qx * oz, qw * oz + qx * oy - qy * ox])
            dq += (1 - X[3:7] @ X[3:7]) * X[3:7]
            return np.r_[Rm @ U, dq, F / m - np.cross(Om, U), Iinv @ (M - np.cross(Om, I @ Om))]
        vel = slice(7, 10)
    n = [0]

    t0 = time.perf_counter()

    def rhs(t, Y):
        n[0] += 1
        if time.perf_counter() - t0 > wall_max:
            raise _TimeUp
        return f(Y * scale) * (T / scale)

    def stop(t, Y):
        return np.linalg.norm(Y[vel]) * V0 - v_stop
    stop.terminal, stop.direction = True, -1
    try:
        sol = solve_ivp(rhs, (0, 1e7), X0 / scale, method="LSODA", rtol=rtol, atol=atol,
                        events=stop)
    except _TimeUp:
        return None, n[0], time.perf_counter() - t0
    wall = time.perf_counter() - t0
    Y = sol.y[:, -1] * scale
    pos = Y[0:3] if dof == 6 else np.r_[Y[0:2], 0.0]
    v0 = np.array([-math.cos(alpha0), -math.sin(alpha0), 0.0])
    return float(pos @ v0), n[0], wall


def whole_process(text):
    with tempfile.TemporaryDirectory() as d:
        p = os.path.join(d, "case.toml")
        with open(p, "w") as fh:
            fh.write(text)
        exe = os.path.join(os.path.dirname(sys.executable), "limstab")
        subprocess.run([exe, "simulate", p, "--quiet"], capture_output=True, check=True)  # warm
        t0 = time.perf_counter()
        subprocess.run([exe, "simulate", p, "--quiet"], capture_output=True, check=True)
        return time.perf_counter() - t0


def loop_overhead(body, medium, mp, alpha0):
    """(e') the integration loop against its compiled evaluations: the planar penetration's
    wall time next to (rhs calls x one rhs evaluation + Jacobian calls x one Jacobian
    evaluation), each evaluation timed inside compiled code (a 200-fold map of the compiled
    Function, one Python call for 200 evaluations) at the initial state; the Functions the
    simulation uses (the Jacobian at -O1 once its background compile is cached)."""
    from limstab.models.loads import DEFAULT_RESOLUTION
    from limstab.models.motion import planar_rhs, rhs_jacobian
    from limstab.models.simulation import initial_state
    from limstab.models.util.jit import compile_key, compiled_by_key, compiled_upgraded

    res = DEFAULT_RESOLUTION
    f = compiled_by_key(compile_key("planar_rhs", body, medium.friction, res),
                        lambda: planar_rhs(body, medium.friction, res))
    fjac = compiled_upgraded(compile_key("planar_rhs_jac", body, medium.friction, res),
                             lambda: rhs_jacobian(planar_rhs(body, medium.friction, res)))
    X, _ = initial_state(3, float(body.length), 600.0, alpha0, 0.0)
    args = (body.params(), mp.x_c, medium.params(), mp.mass, mp.J)

    def in_c(fn, n=200):
        m = fn.map(n)
        XX = np.tile(X[:, None], (1, n))
        m(XX, *args)
        t0 = time.perf_counter()
        m(XX, *args)
        return (time.perf_counter() - t0) / n

    t_f, t_j = in_c(f), in_c(fjac, 20)
    walls = []
    for _ in range(5):
        tr = simulate(body, medium, mp, 600.0, alpha0)
        walls.append(tr.wall_time)
    wall = sorted(walls)[2]
    t_c = tr.n_rhs * t_f + tr.n_jac * t_j
    print(f"\n(e') the integration loop, unstable steel cone, 3 DOF: {tr.n_rhs} rhs calls x "
          f"{t_f * 1e6:.0f} us + {tr.n_jac} Jacobian calls x {t_j * 1e3:.2f} ms = {t_c:.3f} s in "
          f"compiled code; the run takes {wall:.3f} s (median of 5): {wall / t_c:.2f}x "
          "(target 1.5x)")


def main():
    clay = preset("clay")
    case = load_case(None)
    body, mp = case.body, case.mass_properties()
    print("\n(d) linear analysis of the default finned body (N = 4, clay, mixed friction)")
    t0 = time.perf_counter()
    linear_system(body, "mixed")
    t_graph = time.perf_counter() - t0
    t0 = time.perf_counter()
    linear_stability(body, clay, mp, 600.0, compile_=False)
    t_first = time.perf_counter() - t0
    n, t0 = 20, time.perf_counter()
    for _ in range(n):
        linear_stability(body, clay, mp, 600.0, compile_=False)
    t_vm = (time.perf_counter() - t0) / n
    t0 = time.perf_counter()
    linear_stability(body, clay, mp, 600.0, compile_=True)  # compile (or load) once
    t_comp = time.perf_counter() - t0
    linear_stability(body, clay, mp, 600.0, compile_=True)
    t0 = time.perf_counter()
    for _ in range(n):
        linear_stability(body, clay, mp, 600.0, compile_=True)
    t_c = (time.perf_counter() - t0) / n
    print(f"  build graph {t_graph:.2f} s, first call {t_first:.2f} s; per analysis: virtual "
          f"machine {t_vm * 1e3:.1f} ms, compiled {t_c * 1e3:.1f} ms (compile/load {t_comp:.1f} s,"
          " cached on disk)", flush=True)

    beta = drag_optimum_angle(600.0, clay)
    cone = Cone(1.0, beta)
    cmp = cone.mass_properties(density=7850.0)
    alpha0 = math.radians(0.5)
    print("\n(e) penetration to rest, V0 = 600 m/s, alpha0 = 0.5 deg, LSODA rtol 1e-8 atol 1e-9 "
          "(scaled state)")
    print(f"  {'case':34s} {'route':22s} {'evals':>7s} {'time s':>8s} {'depth m':>10s}")
    for name, b, m_ in (("stable: default finned body", body, mp),
                        ("unstable: steel optimum cone", cone, cmp)):
        mesh = b.mesh(8)
        k = 8
        while mesh.n_faces < 20000:
            k += 4
            mesh = b.mesh(k)
        ref = simulate(b, clay, m_, 600.0, alpha0, rtol=1e-11, atol=1e-12).final_depth
        for dof in (3, 6):
            tr = simulate(b, clay, m_, 600.0, alpha0, dof=dof)  # warm (compiled, cached)
            tr = simulate(b, clay, m_, 600.0, alpha0, dof=dof)
            print(f"  {name + f' ({dof} DOF)':34s} {'limstab (patches, C)':22s} {tr.n_rhs:7d} "
                  f"{tr.wall_time:8.2f} {tr.final_depth:10.4f}", flush=True)
            dn, nn, wn = numpy_planar(b, clay, m_, 600.0, alpha0, mesh, dof=dof)
            ds = f"{dn:10.4f}" if dn is not None else f"{'(stopped)':>10s}"
            ge = "" if dn is not None else ">"
            print(f"  {'':34s} {f'numpy mesh {mesh.n_faces}':22s} {nn:7d} {ge}{wn:7.2f} {ds}"
                  f"   ratio {ge}{wn / tr.wall_time:5.1f}x", flush=True)
        print(f"  {'':34s} {'reference (rtol 1e-11)':22s} {'':7s} {'':8s} {ref:10.4f}")
    loop_overhead(cone, clay, cmp, alpha0)
    t_def = whole_process(open(os.path.join(os.path.dirname(__file__), "..", "..", "design",
                                            "cases", "default.toml")).read())
    t_cone = whole_process(CONE_CASE)
    print(f"\n  whole `limstab simulate` process (compiled code cached): default finned "
          f"{t_def:.2f} s, unstable cone {t_cone:.2f} s")


if __name__ == "__main__":
    main()
