"""The comparison page: the designed body against the bodies a designer would otherwise pick
(cone, skirts, ribbed body, ogive), with Young's empirical depths where the medium has them.
"""

from __future__ import annotations

from .. import layout as lay
from ..layout import Column
from ..numbers import fmt, num, sig
from ..rows import Row, label
from .common import BAD, GOOD, NOT_COMPUTED


def _young_lines(rows: dict) -> list:
    """Young's empirical depth beside limstab's, one line a row that has it (the medium gave
    ``young_s``), with the range verdict and where N came from."""
    out = []
    for name, r in rows.items():
        y = r.get("young")
        if not y:
            continue
        where = "in Young's range" if y["in_range"] else "outside Young's range (" \
            + "; ".join(y["notes"]) + ")"
        ratio = "" if y.get("ratio") is None else f", limstab H / Young = {y['ratio']:.3g}"
        out.append(f"Young (SAND97-2426, {y['target']}, S = {y['S']:g}), {label(name)}: "
                   f"{y['depth']:.4g} m{ratio}; N = {y['N']:.3g} of {y['nose']}; {where}")
    return out


def comparison_page(doc):
    res = doc.res
    fig = doc.page("comparison")
    y = lay.TOP
    y -= lay.paragraph(fig, y, f"Same mass m = {res.case.spec.mass:g} kg and length, "
                       f"homogeneous; design speed {res.case.velocity:g} m/s.") + 0.004
    cols = [Column("body", 0.175, "left"), Column("\u03b2\n[deg]", 0.065),
            Column("drag D\n[N]", 0.085), Column("depth H\n[m]", 0.08),
            Column("h", 0.075), Column("\u0394", 0.075), Column("m_cr\n[kg]", 0.075),
            Column("\u03c1\n[kg/m\u00b3]", 0.085), Column("span\n[m]", 0.07),
            Column("verdict", 0.075, "left")]
    rows = []
    for name, r in res.rows.items():
        if r.get("error"):
            rows.append((label(name), f"{NOT_COMPUTED}: {r['error']}"))
            continue
        beta = "\u2013" if r["beta_deg"] is None else f"{r['beta_deg']:.4f}"
        rows.append([label(name), beta, sig(r["drag"]),
                     num(r["depth"], "sig5", "none"), f"{r['static_margin']:+.4f}",
                     f"{r['margin']:+.4f}", fmt(r["critical_mass"], 4),
                     sig(r["density"]), f"{r['span']:.4f}",
                     "stable" if r["stable"] else "unstable"])
    y -= lay.table(fig, y, cols, rows) + 0.01
    young = _young_lines(res.rows)
    if young:
        y -= lay.bullets(fig, y, young, size=8.0) + 0.006
    skirts = [f"{label(name)}: skirt from x_s = {r['skirt_start']:.5f} m at "
              f"{r['skirt_beta_deg']:.4f}\u00b0" for name, r in res.rows.items()
              if r.get("skirt_start") is not None]
    if skirts:
        y -= lay.bullets(fig, y, skirts) + 0.006
    y -= lay.paragraph(fig, y, "The cone has the same length and mass but the least base area "
                       "of an optimum body (\u03c0 (L tan \u03b2)\u00b2); the skirt cones and "
                       "ribbed bodies have the same S. The skirt starts x_s are chosen by IPOPT: "
                       "least drag with the designed \u0394, and the largest \u0394. The designed "
                       "body is an optimum body: its drag is f(\u03b2) S, the least for its base "
                       "area; so is a ribbed body (x_f = 0), where one exists. The ogive is the "
                       "conventional penetrator of the same length and base area: a CRH-3 "
                       "tangent ogive nose on a cylindrical shank (no \u03b2: its nose is not "
                       "of one inclination; its linear \u0394 leaves out the shank's C1 load at "
                       "any attitude, theory section 5).") + 0.006
    if res.notes:
        y -= lay.bullets(fig, y, [f"Note: {n}" for n in res.notes], size=8.0) + 0.01
    ok = {n: r for n, r in res.rows.items() if not r.get("error")}
    if ok and y > 0.3:
        h = min(y - 0.06 - 0.16, 0.045 * len(ok) + 0.05)
        yb = y - 0.03 - h
        a1 = fig.add_axes([lay.LEFT + 0.14, yb, 0.30, h])
        a2 = fig.add_axes([lay.LEFT + 0.6, yb, 0.26, h])
        names = list(ok)[::-1]
        a1.barh([label(n) for n in names], [ok[n]["drag"] for n in names],
                color=[lay.ACCENT if n == Row.FINNED else "0.7" for n in names], height=0.55)
        for i, n in enumerate(names):
            a1.text(ok[n]["drag"], i, " " + sig(ok[n]["drag"], 4), va="center", fontsize=7)
            v = ok[n]["margin"]
            a2.text(v, i, f" {v:+.4f} " if v >= 0 else f" {v:+.4f} ", va="center",
                    ha="left" if v >= 0 else "right", fontsize=7)
        a1.set_xlim(0, 1.25 * max(ok[n]["drag"] for n in names))
        lo = min(0.0, *(ok[n]["margin"] for n in names))
        hi = max(0.0, *(ok[n]["margin"] for n in names))
        a2.set_xlim(lo - 0.45 * (hi - lo) * (lo < 0), hi + 0.45 * (hi - lo))
        a1.set_xlabel("drag D [N] at the design speed")
        a2.barh(range(len(names)), [ok[n]["margin"] for n in names], height=0.55,
                color=[GOOD if ok[n]["margin"] > 0 else BAD for n in names])
        a2.set_yticks(range(len(names)), [""] * len(names))
        a2.axvline(0, color="0.3", lw=0.7)
        a2.set_xlabel("margin of stability \u0394")
        for ax in (a1, a2):
            lay.style_axes(ax)
            ax.grid(True, axis="x", color="0.9", lw=0.5)
        a1.tick_params(axis="y", labelsize=7.5)
        lay.caption(fig, yb - 0.045, "Figure 6.",
                    "Drag (left) and \u0394 (right, green: stable) of the bodies of the table "
                    "that could be computed. Read the price of stability: the designed body "
                    "reaches \u0394 > 0 at the least drag for its base area, where the cone "
                    "is unstable and a skirt with the same \u0394 costs more drag.")
    return fig
