"""The scattered impacts page (a case with ``[dispersion]``): the nominal and the robust design
under the Monte Carlo, drawn by :mod:`limstab.reports.scattered_page`.
"""

from __future__ import annotations

from ..scattered_page import draw_scattered_page


def scattered_page(doc):
    fig = doc.page("scattered")
    draw_scattered_page(fig, doc.res.scattered, doc.res.case, figure=13)
    return fig
