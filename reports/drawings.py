"""Engineering drawings of a body: clean outlines of the side, top and base views with the
main dimensions, and a shaded 3-D view from a coarse surface mesh.

The geometry is the body's own: its attributes (``length``, ``beta``, ``fins``,
``fin_vertex``, ``fin_gamma``, ``ridge_start``, ``span``), the section geometry of
:func:`limstab.models.mesh.mesh_layout` (the fin junctions and tips at a station, or the
stations and radii of a body of revolution) and :meth:`body.mesh` for the 3-D view. A view is
the projection of the body's cross-sections: the outline is, at each station, the extent of
the projected section; the visible edges are the fin ridges (tips) and the junctions of the
fin planes with the bow cone on the side toward the viewer. Nothing physical is computed.

Views (body axes: ``x`` from the vertex toward the base, fin 0 at azimuth ``fin_phase`` from
``e_y`` toward ``e_z``): side view ``(x, y)`` seen from ``+z``; top view ``(x, z)`` seen from
``+y``; base view ``(y, z)`` seen from behind (from ``+x``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from limstab.models.mesh import mesh_layout
from matplotlib.collections import PolyCollection
from matplotlib.patches import Polygon

LINE = "0.1"
THIN = 0.55
THICK = 1.3
DIM = "#1f4e79"
FILL = "0.93"


@dataclass
class Outline:
    """Section geometry of a body for drawing: ``section(x)`` is the closed contour (K, 2) of
    ``(y, z)`` points at station x; ``edges()`` the kink lines (fin ridges and junctions) as
    (n, 3) polylines; ``x_breaks`` the stations where the outline has a corner."""

    body: object
    n_arc: int = 16

    def __post_init__(self):
        b = self.body
        self.L = float(b.length)
        self.finned = getattr(b, "kind", "") == "finned" and int(b.fins) >= 2
        self.t = math.tan(float(b.beta)) if self.finned else None  # the bow's cone
        lay = mesh_layout(b, 16)
        if self.finned:
            self.G = lay["geometry"]
            self.x_star = float(b.ridge_start)
            self.x_breaks = [0.0, self.x_star, self.L]
        else:
            self.stations = np.asarray(lay["stations"], dtype=float)
            self.radii = np.asarray(lay["radii"], dtype=float)
            self.x_breaks = sorted({0.0, *map(float, self.stations[[0, -1]]),
                                    *([float(b.skirt_start)] if hasattr(b, "skirt_start")
                                      else [])})

    def radius(self, x):
        """The bow radius at x (the optimum cone, or the body of revolution)."""
        if self.finned:
            return x * self.t
        return float(np.interp(x, self.stations, self.radii))

    def section(self, x: float) -> np.ndarray:
        rho = self.radius(x)
        if not self.finned or x <= self.x_star:
            phi = np.linspace(0, 2 * math.pi, 4 * self.n_arc, endpoint=False)
            return rho * np.column_stack([np.cos(phi), np.sin(phi)])
        G = self.G
        d = G.d(x)
        pts = []
        for k in range(G.N):
            jl, jr, tip = G.junction_tip(x, k)
            pts += [jl, tip, jr]
            a0, a1 = G.phik[k] + d, G.phik[k] + 2 * math.pi / G.N - d
            if a1 > a0:
                pa = np.linspace(a0, a1, self.n_arc + 2)[1:-1]
                pts += list(rho * np.column_stack([np.cos(pa), np.sin(pa)]))
        return np.array(pts)

    def stations_for_outline(self, n: int = 90) -> np.ndarray:
        xs = np.concatenate([np.linspace(0.0, self.L, n), self.x_breaks])
        if self.finned:  # the fin zone is where the outline bends
            xs = np.concatenate([xs, np.linspace(self.x_star, self.L, n)])
        return np.unique(xs)

    def edges(self, n: int = 40):
        """Kink lines in 3-D, (n, 3) arrays: per fin the ridge, the two junctions."""
        if not self.finned:
            return []
        G = self.G
        xs = np.linspace(self.x_star, self.L, n)
        out = []
        for k in range(G.N):
            pts = np.array([np.concatenate(G.junction_tip(x, k)) for x in xs])  # jl, jr, tip
            for i in range(3):
                out.append(np.column_stack([xs, pts[:, 2 * i:2 * i + 2]]))
        return out


def _project(view: str, yz: np.ndarray):
    """(u, w): the drawing's vertical coordinate and the depth toward the viewer."""
    if view == "side":
        return yz[..., 0], yz[..., 1]
    return yz[..., 1], yz[..., 0]


