"""The design report's page for a case with ``[dispersion]``: the Monte Carlo of the nominal and
the robust designs side by side
(:class:`limstab.design.montecarlo.robust_study.DesignComparison`): what scattered, the two
designs and their worst Delta over the robust problem's box, the outcome probabilities with
their Wilson intervals, the quantiles, the paired comparison, and a figure of the
probabilities and of the distributions of Delta and depth. It computes nothing physical."""

from __future__ import annotations

import math

import numpy as np

from . import layout as lay
from .layout import Column
from .montecarlo_report import COLOURS, INDICATORS, LABELS, dispersion_table

__all__ = ["draw_scattered_page", "DESIGN_COLOURS"]

DESIGN_COLOURS = {"nominal": "#b35806", "robust": "#542788"}


def _g(v, spec=".4g") -> str:
    return "n/a" if v is None or (isinstance(v, float) and not math.isfinite(v)) \
        else format(v, spec)


def _p_text(p) -> str:
    return "n/a" if p["p"] is None else f"{p['p']:.3f} ({p['low']:.3f}\u2013{p['high']:.3f})"


def _designs_text(cmp) -> str:
    """What the two designs are."""
    if not cmp.box:
        return (f"The nominal design is {cmp.nominal_objective}; there is no robust design "
                "(see the note).")
    parts = [f"{n} in [{lo:.5g}, {hi:.5g}]" for n, lo, hi in cmp.box]
    return (f"The nominal design is {cmp.nominal_objective}; the robust design maximizes the "
            f"least \u0394 over the corners of the box {', '.join(parts)} (SI) times "
            f"{cmp.speeds[0]:.4g} to {cmp.speeds[1]:.4g} m/s ({cmp.box_source}; a central 95 % "
            "runs from the 2.5 % to the 97.5 % quantile).")


def draw_scattered_page(fig, cmp, case, figure: int) -> None:
    """Draw the page on ``fig`` (a report page); ``figure``: the number of its figure."""
    y = lay.TOP
    names = list(cmp.designs)
    y -= lay.paragraph(
        fig, y, f"Each design ({' and '.join(names)}), homogeneous with the design mass, "
        f"strikes the target ({lay.target_text(case.target)}) in {cmp.samples} samples (seed "
        f"{cmp.seed}) of the scattered inputs below; sample i has the same inputs for both "
        f"designs, so the columns are paired. {_designs_text(cmp)}") + 0.004
    y -= dispersion_table(fig, y, case.dispersion, size=7.4) + 0.006
    cols = [Column("", 0.3, "left"), *(Column(n, 0.27) for n in names)]
    rows = [["fins, x_f [m], \u03b3 [deg]", *(
        f"{d.fins}, {d.body.fin_vertex:.4f}, {math.degrees(d.body.fin_gamma):.3f}"
        for d in cmp.designs.values())],
        ["\u0394 at the design point", *(f"{d.margin:+.5f}" for d in cmp.designs.values())]]
    if cmp.worst:
        rows.append(["least \u0394 over box \u00d7 speeds",
                     *(_g(cmp.worst[n]["margin"], "+.5f") if n in cmp.worst else "n/a"
                       for n in names)])
    runs = [cmp.runs.get(n) for n in names]
    for key in INDICATORS:
        label = "P(\u0394 > 0) (95 % interval)" if key == "margin_positive" else f"P({key})"
        rows.append([label, *("not computed" if r is None else _p_text(
            r.statistics["margin_positive"] if key == "margin_positive"
            else r.statistics["probabilities"][key]) for r in runs)])
    for key, label, unit in (("depth", "depth of C", "m"), ("lateral", "lateral offset", "m"),
                             ("peak_deceleration_g", "peak deceleration", "g")):
        rows.append([f"{label}: 5 / 50 / 95 % [{unit}]", *(
            "n/a" if r is None or r.statistics[key] is None else
            " / ".join(_g(r.statistics[key][q], ".3g") for q in ("q05", "q50", "q95"))
            for r in runs)])
    rows.append(["CEP of the rest points [m]",
                 *("n/a" if r is None else _g(r.statistics["cep"], ".3g") for r in runs)])
    rows.append(["failed samples", *("n/a" if r is None else str(r.statistics["failed"])
                                     for r in runs)])
    y -= lay.table(fig, y, cols, rows, size=7.6, notes=[
        "Intervals: 95 % Wilson score intervals. \u0394: the margin of stability of motion in "
        "the first layer with a medium at its entry speed for the sample's medium and mass (> 0: stable). "
        "CEP: the median distance of the rest points from their mean."]) + 0.004
    if cmp.paired is not None:
        pc = [Column("paired samples", 0.2, "left"), Column("both", 0.08),
              Column("nominal only", 0.12), Column("robust only", 0.12),
              Column("neither", 0.09), Column("McNemar p", 0.11)]
        prow = [[LABELS[k], str(v["both"]), str(v["a_only"]), str(v["b_only"]),
                 str(v["neither"]), f"{v['p_value']:.3g}"] for k, v in cmp.paired.items()
                if v["both"] + v["a_only"] + v["b_only"]]
        y -= lay.table(fig, y, pc, prow, size=7.4, notes=[
            "Pair by pair: the samples where both designs, only one, or neither had the "
            "outcome. McNemar's exact test: the probability of a split of the discordant "
            "samples at least this uneven if the designs had the same rate; below 0.05 the "
            "difference is unlikely to be chance."]) + 0.004
    for note in (*cmp.notes, *(f"{k}: not computed: {v}" for k, v in cmp.failures.items())):
        y -= lay.paragraph(fig, y, note, size=7.6, color="#8b1a1a", style="italic")
    h = min(max(y - lay.BOTTOM - 0.075, 0.08), 0.2)
    w = (lay.RIGHT - lay.LEFT - 0.14) / 3
    axes = [fig.add_axes([lay.LEFT + 0.045 + k * (w + 0.05), y - h - 0.01, w, h])
            for k in range(3)]
    _probabilities(axes[0], cmp, names)
    for ax, key, xlabel in ((axes[1], "margin", "\u0394 in the first medium layer"),
                            (axes[2], "depth", "depth of C [m]")):
        _overlaid(ax, cmp, names, key, xlabel)
    lay.caption(fig, y - h - 0.055, f"Figure {figure}.",
                "Left: the probability of \u0394 > 0 and of each outcome with its 95 % "
                "interval, per design. Middle and right: the distributions of \u0394 and of "
                "the final depth of C over the samples (same bins for both designs). The robust "
                "design is meant to move the left tail of \u0394 to the right: the pairs "
                "table says whether it did beyond chance.")


