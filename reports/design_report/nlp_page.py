"""The NLP page: the optimum per fin count, the active constraints and the sensitivities of the
optimum.
"""

from __future__ import annotations

import math

from .. import layout as lay
from ..layout import Column


def nlp_page(doc):
    res = doc.res
    fig = doc.page("nlp")
    y = lay.TOP
    y -= lay.paragraph(fig, y, "Maximize the objective over the fin parameters (x_f, \u03b3) "
                       "at fixed m, L, S, \u03b2; IPOPT with exact first and second derivatives "
                       "(CasADi). Constraints: base area = S; the ridge x* = x_f/(1 \u2212 cos "
                       "\u03b3) starts before the base; no overlap, \u03b3 \u2212 arccos(1 \u2212 "
                       "x_f/L) \u2264 \u03c0/N; \u03b3 \u2264 \u03b3_max; x_f \u2265 1e-5 L (the "
                       "ribbed end, where the geometry's derivatives are infinite). IPOPT is "
                       "local and \u0394 can peak at either end of the feasible curve, so it is "
                       "started from both ends and the middle of the curve; the best solution "
                       "is kept.") + 0.008
    cols = [Column("N", 0.04, "right"), Column("IPOPT status", 0.19, "left"),
            Column("x_f\n[m]", 0.085), Column("\u03b3\n[deg]", 0.08),
            Column("span\n[m]", 0.085), Column("\u0394", 0.09),
            Column("iter.", 0.06), Column("time\n[s]", 0.065),
            Column("active constraints", 0.17, "left")]
    rows = []
    for N, r in res.per_fin_count.items():
        if isinstance(r, str):
            rows.append((f"{N}", f"infeasible / failed: {r}"))
            continue
        rows.append([f"{N}", r.status, f"{r.body.fin_vertex:.5f}",
                     f"{math.degrees(r.body.fin_gamma):.4f}", f"{r.body.span:.5f}",
                     f"{r.margin:+.5f}", f"{r.iterations}", f"{r.solve_time:.2f}",
                     ", ".join(r.active) or "\u2013"])
    y -= lay.table(fig, y, cols, rows) + 0.012
    y -= lay.paragraph(fig, y, f"Best: N = {res.best.fins} (objective {res.best.objective} = "
                       f"{res.best.objective_value:.6g}). IPOPT's status from each start: "
                       + ", ".join(res.best.start_status) + ".") + 0.01
    y -= lay.heading(fig, y, "Active constraints are the design insight")
    act = res.best.active
    items = []
    if "fin_gamma_max" in act:
        items.append("\u03b3 at its bound: the fins are as thin as allowed; a larger "
                     "\u03b3_max (thinner fins) would raise the objective.")
    if "fin_vertex_min" in act:
        items.append("x_f at its bound: the best body is (nearly) ribbed, fins from the vertex.")
    items += [f"{a}: active (its bound limits the objective)." for a in act
              if a not in ("fin_gamma_max", "fin_vertex_min")]
    if not act:
        items.append("none: an interior optimum along the feasible curve.")
    y -= lay.bullets(fig, y, items) + 0.01
    y -= lay.heading(fig, y, "Sensitivities of the optimum (best N)")
    y -= lay.paragraph(fig, y, "Envelope theorem: the parameter gradient of the Lagrangian at "
                       "the solution, with IPOPT's multipliers, by CasADi AD.") + 0.004
    sens = res.best.sensitivities
    q = "\u0394*" if res.best.objective != "min_span" else "span*"
    unit = "" if res.best.objective != "min_span" else " m"
    rows = [[f"\u2202{q}/\u2202m", f"{sens['d_objective_d_mass']:+.5g}", f"{unit} per kg"],
            [f"\u2202{q}/\u2202L", f"{sens['d_objective_d_length']:+.5g}", f"{unit} per m"],
            [f"\u2202{q}/\u2202S", f"{sens['d_objective_d_base_area']:+.5g}",
             f"{unit} per m\u00b2"]]
    cols = [Column("derivative", 0.13, "left"), Column("value", 0.12),
            Column("unit", 0.12, "left")]
    used = lay.table(fig, y, cols, rows)
    lay.paragraph(fig, y - 0.01, "A lighter body raises \u0394 (seed claim 2); a larger base "
                  "area allows larger fins." if res.best.objective != "min_span" else
                  "Objective: the span [m].", x=0.47, width=lay.RIGHT - 0.47, color=lay.MUTED)
    y -= used + 0.025
    # the objective per fin count
    ok = [(N, r) for N, r in res.per_fin_count.items() if not isinstance(r, str)]
    if ok and y > 0.25:
        h = min(y - 0.15, 0.26)
        ax = fig.add_axes([lay.LEFT + 0.07, y - 0.02 - h, 0.45, h])
        Ns = [N for N, _ in ok]
        vals = [r.margin for _, r in ok]
        colors = [lay.ACCENT if N == res.best.fins else "0.7" for N in Ns]
        ax.bar([str(N) for N in Ns], vals, color=colors, width=0.6)
        for i, v in enumerate(vals):
            ax.text(i, v, f"{v:+.4f}", ha="center", va="bottom" if v >= 0 else "top",
                    fontsize=7.5)
        ax.axhline(0, color="0.3", lw=0.7)
        ax.set_xlabel("fin count N")
        ax.set_ylabel("\u0394 at the optimum")
        lay.style_axes(ax)
        lay.caption(fig, y - 0.02, "Figure 5.", "\u0394 at the optimum for each fin count "
                    "(dark: the best). Read the gain of adding fins: each fin count has its own "
                    "optimum x_f and \u03b3; failed or infeasible counts are listed in the "
                    "table.", x=0.64, width=lay.RIGHT - 0.64)
    return fig
