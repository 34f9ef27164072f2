"""The drawings page: side, top and base views of the designed body with its main dimensions
(:mod:`limstab.reports.drawings`), and a shaded 3-D view.
"""

from __future__ import annotations

import math

from .. import layout as lay
from ..drawings import Outline, draw_3d, draw_base, draw_view, frame_view
from ..numbers import num
from ..rows import Row


def drawings_page(doc):
    res = doc.res
    body = res.best.body
    fig = doc.page("drawings")
    b = res.rows[Row.FINNED]
    y = lay.TOP
    y -= lay.paragraph(fig, y, f"{body.fins} fins, x_f = {body.fin_vertex:.5f} m, "
                       f"\u03b3 = {math.degrees(body.fin_gamma):.3f}\u00b0, L = "
                       f"{body.length:g} m, span = {body.span:.4f} m, nose half-angle "
                       f"\u03b2 = {math.degrees(body.beta):.4f}\u00b0. Lengths in metres; "
                       "side and top views in true proportions.", color=lay.MUTED)
    o = Outline(body)
    w = lay.RIGHT - lay.LEFT
    views = (("side", "Side view (x, y), seen from +z", y - 0.02),
             ("top", "Top view (x, z), seen from +y", y - 0.255))
    for view, title, yt in views:
        fig.text(lay.LEFT, yt, title, fontsize=9.5, weight="bold", va="top")
        ax = fig.add_axes([lay.LEFT, yt - 0.215, w, 0.2])
        lim = draw_view(ax, body, view, dimensions=True,
                        x_c=b.get("x_c") if view == "side" else None, outline=o)
        frame_view(ax, lim)
    y = y - 0.50
    lay.caption(fig, y, "Figure 3.",
                "Outline (thick), fin ridges and the junctions of the fin planes with the bow "
                "cone (thin, the side toward the viewer), centre line (chain). The chain line "
                "from the axis at x_f to the base is the fin ridge continued: the fin planes "
                "touch an inner cone of the same half-angle with its vertex at x_f; the ridge "
                "leaves the bow cone at x* = x_f/(1 \u2212 cos \u03b3). The quartered circle "
                f"is the centre of mass of the homogeneous body (x_c = "
                f"{num(b.get('x_c'), '.4f')} m).")
    y -= 0.06
    fig.text(lay.LEFT, y, "Base view (y, z), seen from behind", fontsize=9.5, weight="bold",
             va="top")
    fig.text(0.52, y, "3-D view (shaded)", fontsize=9.5, weight="bold", va="top")
    hb = y - 0.02 - 0.13
    axb = fig.add_axes([lay.LEFT, 0.13, 0.40, hb])
    draw_base(axb, body, outline=o)
    ax3 = fig.add_axes([0.52, 0.14, lay.RIGHT - 0.52, hb - 0.01])
    radial = 2.0
    ntri = draw_3d(ax3, body, resolution=16, radial_scale=radial)
    lay.caption(fig, 0.115, "Figure 4.",
                "Left: the base section (grey) with the bow cone's circle (dashed) and the "
                "span, axis to fin tip. Right: the surface mesh "
                f"({ntri} triangles), radial scale \u00d7{radial:g} so that the fins show; "
                "orthographic, lit from the upper left.", size=7.6)
    return fig