def draw_view(ax, body, view: str = "side", dimensions: bool = True, x_c: float | None = None,
              lw: float = THICK, outline: Outline | None = None, font: float = 7.5):
    """The side or top view of ``body`` on ``ax`` (true proportions, no axes frame); with
    ``dimensions`` the length L, x_f and x* (finned) or x_s (skirt) and the base width are
    dimensioned; ``x_c`` [m]
    marks the centre of mass. Returns ``(xmin, xmax, umin, umax)`` of what was drawn."""
    o = outline or Outline(body)
    xs = o.stations_for_outline()
    hi, lo = [], []
    for x in xs:
        u, _ = _project(view, o.section(x))
        hi.append(u.max())
        lo.append(u.min())
    hi, lo = np.array(hi), np.array(lo)
    R = max(float(np.max(hi)), -float(np.min(lo)), 1e-9)
    poly = np.concatenate([np.column_stack([xs, hi]), np.column_stack([xs[::-1], lo[::-1]])])
    ax.add_patch(Polygon(poly, closed=True, facecolor=FILL, edgecolor=LINE, lw=lw,
                         joinstyle="miter", zorder=2))
    for e in o.edges():
        u, w = _project(view, e[:, 1:])
        u = np.where(w >= -1e-9 * R, u, np.nan)  # the side toward the viewer only
        ax.plot(e[:, 0], u, color=LINE, lw=THIN, zorder=3, solid_capstyle="butt")
    L = o.L
    ax.plot([-0.03 * L, 1.03 * L], [0, 0], color="0.45", lw=0.5, ls=(0, (12, 3, 2, 3)),
            zorder=4)  # centre line
    xmin, xmax, umin, umax = -0.03 * L, 1.03 * L, float(lo.min()), float(hi.max())
    if x_c is not None:
        _centre_of_mass(ax, x_c, 0.13 * R)
    if not dimensions:
        return xmin, xmax, umin, umax
    b = body
    step = 0.42 * R
    y = umin - 0.5 * R
    if o.finned:
        G = o.G
        k = int(np.argmax([math.cos(p) if view == "side" else math.sin(p) for p in G.phik]))
        tip_L = _project(view, G.junction_tip(L, k)[2])[0]
        ax.plot([float(b.fin_vertex), L], [0.0, float(tip_L)], color="0.45", lw=0.5,
                ls=(0, (6, 2, 1, 2)), zorder=4)  # the fin plane's construction cone
        ax.plot([float(b.fin_vertex)], [0.0], "o", ms=2.5, color=DIM, zorder=5)
        dim_h(ax, 0.0, float(b.fin_vertex), y, 0.0,
              f"$x_f$ = {b.fin_vertex:.4f} m", font, ext0=0.0, over=0.12 * R)
        x_star = o.x_star
        dim_h(ax, 0.0, x_star, y - step, float(np.interp(x_star, xs, lo)),
              f"$x^*$ = {x_star:.4f} m", font, ext0=0.0, over=0.12 * R)
        y -= step
    elif getattr(b, "skirt_start", None) is not None:  # a cone with a skirt: where it starts
        x_s = float(b.skirt_start)
        ax.plot([x_s], [float(np.interp(x_s, xs, lo))], "o", ms=2.5, color=DIM, zorder=5)
        dim_h(ax, 0.0, x_s, y, float(np.interp(x_s, xs, lo)), f"$x_s$ = {x_s:.4f} m", font,
              ext0=0.0, over=0.12 * R)
    dim_h(ax, 0.0, L, y - step, lo[-1], f"$L$ = {L:.4f} m", font, ext0=0.0,
          over=0.12 * R)
    umin = y - step - 0.35 * R
    xr = 1.0 * L + 0.9 * R + 0.02 * L
    dim_v(ax, xr, lo[-1], hi[-1], L, f"base width {hi[-1] - lo[-1]:.4f} m", font)
    xmax = xr + 0.25 * R + 0.05 * L
    return xmin, xmax, umin, umax


def _centre_of_mass(ax, x, r):
    """The centre-of-mass symbol (a quartered circle) at (x, 0)."""
    th = np.linspace(0, 2 * math.pi, 41)
    ax.fill(x + r * np.cos(th), r * np.sin(th), facecolor="white", edgecolor=LINE, lw=0.6,
            zorder=6)
    for a0 in (0.0, math.pi):
        w = np.linspace(a0, a0 + math.pi / 2, 12)
        ax.fill(np.r_[x, x + r * np.cos(w)], np.r_[0, r * np.sin(w)], color=LINE, zorder=7)


