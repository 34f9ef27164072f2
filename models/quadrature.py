"""Quadrature rules used by the symbolic integrals (mass properties and loads).

Gauss-Legendre on [0, 1]. The load pieces whose ends may carry a square-root branch point (a
ring passing from full to partial contact) get a Gauss rule after a ``sin^2`` map graded to
the branch points nearest the piece's ends (:func:`graded_piece`). The rule without contact
splitting (rectilinear motion, every ring fully loaded) uses the cubic "smoothstep" map ``x =
3u^2 - 2u^3`` on equal panels (``sqrt(x) = u sqrt(3 - 2u)`` is smooth in ``u``).
"""

from __future__ import annotations

import math
from functools import cache

import casadi as ca
import numpy as np


@cache
def gauss01(n: int) -> tuple[np.ndarray, np.ndarray]:
    """n-point Gauss-Legendre nodes and weights on [0, 1] (exact for degree 2n-1)."""
    if n < 1:
        raise ValueError(f"quadrature order n = {n} must be >= 1")
    x, w = np.polynomial.legendre.leggauss(n)
    return (x + 1.0) / 2.0, w / 2.0


@cache
def smooth_gauss01(n: int) -> tuple[np.ndarray, np.ndarray]:
    """n-point Gauss-Legendre after the smoothstep map on [0, 1]: nodes and weights."""
    u, w = gauss01(n)
    return 3 * u**2 - 2 * u**3, w * 6 * u * (1 - u)


@cache
def composite01(n: int, panels: int, smooth: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """``panels`` equal panels of [0, 1], each with an n-point (smoothstep-)Gauss rule."""
    u, w = smooth_gauss01(n) if smooth else gauss01(n)
    edges = np.linspace(0.0, 1.0, panels + 1)
    nodes = np.concatenate([a + (b - a) * u for a, b in zip(edges[:-1], edges[1:])])
    weights = np.concatenate([(b - a) * w for a, b in zip(edges[:-1], edges[1:])])
    return nodes, weights


GRADE_REACH = 1.0
"""How far beyond a piece (in units of its width) a square-root station is graded to: a station
further away is left to Gauss, which resolves a branch point one width beyond the ends of an
8-point piece to about 5e-13 (Bernstein ellipse rho = 3 + sqrt 8)."""

_MIN_RATIO = 1e-16
"""An offset below this share of the piece (with its offsets) is taken as 0: the map is then
graded to the piece's end, consistently in its value and its derivative."""


def _ratio_sqrt(x):
    """``sqrt(x)`` for a ratio that is 0 or above :data:`_MIN_RATIO`, with a zero derivative
    at 0 (an offset that is identically 0 has a finite derivative, not inf * 0)."""
    return ca.if_else(x > 0, ca.sqrt(ca.fmax(x, _MIN_RATIO)), 0.0)


def graded_piece(lo, hi, singular, u, w):
    """Nodes and weights on the piece ``[lo, hi]`` graded to the square-root stations
    ``singular`` (unclamped expressions; none lies inside the piece, since each is a break).

    With ``r_L <= lo`` the nearest station on the left and ``r_R >= hi`` on the right (each
    taken at most :data:`GRADE_REACH` widths away: ``e_L = min(lo - r_L, reach)``, the same
    for ``e_R``), the map ``s = r_L + D sin^2(theta)``, ``D = r_R - r_L``, makes ``sqrt(s -
    r_L) = sqrt(D) sin(theta)`` and ``sqrt(r_R - s) = sqrt(D) cos(theta)`` smooth, so the
    Gauss rule ``(u, w)`` on ``[theta_0, theta_1]``, ``sin^2 theta_0 = e_L / D``, ``cos^2
    theta_1 = e_R / D``, is spectrally accurate whether a station is at an end of the piece
    or just beyond it. With both stations at the ends it is the sin^2 map on ``[0, pi/2]``;
    with none near, nearly the plain rule."""
    width = hi - lo
    mid = (lo + hi) / 2
    reach = GRADE_REACH * width
    e_lo, e_hi = reach, reach
    for r in singular:
        e_lo = ca.fmin(e_lo, ca.if_else(r <= mid, ca.fmax(lo - r, 0.0), reach))
        e_hi = ca.fmin(e_hi, ca.if_else(r > mid, ca.fmax(r - hi, 0.0), reach))
    # a station within round-off of an end is at the end: the offset itself is 0, so the
    # nodes, D and theta agree (a shifted start with theta_0 = 0 would move the rule's range)
    D0 = width + e_lo + e_hi
    e_lo = ca.if_else(e_lo > _MIN_RATIO * D0, e_lo, 0.0)
    e_hi = ca.if_else(e_hi > _MIN_RATIO * D0, e_hi, 0.0)
    D = width + e_lo + e_hi
    safe_D = ca.if_else(D > 0, D, 1.0)  # D = 0: an empty piece, whose weights are 0
    th0 = ca.asin(_ratio_sqrt(e_lo / safe_D))
    th1 = math.pi / 2 - ca.asin(_ratio_sqrt(e_hi / safe_D))
    nodes, weights = [], []
    for ui, wi in zip(u, w):
        th = th0 + (th1 - th0) * float(ui)
        nodes.append(lo - e_lo + D * ca.sin(th) ** 2)
        weights.append((th1 - th0) * float(wi) * D * ca.sin(2 * th))
    return nodes, weights
