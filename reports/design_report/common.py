"""What several pages share: the words and colours of the verdicts, the critical mass and a
missing study in words, and the two plots of the simulated motions (the angle of attack on
a linear scale, the path) that the summary and the simulation page both draw.
"""

from __future__ import annotations

import numpy as np

from .. import layout as lay
from ..numbers import KEY_FORMATS, num
from ..rows import label

NOT_COMPUTED = "not computed"
GOOD, BAD, NEUTRAL = "#1b7837", "#b2182b", "0.35"


def critical_mass_text(b) -> str:
    if b.get("critical_mass") is not None:
        return num(b["critical_mass"], KEY_FORMATS["critical_mass"])
    if b.get("static_margin") is None:
        return NOT_COMPUTED
    if b["static_margin"] >= 0:
        return "none (h \u2265 0: no mass limit)"
    return "none (h < 0 and c \u2264 0: unstable at any mass)"


def study_reason(res, name) -> str:
    """Why a study (``name``; None: all of them) is missing, in parentheses."""
    if name is not None:
        why = res.failures.get(f"study: {name}")
        if why:
            return f"({why})"
        return "(the job did not run the studies)" if not res.studies else "(no reason given)"
    why = [f"{k[7:]}: {v}" for k, v in res.failures.items() if k.startswith("study: ")]
    return f"({'; '.join(why)})" if why else "(the job did not run the studies)"


def alpha_linear(ax, res, names=None, size=7.5, zoom=False):
    """|alpha| [deg] against the path, linear scale; ``zoom``: up to twice the path where the
    largest |alpha| is reached (at least 20 body lengths)."""
    s_max, s_end = 0.0, 0.0
    if not _simulated(ax, res, names):
        return
    for k, (name, t) in enumerate(res.trajectories.items()):
        if names and name not in names:
            continue
        a = np.abs(np.degrees(t.alpha))
        ax.plot(t.path, a, lw=1.0, color=f"C{k}", label=f"{label(name)}: {t.verdict}")
        s_max = max(s_max, float(t.path[int(np.argmax(a))]))
        s_end = max(s_end, float(t.path[-1]))
    ax.set_xlabel("path s [m]")
    ax.set_ylabel("angle of attack |\u03b1| [deg]")
    ax.set_ylim(bottom=0)
    L = float(res.case.spec.length)
    ax.set_xlim(0, min(s_end, max(2 * s_max, 20 * L)) if zoom else s_end)
    ax.legend(fontsize=size - 0.5, frameon=False)
    lay.style_axes(ax, size)


def _simulated(ax, res, names) -> bool:
    """Whether any of ``names`` was simulated; if not, the panel says so, with the reasons."""
    if any(not names or n in names for n in res.trajectories):
        return True
    ax.set_axis_off()
    why = "; ".join(f"{k[12:]}: {v}" for k, v in res.failures.items()
                    if k.startswith("simulation: ")) or "no body was simulated"
    ax.text(0.5, 0.5, f"simulation: {NOT_COMPUTED}\n({why})", ha="center", va="center",
            fontsize=8, color=BAD, wrap=True, transform=ax.transAxes)
    return False


def path_plot(ax, res, names=None, size=7.5):
    if not _simulated(ax, res, names):
        return
    for k, (name, t) in enumerate(res.trajectories.items()):
        if names and name not in names:
            continue
        ax.plot(t.lateral, t.depth, lw=1.1, color=f"C{k}",
                label=f"{label(name)}: {t.final_depth:.4g} m")
        r = res.rows.get(name, {})
        if r.get("depth") is not None:
            ax.plot([t.lateral[-1]], [r["depth"]], marker="_", ms=10, color=f"C{k}")
    ax.plot([0], [0], "o", color="k", ms=3)
    ax.plot([], [], marker="_", ms=10, ls="none", color="0.3", label="rectilinear depth H")
    ax.set_xlabel("lateral offset [m]")
    ax.set_ylabel("depth along the initial velocity [m]")
    ax.invert_yaxis()
    ax.legend(fontsize=size - 0.5, frameon=False, loc="lower left")
    lay.style_axes(ax, size)