def dim_h(ax, x0, x1, y, y_from, text, font, ext0=None, over=0.0):
    """A horizontal dimension from x0 to x1 at height y, extension lines from ``y_from``
    (and from ``ext0`` at x0) to ``over`` beyond the line, the text above the line."""
    for xe, ye in ((x0, y_from if ext0 is None else ext0), (x1, y_from)):
        s = 1.0 if y >= ye else -1.0
        ax.plot([xe, xe], [ye, y + s * over], color=DIM, lw=0.4, zorder=4)
    ax.annotate("", xy=(x0, y), xytext=(x1, y),
                arrowprops=dict(arrowstyle="<|-|>", color=DIM, lw=0.6, mutation_scale=6,
                                shrinkA=0, shrinkB=0), zorder=5)
    ax.text(0.5 * (x0 + x1), y, text, ha="center", va="bottom", fontsize=font, color=DIM,
            zorder=6, bbox=dict(facecolor="white", edgecolor="none", pad=0.6))


def dim_v(ax, x, y0, y1, x_from, text, font):
    """A vertical dimension from y0 to y1 at x, extension lines from ``x_from``; the text
    rotated, to the right of the line."""
    for ye in (y0, y1):
        ax.plot([x_from, x + 0.15 * abs(x - x_from)], [ye, ye], color=DIM, lw=0.4, zorder=4)
    ax.annotate("", xy=(x, y0), xytext=(x, y1),
                arrowprops=dict(arrowstyle="<|-|>", color=DIM, lw=0.6, mutation_scale=6,
                                shrinkA=0, shrinkB=0), zorder=5)
    ax.annotate(text, (x, 0.5 * (y0 + y1)), xytext=(4, 0), textcoords="offset points",
                ha="left", va="center", fontsize=font, color=DIM, rotation=90, zorder=6)


def draw_base(ax, body, dimensions: bool = True, outline: Outline | None = None,
              font: float = 7.5, lw: float = THICK):
    """The base view (from behind): the base section filled and outlined, the bow cone's
    circle in the base plane (thin, dashed); with ``dimensions`` the span (axis to a fin tip)
    and the base width across."""
    o = outline or Outline(body)
    sec = o.section(o.L)
    ax.add_patch(Polygon(sec, closed=True, facecolor=FILL, edgecolor=LINE, lw=lw,
                         joinstyle="miter", zorder=2))
    rho = o.radius(o.L)
    th = np.linspace(0, 2 * math.pi, 121)
    if o.finned:
        ax.plot(rho * np.cos(th), rho * np.sin(th), color="0.45", lw=0.5, ls=(0, (4, 2)),
                zorder=3)
    R = float(np.max(np.hypot(sec[:, 0], sec[:, 1])))
    for u in (np.array([-1.12 * R, 1.12 * R]),):
        ax.plot(u, [0, 0], color="0.45", lw=0.5, ls=(0, (12, 3, 2, 3)), zorder=4)
        ax.plot([0, 0], u, color="0.45", lw=0.5, ls=(0, (12, 3, 2, 3)), zorder=4)
    lim = 1.25 * R
    if dimensions:
        if o.finned:
            # the fin nearest to 45 deg (upper right): the span from the axis to its tip
            p = o.G.phik[int(np.argmax(np.cos(o.G.phik - math.pi / 4)))]
            tip = np.array([math.cos(p), math.sin(p)]) * float(body.span)
            ax.annotate("", xy=tip, xytext=(0, 0),
                        arrowprops=dict(arrowstyle="-|>", color=DIM, lw=0.6, mutation_scale=6,
                                        shrinkA=0, shrinkB=0), zorder=5)
            ax.annotate(f"span {body.span:.4f} m", tip, xytext=(4, 2),
                        textcoords="offset points", fontsize=font, color=DIM, ha="left",
                        va="bottom", zorder=6)
        y0, y1 = sec[:, 0].min(), sec[:, 0].max()
        yb = sec[:, 1].min() - 0.25 * R
        dim_h(ax, y0, y1, yb, sec[np.argmin(sec[:, 0]), 1], f"base width {y1 - y0:.4f} m",
              font, over=0.08 * R)
        ax.plot([y1, y1], [sec[np.argmax(sec[:, 0]), 1], yb], color=DIM, lw=0.4, zorder=4)
        lim = max(lim, -yb + 0.15 * R)
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_aspect("equal")
    ax.set_axis_off()


