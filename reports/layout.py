"""Page layout for the PDF reports: A4 pages built on :class:`matplotlib.figure.Figure` (no
pyplot state, no backend chosen), with a header, a footer with the page number, tables of
real text (aligned columns, units in the headers), wrapped paragraphs and figure captions.

Coordinates are figure fractions (0..1 across and up the page); every helper that writes a
block returns the height it used, so a page is laid out top-down with a running ``y``.
Nothing here knows any physics.
"""

from __future__ import annotations

import math
import textwrap
from dataclasses import dataclass

from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import FancyBboxPatch

A4 = (8.27, 11.69)  # inches, portrait
LEFT, RIGHT = 0.07, 0.93  # text column (figure fractions)
TOP = 0.905  # first line below the header
BOTTOM = 0.06  # above the footer
INK = "0.12"
MUTED = "0.38"
RULE = "0.55"
ACCENT = "#1f4e79"
FONT = 8.6  # body text [pt]
OUTCOME_STYLE = {"stopped": ("#1b7837", "o"), "perforated": ("#2166ac", "s"),
                 "ricochet": ("#b2182b", "^"), "capsized": ("#e08214", "X")}
"""Colour and marker of each impact outcome in the figures."""


def pt(size: float) -> float:
    """A height of ``size`` points as a fraction of the page height."""
    return size / (72.0 * A4[1])


def chars_per_line(width: float, size: float) -> int:
    """About how many characters of DejaVu Sans at ``size`` pt fit in ``width`` (fraction)."""
    return max(10, int(width * A4[0] * 72.0 / (0.54 * size)))


def source_label(source: str, width: int = 48) -> str:
    """A case's source for a footer: as it is if short (or ``<embedded ...>``), else the
    file's name (the full path is on the report's first page)."""
    import os

    return source if len(source) <= width or source.startswith("<") else os.path.basename(source)


def new_page(title: str, number: int, total: int, footer: str) -> Figure:
    """An A4 page with its title (left, bold), a rule, and the footer: ``footer`` at the left
    and "page n of N" at the right."""
    fig = Figure(figsize=A4)
    fig.text(LEFT, 0.955, title, fontsize=15, weight="bold", color=ACCENT, va="top")
    hline(fig, 0.925, lw=1.2, color=ACCENT)
    hline(fig, 0.038, lw=0.5)
    fig.text(LEFT, 0.03, footer, fontsize=7, color=MUTED, va="top")
    fig.text(RIGHT, 0.03, f"page {number} of {total}", fontsize=7, color=MUTED, va="top",
             ha="right")
    return fig


def hline(fig, y, x0=LEFT, x1=RIGHT, lw=0.6, color=RULE, ls="-"):
    fig.add_artist(Line2D([x0, x1], [y, y], transform=fig.transFigure, lw=lw, color=color,
                          ls=ls))


def heading(fig, y: float, text: str, size: float = 10.5) -> float:
    """A section heading at ``y`` (its top); returns the height used."""
    fig.text(LEFT, y, text, fontsize=size, weight="bold", color=INK, va="top")
    return pt(size * 1.9)


def paragraph(fig, y: float, text: str, x: float = LEFT, width: float = RIGHT - LEFT,
              size: float = FONT, color=INK, indent: str = "", style="normal",
              spacing: float = 1.38) -> float:
    """``text`` wrapped to ``width`` at ``y`` (top); one text object per line (extractable,
    no overlap). Returns the height used."""
    n = chars_per_line(width, size)
    lines = textwrap.wrap(text, n, subsequent_indent=indent) or [""]
    step = pt(size * spacing)
    for k, line in enumerate(lines):
        fig.text(x, y - k * step, line, fontsize=size, va="top", color=color, style=style)
    return step * len(lines) + pt(size * 0.5)


def bullets(fig, y: float, items, x: float = LEFT, width: float = RIGHT - LEFT,
            size: float = FONT) -> float:
    """Wrapped items with a hanging bullet; returns the height used."""
    used = 0.0
    for item in items:
        fig.text(x, y - used, "\u2022", fontsize=size, va="top", color=INK)
        used += paragraph(fig, y - used, item, x=x + 0.018, width=width - 0.018, size=size)
    return used


def caption(fig, y: float, label: str, text: str, x: float = LEFT,
            width: float = RIGHT - LEFT, size: float = 8.0) -> float:
    """A figure caption: ``label`` (e.g. "Figure 1.") then what to read from the figure."""
    return paragraph(fig, y, f"{label} {text}", x=x, width=width, size=size, color="0.2",
                     spacing=1.32)


