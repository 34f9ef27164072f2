"""The studies page: the seed's claims, the margin against the mass and the centre of mass and
the (m, S) map (:mod:`limstab.reports.study_figures`).
"""

from __future__ import annotations

import numpy as np

from .. import layout as lay
from ..study_figures import draw_centre_sweeps, draw_margin_map, draw_mass_sweeps
from .common import BAD, NOT_COMPUTED, study_reason


def studies_page(doc):
    res = doc.res
    st = res.studies or {}
    fig = doc.page("studies")
    y = lay.TOP
    y -= lay.paragraph(fig, y, f"Homogeneous bodies at {res.case.velocity:g} m/s. Objective "
                       "margin, no span or density bounds for the map; near the cone's area "
                       "S_cone the fins vanish and the body is the cone.", color=lay.MUTED)
    panels = [
        ("Delta against mass", "mass",
         lambda ax, d: draw_mass_sweeps(ax, d, res.case.spec.mass),
         "\u0394 = h + c/m falls as the mass grows; a body with h < 0 is stable only below "
         "its critical mass m_cr (dashed). Read where each curve crosses zero, and how far the "
         "design mass (dotted) is from it."),
        ("Delta against the centre of mass", "centre", draw_centre_sweeps,
         "At fixed mass and radius of gyration, moving the centre of mass forward raises "
         "\u0394 (dots: homogeneous bodies, dashed: the centres of pressure x_cp); the zero "
         "lies aft of x_cp: damping."),
        ("(m, S) map", "map", draw_margin_map, None),
    ]
    top = y - 0.01
    hpanel = (top - 0.05) / 3
    for i, (name, key, draw, text) in enumerate(panels):
        yt = top - i * hpanel
        data = st.get(key)
        ax = fig.add_axes([lay.LEFT + 0.05, yt - hpanel + 0.105, 0.80 if key == "map" else
                           0.82, hpanel - 0.13])
        if data is None:
            ax.set_axis_off()
            why = study_reason(res, name)
            ax.text(0.5, 0.5, f"{name}: {NOT_COMPUTED}", ha="center", va="center",
                    fontsize=10, weight="bold", transform=ax.transAxes, color=BAD)
            lay.paragraph(fig, yt - hpanel / 2 - 0.02, why, x=lay.LEFT + 0.1,
                          width=0.7, color=lay.MUTED)
            continue
        draw(ax, data)
        lay.style_axes(ax)
        if key == "map":
            mm = data
            text = (f"The best \u0394* of a finned body (fins {sorted(mm.per_fin_count)}) at "
                    f"each (m, S), L = {mm.length:g} m (hatched: no optimum body): "
                    f"{int(np.isfinite(mm.margin).sum())} points with an optimum finned body, "
                    f"Delta* > 0 at {100 * mm.positive_fraction:.0f} % of them. Read the "
                    "black line \u0394* = 0: designs above it and to the left are stable; the "
                    "star is the design.")
        lay.caption(fig, yt - hpanel + 0.062, f"Figure {7 + i}.", text, size=7.6)
    return fig