def draw_3d(ax, body, resolution: int = 16, radial_scale: float = 1.0,
            azim: float = -58.0, elev: float = 22.0):
    """A shaded 3-D view of the body's surface mesh (``body.mesh(resolution)``: about 900
    triangles for a finned body at 16) on a plain 2-D ``ax``: an orthographic projection
    seen from azimuth ``azim`` and elevation ``elev`` [deg] (as in mplot3d), the faces turned
    away culled and the rest painted far to near, lit from the upper left of the viewer;
    no axes. ``radial_scale`` stretches y and z (say so in the caption when it is not 1).
    Returns the number of triangles of the mesh."""
    mesh = body.mesh(resolution)
    V = np.array(mesh.vertices, dtype=float)
    V[:, 1:] *= radial_scale
    tri = V[mesh.faces]
    nrm = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    nrm /= np.maximum(np.linalg.norm(nrm, axis=1, keepdims=True), 1e-300)
    a, e = math.radians(azim), math.radians(elev)
    eye = np.array([math.cos(e) * math.cos(a), math.cos(e) * math.sin(a), math.sin(e)])
    right = np.cross([0.0, 0.0, 1.0], eye)
    right /= np.linalg.norm(right)
    up = np.cross(eye, right)
    light = eye + 0.8 * up - 0.5 * right
    light /= np.linalg.norm(light)
    front = nrm @ eye > 1e-9
    depth = tri.mean(axis=1) @ eye
    order = np.argsort(depth[front])  # far first
    t = tri[front][order]
    n = nrm[front][order]
    uv = np.stack([t @ right, t @ up], axis=-1)
    lam = np.clip(n @ light, 0.0, 1.0)
    shade = 0.40 + 0.60 * lam  # ambient + diffuse
    rgb = np.array([0.60, 0.67, 0.76])
    colors = np.clip(shade[:, None] * rgb[None, :] + 0.22 * lam[:, None] ** 12, 0.0, 1.0)
    ax.add_collection(PolyCollection(uv, facecolors=colors, edgecolors=colors,
                                     linewidths=0.25, antialiaseds=True))
    pts = uv.reshape(-1, 2)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    pad = 0.04 * (hi - lo).max()
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(lo[1] - pad, hi[1] + pad)
    ax.set_aspect("equal", adjustable="box")
    ax.set_axis_off()
    return len(mesh.faces)


def frame_view(ax, lim, pad: float = 0.02) -> None:
    """Fit ``ax`` to what :func:`draw_view` drew (``lim``), true proportions, no axes."""
    xmin, xmax, umin, umax = lim
    du = umax - umin
    ax.set_xlim(xmin, xmax)
    ax.set_ylim(umin - pad * du, umax + pad * du)
    ax.set_aspect("equal", adjustable="box")
    ax.set_axis_off()


def body_figure(body, x_c: float | None = None, radial_scale: float = 2.0):
    """One figure of ``body``: the side and top views with the main dimensions (L, x_f, x*,
    base width), the base view with the span, and the shaded 3-D view (radial scale
    ``radial_scale``, said in its title); ``x_c`` [m] marks the centre of mass. Lengths in
    metres. Returns a :class:`matplotlib.figure.Figure` (no pyplot state)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(8.27, 7.0))
    o = Outline(body)
    nose = (f"nose half-angle \u03b2 = {math.degrees(body.beta):.4g}\u00b0"
            if hasattr(body, "beta") else f"{body.nose} nose")  # a projectile has no one beta
    fig.text(0.05, 0.975, f"{body.kind} body: L = {body.length:g} m, {nose}, base area "
             f"{body.base_area:.5g} m\u00b2, lengths in m", fontsize=9, va="top")
    for k, (view, title) in enumerate((("side", "side view (x, y)"), ("top", "top view (x, z)"))):
        y0 = 0.70 - 0.27 * k
        fig.text(0.05, y0 + 0.235, title, fontsize=9, weight="bold", va="top")
        ax = fig.add_axes([0.05, y0, 0.90, 0.21])
        frame_view(ax, draw_view(ax, body, view, dimensions=True,
                                 x_c=x_c if view == "side" else None, outline=o))
    fig.text(0.05, 0.40, "base view (y, z), from behind", fontsize=9, weight="bold", va="top")
    draw_base(fig.add_axes([0.05, 0.03, 0.40, 0.35]), body, outline=o)
    fig.text(0.52, 0.40, f"3-D view (radial scale \u00d7{radial_scale:g})", fontsize=9,
             weight="bold", va="top")
    draw_3d(fig.add_axes([0.52, 0.04, 0.43, 0.34]), body, resolution=16,
            radial_scale=radial_scale)
    return fig