@dataclass(frozen=True)
class Column:
    """A table column: the header (a "\\n" puts the unit on a second line), its width
    (figure fraction) and the alignment of its cells ("left", "right" or "center")."""

    header: str
    width: float
    align: str = "right"


def table(fig, y: float, columns, rows, x: float = LEFT, size: float = 8.2,
          zebra: bool = True, notes=None) -> float:
    """A table with a rule above and below the header and below the last row; ``rows`` are
    lists of strings (one per column), or a ``(first cell, text)`` pair for a row whose text
    spans the other columns (e.g. "not computed: ..."). Every cell is one text object.
    Returns the height used."""
    width = sum(c.width for c in columns)
    nhead = max(c.header.count("\n") + 1 for c in columns)
    line = pt(size * 1.32)
    hline(fig, y, x, x + width, lw=0.9, color=INK)
    hy = y - pt(size * 0.45)
    cx = x
    for c in columns:
        for k, part in enumerate(c.header.split("\n")):
            fig.text(_cell_x(cx, c), hy - k * line, part, fontsize=size, va="top",
                     ha=c.align, weight="bold" if k == 0 else "normal",
                     color=INK if k == 0 else MUTED)
        cx += c.width
    y1 = hy - nhead * line - pt(size * 0.2)
    hline(fig, y1, x, x + width, lw=0.6, color=INK)
    ry = y1 - pt(size * 0.4)
    step = pt(size * 1.55)
    for i, row in enumerate(rows):
        if isinstance(row, tuple):
            first, text = row
            n = chars_per_line(width - columns[0].width, size)
            parts = textwrap.wrap(text, n) or [""]
            h = step + (len(parts) - 1) * line
        else:
            parts, h = None, step
        if zebra and i % 2 == 1:
            fig.add_artist(FancyBboxPatch((x, ry - h + pt(size * 0.35)), width, h,
                                          boxstyle="square,pad=0", transform=fig.transFigure,
                                          facecolor="0.94", edgecolor="none", zorder=-1))
        if parts is None:
            cx = x
            for c, cell in zip(columns, row):
                fig.text(_cell_x(cx, c), ry, cell, fontsize=size, va="top", ha=c.align,
                         color=INK)
                cx += c.width
        else:
            fig.text(_cell_x(x, columns[0]), ry, first, fontsize=size, va="top",
                     ha=columns[0].align, color=INK)
            for k, part in enumerate(parts):
                fig.text(x + columns[0].width + 0.006, ry - k * line, part, fontsize=size,
                         va="top", color="#8b1a1a", style="italic")
        ry -= h
    hline(fig, ry + pt(size * 0.25), x, x + width, lw=0.9, color=INK)
    used = y - ry + pt(size * 0.4)
    for n in notes or ():
        used += paragraph(fig, y - used, n, x=x, width=width, size=size - 0.8, color=MUTED)
    return used


def _cell_x(cx: float, c: Column) -> float:
    pad = 0.006
    return {"left": cx + pad, "right": cx + c.width - pad, "center": cx + c.width / 2}[c.align]


def box(fig, x, y, w, h, facecolor, edgecolor):
    """A rounded box (figure fractions, ``y`` the bottom) behind text."""
    fig.add_artist(FancyBboxPatch((x, y), w, h, boxstyle="round,pad=0.004,rounding_size=0.008",
                                  transform=fig.transFigure, facecolor=facecolor,
                                  edgecolor=edgecolor, lw=1.0, zorder=-1))


def style_axes(ax, size: float = 7.5) -> None:
    """The reports' look of a plot: small tick labels, no top and right spines, a light
    grid behind the data."""
    ax.tick_params(labelsize=size)
    ax.xaxis.label.set_size(size + 0.5)
    ax.yaxis.label.set_size(size + 0.5)
    for s in ("top", "right"):
        ax.spines[s].set_visible(False)
    ax.grid(True, color="0.9", lw=0.5)
    ax.set_axisbelow(True)


def software_versions() -> str:
    """The Python and library versions, for a report's provenance."""
    import platform
    from importlib.metadata import PackageNotFoundError, version

    out = [f"Python {platform.python_version()}"]
    for name in ("casadi", "numpy", "scipy", "matplotlib"):
        try:
            out.append(f"{name} {version(name)}")
        except PackageNotFoundError:  # pragma: no cover - installed with limstab
            out.append(f"{name} ?")
    return ", ".join(out)


def target_text(target) -> str:
    """A layered target in words, top layer first: "soft_clay 3 m, over concrete 0.5 m"."""
    parts = []
    for la in target.layers:
        what = "void gap" if la.medium is None else la.medium.name
        parts.append(f"{what} {'half-space' if math.isinf(la.thickness) else f'{la.thickness:g} m'}")
    return ", over ".join(parts)
