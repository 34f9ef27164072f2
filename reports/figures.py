"""Figures of results (matplotlib, no physics computed here).

Each function takes result objects (e.g. :class:`models.simulation.Trajectory`) and returns a
:class:`matplotlib.figure.Figure`, not registered with pyplot and with no backend chosen (a
script that imports this module can still show figures of its own); :func:`save_figure` writes it atomically (a temporary file in
the target directory, then a rename), so a failed or interrupted run leaves no half-written
file.
"""

from __future__ import annotations

import math
import os

import numpy as np
from limstab.models.files import atomic_output
from matplotlib.figure import Figure

FORMATS = (".png", ".pdf", ".svg")


def trajectory_figure(traj, title: str = "", depth_H: float | None = None,
                      linear=None):
    """Angle of attack [deg] and speed against the path [m], and the path of C in the plane
    of the initial velocity (depth down, lateral offset across; 1:1 axes).

    ``depth_H`` [m]: the rectilinear depth, drawn as a reference line; ``linear``: a
    :class:`models.stability.LinearStability`, whose dominant eigenvalue is drawn as the
    predicted envelope ``|alpha0| exp(Re(lambda) s / L)`` over the first part of the path.
    """
    fig = Figure(figsize=(11, 4.4), layout="constrained")
    a1, a2 = fig.subplots(1, 2)
    s = traj.path
    a_deg = np.abs(np.degrees(traj.alpha))
    a1.semilogy(s, np.maximum(a_deg, 1e-12), color="C0", lw=1.2, label="|alpha| (simulated)")
    a1.set_ylim(max(1e-6, 0.3 * np.min(a_deg[a_deg > 0], initial=1.0)), 3 * max(np.max(a_deg), 1e-6))
    if linear is not None and len(s) > 1:
        L = linear.length
        lam = linear.eigenvalues[0].real
        a0 = abs(traj.alpha[0])
        env_s = s[s <= min(s[-1], 10 * L / max(abs(lam), 1e-3))]
        env = a0 * np.exp(lam * env_s / L)
        keep = env < max(1.5 * np.max(np.abs(traj.alpha)), a0)
        a1.plot(env_s[keep], np.degrees(env[keep]), "--", color="C3", lw=1,
                label=f"linear envelope, Re(lambda) = {lam:+.3g} per L")
    a1.set_xlabel("path s [m]")
    a1.set_ylabel("angle of attack |alpha| [deg] (log scale)")
    ax = a1.twinx()
    ax.plot(s, traj.speed, color="0.45", lw=0.9, label="speed")
    ax.set_ylabel("speed V [m/s]", color="0.45")
    h1, l1 = a1.get_legend_handles_labels()
    h2, l2 = ax.get_legend_handles_labels()
    a1.legend(h1 + h2, l1 + l2, loc="best", fontsize=8)
    a1.set_title(f"verdict: {traj.verdict} (max |alpha| = {math.degrees(traj.max_alpha):.3g} deg)",
                 fontsize=10)

    a2.plot(traj.lateral, traj.depth, color="C0", lw=1.4, label="path of C")
    a2.plot([0], [0], "o", color="k", ms=4)
    if depth_H is not None:
        a2.axhline(depth_H, color="C2", ls="--", lw=1, label=f"rectilinear depth H = {depth_H:.4g} m")
    a2.set_xlabel("lateral offset [m]")
    a2.set_ylabel("depth along the initial velocity [m]")
    a2.invert_yaxis()
    a2.set_aspect("equal", adjustable="datalim")
    a2.legend(loc="best", fontsize=8)
    a2.set_title(f"depth {traj.final_depth:.4g} m, lateral {traj.lateral[-1]:.3g} m", fontsize=10)
    if title:
        fig.suptitle(title, fontsize=11)
    return fig


def save_figure(fig, path: str) -> None:
    """Write ``fig`` to ``path`` (format from the extension: .png, .pdf or .svg) atomically."""
    ext = os.path.splitext(path)[1].lower()
    if ext not in FORMATS:
        raise ValueError(f"figure file {path!r}: the extension must be one of {FORMATS}")
    with atomic_output(path, ext) as tmp:
        fig.savefig(tmp, dpi=130, format=ext[1:])