def _probabilities(ax, cmp, names):
    x = np.arange(len(INDICATORS))
    for k, name in enumerate(names):
        run = cmp.runs.get(name)
        if run is None:
            continue
        s = run.statistics
        ps = [s["margin_positive"] if key == "margin_positive" else s["probabilities"][key]
              for key in INDICATORS]
        p = np.array([np.nan if q["p"] is None else q["p"] for q in ps])
        err = np.array([[0.0 if q["p"] is None else q["p"] - q["low"] for q in ps],
                        [0.0 if q["p"] is None else q["high"] - q["p"] for q in ps]])
        ax.errorbar(x + (k - 0.5 * (len(names) - 1)) * 0.25, p, yerr=np.maximum(err, 0.0),
                    fmt="o", ms=3.5, capsize=2, lw=0.9, color=DESIGN_COLOURS.get(name, "0.2"),
                    label=name)
    ax.set_xticks(x, [LABELS[k] for k in INDICATORS], rotation=35, ha="right")
    for t, key in zip(ax.get_xticklabels(), INDICATORS):
        t.set_color(COLOURS[key])
    ax.set_ylim(-0.03, 1.03)
    ax.set_ylabel("probability")
    if cmp.runs:
        ax.legend(fontsize=6, frameon=False)
    else:
        ax.text(0.5, 0.5, "no Monte Carlo", transform=ax.transAxes, ha="center", fontsize=7)
    lay.style_axes(ax, 6.5)


def _overlaid(ax, cmp, names, key, xlabel):
    data = {n: [r[key] for r in cmp.runs[n].rows.values() if r["outcome"] and r[key] is not None]
            for n in names if n in cmp.runs}
    values = [v for vs in data.values() for v in vs]
    if values:
        edges = np.histogram_bin_edges(values, bins=20)
        for n, vs in data.items():
            ax.hist(vs, bins=edges, histtype="step", lw=1.1, color=DESIGN_COLOURS.get(n, "0.2"),
                    label=n)
    else:
        ax.text(0.5, 0.5, "no sample", transform=ax.transAxes, ha="center", fontsize=7)
    if key == "margin":
        ax.axvline(0.0, color="0.4", lw=0.6, ls="--")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("samples")
    lay.style_axes(ax, 6.5)
