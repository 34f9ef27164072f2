"""Figures of the studies (:mod:`design.studies`); no physics computed here.

Each ``draw_*`` draws on a given matplotlib Axes (so the report can compose a page);
:func:`studies_figure` puts the three on one :class:`matplotlib.figure.Figure` (no pyplot
state, no backend chosen).
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import FuncFormatter, LogLocator

PLAIN = FuncFormatter(lambda v, _: f"{v:g}")  # 1, 2, 5, 10 on a log axis, not 10^0


def _plain_log_x(ax):
    ax.xaxis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
    ax.xaxis.set_major_formatter(PLAIN)
    ax.xaxis.set_minor_formatter(FuncFormatter(lambda v, _: ""))


def draw_mass_sweeps(ax, sweeps, design_mass=None):
    """Delta against mass [kg] (log axis) for each :class:`design.studies.MassSweep`, the
    critical masses as dashed verticals, the design mass as a dotted one."""
    for k, sw in enumerate(sweeps):
        ax.semilogx(sw.masses, sw.margins, color=f"C{k}", lw=1.4, label=f"{sw.name}")
        if sw.critical_mass is not None:
            ax.axvline(sw.critical_mass, color=f"C{k}", ls="--", lw=0.9,
                       label=f"m_cr = {sw.critical_mass:.3g} kg ({sw.name})")
    if design_mass is not None:
        ax.axvline(design_mass, color="k", ls=":", lw=0.9, label=f"design m = {design_mass:g} kg")
    ax.axhline(0.0, color="0.5", lw=0.8)
    _plain_log_x(ax)
    ax.set_xlabel("mass m [kg] (homogeneous, fixed shape)")
    ax.set_ylabel(r"$\Delta$")
    ax.set_title(r"$\Delta$ against mass: heavier is less stable (claim 2)", fontsize=9)
    ax.legend(fontsize=7)


def draw_centre_sweeps(ax, sweeps):
    """Delta against x_c [m] for each :class:`design.studies.CentreSweep`; the homogeneous
    body's x_c (marker) and the centre of pressure (h = 0, dashed)."""
    for k, sw in enumerate(sweeps):
        ax.plot(sw.x_c, sw.margins, color=f"C{k}", lw=1.4, label=f"{sw.name}")
        ax.plot([sw.x_c_homogeneous], [sw.margin_homogeneous], "o", color=f"C{k}", ms=4)
        ax.axvline(sw.x_cp, color=f"C{k}", ls="--", lw=0.8)
    ax.axhline(0.0, color="0.5", lw=0.8)
    ax.set_xlabel("centre of mass x_c [m] from the vertex (dot: homogeneous; dashed: x_cp)")
    ax.set_ylabel(r"$\Delta$")
    ax.set_title(r"$\Delta$ against the centre of mass: forward is better (claim 2)",
                 fontsize=9)
    ax.legend(fontsize=7)


def draw_margin_map(ax, mm):
    """Delta* of the best finned body at each (m, S) (:class:`design.studies.MarginMap`):
    filled contours, the Delta* = 0 line, the region with no optimum body (S <= S_cone)
    hatched, and the design point."""
    M, S = np.meshgrid(mm.masses, mm.areas)
    Z = np.ma.masked_invalid(mm.margin)
    lim = float(np.nanmax(np.abs(mm.margin))) if np.isfinite(mm.margin).any() else 1.0
    cs = ax.contourf(M, S * 1e4, Z, levels=np.linspace(-lim, lim, 21), cmap="RdBu")
    if np.nanmin(mm.margin) < 0 < np.nanmax(mm.margin):
        ax.contour(M, S * 1e4, Z, levels=[0.0], colors="k", linewidths=1.2)
    ax.axhspan(mm.areas.min() * 1e4, mm.S_cone * 1e4, facecolor="none", hatch="///",
               edgecolor="0.5", lw=0)
    ax.axhline(mm.S_cone * 1e4, color="0.3", lw=0.8)
    ax.text(mm.masses[0], mm.S_cone * 1e4, " no optimum body of this length below",
            fontsize=7, va="top")
    if mm.design_point is not None:
        ax.plot([mm.design_point[0]], [mm.design_point[1] * 1e4], "k*", ms=9)
    ax.set_xscale("log")
    _plain_log_x(ax)
    ax.set_xlabel("mass m [kg]")
    ax.set_ylabel(r"base area S [cm$^2$]")
    ax.set_title(r"$\Delta^*$ of the best finned body at each (m, S); black line: "
                 r"$\Delta^* = 0$; star: the design", fontsize=9)
    cb = ax.figure.colorbar(cs, ax=ax, pad=0.02, fraction=0.05)
    cb.set_label(r"$\Delta^*$", fontsize=8)
    cb.ax.tick_params(labelsize=7)


def _not_computed(ax, what, why):
    ax.set_axis_off()
    ax.text(0.5, 0.5, f"{what}: not computed\n{why}", ha="center", va="center", fontsize=8,
            wrap=True, transform=ax.transAxes)


def studies_figure(mass_sweeps, centre_sweeps, margin_map, design_mass=None,
                   failures: dict | None = None):
    """The three studies on one A4 figure; a study that is None gets a panel saying why
    (``failures``: ``"study: <name>"`` -> reason, :func:`design.job.run_studies`)."""
    failures = failures or {}
    fig = Figure(figsize=(8.27, 11.69), layout="constrained")
    axs = fig.subplots(3, 1)
    for ax, data, draw, name in (
            (axs[0], mass_sweeps, lambda ax, d: draw_mass_sweeps(ax, d, design_mass),
             "Delta against mass"),
            (axs[1], centre_sweeps, draw_centre_sweeps, "Delta against the centre of mass"),
            (axs[2], margin_map, draw_margin_map, "(m, S) map")):
        if data is None:
            _not_computed(ax, name, failures.get(f"study: {name}", ""))
        else:
            draw(ax, data)
    return fig
