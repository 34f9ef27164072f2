"""The simulation page: the simulated motions of the bodies after the same perturbation, in a
table and on linear and log scales (down to :data:`ALPHA_FLOOR`), and their paths.
"""

from __future__ import annotations

import math

import numpy as np

from .. import layout as lay
from ..layout import Column
from ..numbers import num
from ..rows import SIMULATED, label
from .common import BAD, NOT_COMPUTED, alpha_linear, path_plot

ALPHA_FLOOR = 1e-3
"""The log plots of ``|alpha|`` stop at this fraction of the initial perturbation alpha0: below it
the perturbation has decayed (by 60 dB) and what remains is the integrator's tolerance."""


def _envelope(s, a):
    """The upper envelope of an oscillating |alpha|: the least function above it that rises
    and then falls (the running peak from the start where it grows, from the end where it
    decays); ``s`` (the path) is not needed by this definition but kept for the callers."""
    return np.minimum(np.maximum.accumulate(a), np.maximum.accumulate(a[::-1])[::-1])


def simulation_page(doc):
    res = doc.res
    c = res.case
    a0 = math.degrees(c.simulation.alpha0)
    fig = doc.page("simulation")
    y = lay.TOP
    y -= lay.paragraph(fig, y, f"The Cauchy problem from the rectilinear motion at "
                       f"{c.velocity:g} m/s with an initial angle of attack \u03b1\u2080 = "
                       f"{a0:g}\u00b0, integrated to rest (LSODA); each body is judged over "
                       "the path where its speed is above v_min.") + 0.004
    cols = [Column("body", 0.18, "left"), Column("verdict", 0.08, "left"),
            Column("depth\n[m]", 0.08), Column("H rectilinear\n[m]", 0.11),
            Column("max |\u03b1|\n[deg]", 0.085), Column("growth", 0.08),
            Column("decay", 0.085), Column("judged path\n[m]", 0.11),
            Column("final V\n[m/s]", 0.08)]
    rows = []
    for name, t in res.trajectories.items():
        H = res.rows.get(name, {}).get("depth")
        rows.append([label(name), t.verdict, f"{t.final_depth:.4g}", num(H, ".4g", "none"),
                     f"{math.degrees(t.max_alpha):.3g}", f"{t.growth:.3g}", f"{t.decay:.3g}",
                     f"{t.judged_path:.4g}", f"{t.final_speed:.3g}"])
    for name, why in res.failures.items():
        if name.startswith("simulation: "):
            rows.append((label(name[12:]), f"not simulated: {why}"))
    for name, r in res.rows.items():
        if name in SIMULATED and r.get("error") \
                and name not in res.trajectories and f"simulation: {name}" not in res.failures:
            rows.append((label(name), f"not simulated: the row is {NOT_COMPUTED}"))
    y -= lay.table(fig, y, cols, rows, notes=[
        "growth: the largest |\u03b1| after the first body length over its value there; decay: "
        "the same over the last fifth of the judged path (stable: below 0.5)."]) + 0.008
    if not res.trajectories:
        fig.text(0.5, 0.5, f"no simulation: {NOT_COMPUTED}", ha="center", fontsize=12,
                 color=BAD)
        return fig
    h = (y - 0.08) / 2
    a1 = fig.add_axes([lay.LEFT + 0.06, y - h + 0.03, 0.37, h - 0.06])
    a2 = fig.add_axes([lay.LEFT + 0.53, y - h + 0.03, 0.33, h - 0.06])
    alpha_linear(a1, res)
    _alpha_log(a2, res, c.simulation.alpha0)
    y -= h + 0.012
    y -= lay.caption(fig, y, "Figure 10.",
                     "Left: |\u03b1| on a linear scale over the whole path: the stable bodies "
                     "lose the perturbation within a few body lengths, an unstable one grows "
                     "to a large angle (tumbling). Right: the first part of the path, until the "
                     "stable bodies have lost the perturbation, on a log scale: the upper "
                     "envelope of the oscillation thick, the raw |\u03b1| "
                     "thin, the linear prediction |\u03b1\u2080| exp(Re \u03bb s/L) of the "
                     f"dominant eigenvalue dashed, down to a floor at {ALPHA_FLOOR:g} \u03b1\u2080 (grey band): a "
                     "straight envelope is an exponential decay or growth, its slope the "
                     "damping rate; below the floor is the integrator's tolerance, not "
                     "physics.") + 0.004
    a3 = fig.add_axes([lay.LEFT + 0.06, 0.14, 0.80, y - 0.175])
    path_plot(a3, res)
    lay.caption(fig, 0.10, "Figure 11.",
                "The path of the centre of mass in the plane of the initial velocity (depth "
                "down, 1:1 not enforced). The short bars are the rectilinear depths H: a "
                "stable body ends near its H, an unstable one turns and stops short.")
    return fig


def _alpha_log(ax, res, alpha0, size=7.5):
    a0 = abs(math.degrees(alpha0)) or 1.0
    floor = ALPHA_FLOOR * a0
    s_end = 0.0
    top = a0
    for k, (name, t) in enumerate(res.trajectories.items()):
        a = np.abs(np.degrees(t.alpha))
        env = _envelope(t.path, a)
        top = max(top, float(a.max()))
        below = np.nonzero(env < floor)[0]
        if len(below):  # where the perturbation has died out
            s_end = max(s_end, float(t.path[below[0]]))
        ax.semilogy(t.path, np.maximum(a, floor), lw=0.5, color=f"C{k}", alpha=0.6)
        ax.semilogy(t.path, np.maximum(env, floor), lw=1.5, color=f"C{k}", label=label(name))
        lam = (res.rows.get(name) or {}).get("dominant_eigenvalue")
        if lam is not None:  # the linear prediction: |alpha0| exp(Re(lambda) s / L)
            s = t.path
            pred = a0 * np.exp(lam[0] * s / float(res.case.spec.length))
            ax.semilogy(s, np.maximum(pred, floor), lw=1.0, ls="--", color=f"C{k}")
    if any((res.rows.get(n) or {}).get("dominant_eigenvalue") for n in res.trajectories):
        ax.plot([], [], ls="--", color="0.3", lw=1.0, label="linear theory")
    L = float(res.case.spec.length)
    s_all = max(float(t.path[-1]) for t in res.trajectories.values())
    ax.set_xlim(0, min(s_all, max(1.5 * s_end, 8 * L)) if s_end else s_all)
    ax.set_ylim(floor * 0.5, top * 2.5)
    ax.axhspan(floor * 0.5, floor, color="0.85", lw=0)
    ax.axhline(a0, color="0.4", lw=0.6, ls=":")
    ax.text(ax.get_xlim()[1], a0, "\u03b1\u2080 ", fontsize=size - 0.5, ha="right",
            va="bottom", color="0.3")
    ax.set_xlabel("path s [m]")
    ax.set_ylabel("|\u03b1| [deg], log scale")
    ax.legend(fontsize=size - 0.5, frameon=False, loc="upper right")
    lay.style_axes(ax, size)
