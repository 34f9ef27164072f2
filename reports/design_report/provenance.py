"""The provenance page: the version, the case file, the SHA-256 of its text, the software and
the case text itself.
"""

from __future__ import annotations

import datetime

from .. import layout as lay
from ..layout import Column


def provenance_page(doc, text, sha):
    res = doc.res
    fig = doc.page("provenance")
    y = lay.TOP
    cols = [Column("item", 0.18, "left"), Column("value", 0.68, "left")]
    rows = [["limstab version", doc.version or "(not given)"],
            ["case file", str(res.case.source)],
            ["SHA-256 of the case text", sha],
            ["written", datetime.datetime.now().isoformat(timespec="seconds")],
            ["software", lay.software_versions()]]
    y -= lay.table(fig, y, cols, rows, size=8.0) + 0.02
    y -= lay.heading(fig, y, "Case text")
    lines = text.splitlines() or ["(empty)"]
    size = 7.6 if len(lines) <= 90 else max(4.5, 7.6 * 90 / len(lines))
    step = lay.pt(size * 1.3)
    y0 = y
    for line in lines:
        if y < lay.BOTTOM + 0.01:
            fig.text(lay.LEFT, y, f"... ({len(lines)} lines in all; the SHA-256 is of the "
                     "whole text)", fontsize=size, va="top", style="italic")
            break
        fig.text(lay.LEFT + 0.01, y, line, fontsize=size, family="monospace", va="top")
        y -= step
    lay.box(fig, lay.LEFT - 0.002, y, lay.RIGHT - lay.LEFT + 0.004, y0 - y + 0.006,
            facecolor="0.97", edgecolor="0.8")
    return fig
