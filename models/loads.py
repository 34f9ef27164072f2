"""Exact LIM loads by symbolic patch integrals, PHYSICS.md section 5.1.

``F = int_contact t dS``, ``M = int_contact (P - C) x t dS`` over the body's surface patches
(:mod:`models.bodies.base`), with the traction ``t`` of :mod:`models.stress`, at an arbitrary
state (``U_c``, ``Omega`` in body axes). The result is a ``casadi.Function`` of the state, the
body's parameter vector, ``x_c`` and the medium's parameter vector, built once per (family,
structure, friction model, resolution) and cached; it is differentiable in all of them.

How the contact region is integrated (never by masking quadrature points):

* On a ring of a surface of revolution (fixed meridian station) ``U.nu = a + b cos(phi) +
  d sin(phi)``: the loaded arc is ``|phi - psi| < theta``, ``psi = atan2(d, b)``,
  ``theta = arccos(-a / sqrt(b^2 + d^2))``. It is intersected with the patch's azimuth range
  (three 2 pi-shifts cover every overlap) and each piece gets its own Gauss rule. For mixed
  friction the arc is also split where ``U.nu`` equals the switch velocity (``k sigma_n =
  tau_s``), so no rule straddles the kink of ``min``.
* On a strip of a plane patch (fixed ``u``) ``U.nu`` is linear in ``s``: the loaded part and
  the mixed-model split point are closed forms.
* Along the meridian / ``u`` the ring and strip integrals are integrated by composite
  Gauss-Legendre after the smoothstep map (:mod:`models.quadrature`), which keeps the rule
  accurate where a ring passes from full to partial contact (a square-root end behaviour).

Each ring or strip is one call of a small kernel ``casadi.Function``; the kernels are mapped
over all stations (``Function.map``), which keeps the graph small and fast to compile.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from .bodies.base import PlanePatch, RevolutionPatch
from .jit import jit_options
from .medium import FRICTION_MODELS, InputError, Medium
from .quadrature import composite01, gauss01
from .safe_math import safe_acos
from .stress import planar_state, switch_velocity, traction  # noqa: F401  (re-exported)

TWO_PI = 2 * math.pi
_EPS_RHO = 1e-9  # m/s: regularization of sqrt(b^2 + d^2) on a ring


@dataclass(frozen=True)
class Resolution:
    """Quadrature of the patch loads.

    ``panels`` equal panels along each patch's meridian or ``u`` direction, ``n_axial`` Gauss
    points per panel, ``n_azimuth`` Gauss points per contact piece of a ring or strip; each
    loaded arc of a ring is cut into ``azimuth_split`` equal pieces first.
    """

    panels: int = 2
    n_axial: int = 8
    n_azimuth: int = 8
    azimuth_split: int = 2

    def __post_init__(self):
        for name in ("panels", "n_axial", "n_azimuth", "azimuth_split"):
            v = getattr(self, name)
            if not (isinstance(v, int) and 1 <= v <= 256):
                raise InputError(f"resolution.{name} = {v!r} must be an integer in [1, 256]")


DEFAULT_RESOLUTION = Resolution()


# -- kernels ------------------------------------------------------------------------------------

def _state_symbols():
    return (ca.SX.sym("U_c", 3), ca.SX.sym("Omega", 3), ca.SX.sym("x_c"), ca.SX.sym("mp", 5))


def _gauss_pieces(pieces, n, f):
    """Sum of the n-point Gauss rules of ``f`` over the intervals ``pieces`` [(l, h), ...]."""
    xs, ws = gauss01(n)
    acc = 0
    for lo, hi in pieces:
        for xi, wi in zip(xs, ws):
            acc = acc + (hi - lo) * wi * f(lo + (hi - lo) * xi)
    return acc


_KERNELS: dict = {}


def ring_kernel(friction: str, n: int, split: int = 2) -> ca.Function:
    """Kernel: ``int t dphi`` and ``int R x t dphi`` over the loaded part of one ring.

    Input ``g = [x, r, nx, nr, phi_lo, phi_hi]`` then the state ``(U_c, Omega, x_c, mp)``;
    output 6 (force then moment densities per unit ``r dl``).
    """
    key = ("ring", friction, n, split)
    if key in _KERNELS:
        return _KERNELS[key]
    g = ca.SX.sym("g", 6)
    Uc, Om, xc, mp = _state_symbols()
    x, r, nx, nr, plo, phi_hi = (g[i] for i in range(6))

    def at(phi):
        c, s = ca.cos(phi), ca.sin(phi)
        P = ca.vertcat(x, r * c, r * s)
        nu = ca.vertcat(nx, nr * c, nr * s)
        return traction(P, nu, Uc, Om, xc, mp, friction)

    u0, u90, u180 = at(0.0)[2], at(math.pi / 2)[2], at(math.pi)[2]
    a = (u0 + u180) / 2
    b = (u0 - u180) / 2
    d = u90 - a
    rho = ca.sqrt(b**2 + d**2 + _EPS_RHO**2)
    centre = (plo + phi_hi) / 2
    psi = ca.atan2(d, b)
    psi = psi - TWO_PI * ca.floor((psi - centre + math.pi) / TWO_PI)
    th0 = safe_acos(-a / rho)
    partial = ca.logic_and(a < rho, a > -rho)
    if friction == "mixed":
        usw = switch_velocity(mp)
        ths = safe_acos((usw - a) / rho)
        partial = ca.logic_or(partial, ca.logic_and(usw - a < rho, usw - a > -rho))
        # the outer pieces (un below the switch velocity) are narrow at speed: fewer points
        rel = [(-th0, -ths, 1, max(n // 2, 2)), (-ths, ths, split, n), (ths, th0, 1, max(n // 2, 2))]
    else:
        rel = [(-th0, th0, split, n)]
    # Where the loaded set is the whole ring or empty, its position is irrelevant: use the
    # patch centre (keeps derivatives finite at b = d = 0, where atan2 is singular).
    psi = ca.if_else(partial, psi, centre)
    # With psi within pi of the patch centre and a patch at most 2 pi wide, only the window
    # at psi and one shifted by 2 pi toward the centre can overlap the patch.
    def f(phi):
        t, m, _ = at(phi)
        return ca.vertcat(t, m)

    out = 0
    for shift in (0.0, ca.if_else(psi > centre, -TWO_PI, TWO_PI)):
        for lo, hi, nsplit, npts in rel:
            pieces = []
            for k in range(nsplit):  # equal sub-pieces: Gauss is not exact for trig. polynomials
                a_k = lo + (hi - lo) * k / nsplit
                b_k = lo + (hi - lo) * (k + 1) / nsplit
                lo_c = ca.fmax(psi + shift + a_k, plo)
                hi_c = ca.fmax(ca.fmin(psi + shift + b_k, phi_hi), lo_c)
                pieces.append((lo_c, hi_c))
            out = out + _gauss_pieces(pieces, npts, f)
    fn = ca.Function(f"ring_{friction}_{n}_{split}", [g, Uc, Om, xc, mp], [out])
    _KERNELS[key] = fn
    return fn


def strip_kernel(friction: str, n: int) -> ca.Function:
    """Kernel: ``int t ds`` and ``int R x t ds`` over the loaded part of one plane strip.

    Input ``g = [Q(3), e2(3), nu(3), s_lo, s_hi]`` (the strip is ``Q + s e2``), then the state;
    output 6.
    """
    key = ("strip", friction, n)
    if key in _KERNELS:
        return _KERNELS[key]
    g = ca.SX.sym("g", 11)
    Uc, Om, xc, mp = _state_symbols()
    Q, e2, nu, slo, shi = g[0:3], g[3:6], g[6:9], g[9], g[10]

    def at(s):
        return traction(Q + s * e2, nu, Uc, Om, xc, mp, friction)

    c0 = at(0.0)[2]
    c1 = at(1.0)[2] - c0  # U.nu = c0 + c1 s
    tiny = 1e-12 * (ca.fabs(c0) + 1.0)
    rising, falling = c1 > tiny, c1 < -tiny
    c1s = ca.if_else(ca.logic_or(rising, falling), c1, 1.0)
    root = -c0 / c1s
    lo = ca.if_else(rising, ca.fmax(slo, root), slo)
    hi = ca.if_else(falling, ca.fmin(shi, root), ca.if_else(ca.logic_or(rising, c0 > 0), shi, slo))
    hi = ca.fmax(hi, lo)  # empty where the root lies outside [s_lo, s_hi]
    if friction == "mixed":
        ssw = (switch_velocity(mp) - c0) / c1s
        mid = ca.if_else(ca.logic_or(rising, falling), ca.fmin(ca.fmax(ssw, lo), hi), lo)
        pieces = [(lo, mid), (mid, hi)]
    else:
        pieces = [(lo, hi)]

    def f(s):
        t, m, _ = at(s)
        return ca.vertcat(t, m)

    out = _gauss_pieces(pieces, n, f)
    fn = ca.Function(f"strip_{friction}_{n}", [g, Uc, Om, xc, mp], [out])
    _KERNELS[key] = fn
    return fn


# -- stations of the patches --------------------------------------------------------------------

def _ring_stations(patch: RevolutionPatch, res: Resolution):
    """Columns ``[x, r, nx, nr, phi_lo, phi_hi]`` and weights ``w dl r`` of a patch's rings."""
    sig, wts = composite01(res.n_axial, res.panels, True)
    dx, dr = patch.x1 - patch.x0, patch.r1 - patch.r0
    length = ca.fabs(patch.nr * dx - patch.nx * dr)  # meridian length (normal is unit)
    cols, ws = [], []
    for s, w in zip(sig, wts):
        x = patch.x0 + s * dx
        r = patch.r0 + s * dr
        cols.append(ca.vertcat(x, r, patch.nx, patch.nr, patch.phi_lo(s), patch.phi_hi(s)))
        ws.append(w * length * r)
    return cols, ws


def _strip_stations(patch: PlanePatch, res: Resolution):
    """Columns ``[Q, e2, nu, s_lo, s_hi]`` and weights ``w du |e1 x e2|`` of a plane patch."""
    sig, wts = composite01(res.n_axial, res.panels, True)
    O, e1, e2, nu = (ca.vertcat(*v) for v in (patch.origin, patch.e1, patch.e2, patch.nu))
    area = ca.norm_2(ca.cross(e1, e2))
    du = patch.u1 - patch.u0
    cols, ws = [], []
    for s, w in zip(sig, wts):
        u = patch.u0 + s * du
        cols.append(ca.vertcat(O + u * e1, e2, nu, patch.s_lo(u), patch.s_hi(u)))
        ws.append(w * du * area)
    return cols, ws


def stations_function(body, res: Resolution, base: bool = False) -> ca.Function:
    """``p -> (ring columns, ring weights, strip columns, strip weights)`` of the body's lateral
    surface (``base=False``) or of its base (``base=True``)."""
    key = ("stations", type(body), body.structure(), res, base)
    if key in _KERNELS:
        return _KERNELS[key]
    p = ca.SX.sym("p", len(body.PARAM_NAMES))
    rings, rw, strips, sw = [], [], [], []
    lateral = body.family_patches(p, include_base=False)
    patches = body.family_patches(p, include_base=True)[len(lateral):] if base else lateral
    for patch in patches:
        if isinstance(patch, RevolutionPatch):
            c, w = _ring_stations(patch, res)
            rings += c
            rw += w
        else:
            c, w = _strip_stations(patch, res)
            strips += c
            sw += w
    outs = [ca.horzcat(*rings), ca.vertcat(*rw)] if rings else [ca.DM.zeros(6, 0), ca.DM.zeros(0, 1)]
    outs += [ca.horzcat(*strips), ca.vertcat(*sw)] if strips else [ca.DM.zeros(11, 0), ca.DM.zeros(0, 1)]
    fn = ca.Function(f"{body.kind}_stations", [p], outs, ["p"], ["rings", "ring_w", "strips", "strip_w"])
    _KERNELS[key] = fn
    return fn


def _group_loads(st, friction, res, p, Uc, Om, xc, mp):
    rings, rw, strips, sw = st(p)
    total = ca.MX.zeros(6, 1)
    if st.size2_out(0):
        total += ca.mtimes(ring_kernel(friction, res.n_azimuth, res.azimuth_split).map(
            st.size2_out(0))(rings, Uc, Om, xc, mp), rw)
    if st.size2_out(2):
        total += ca.mtimes(strip_kernel(friction, res.n_azimuth).map(st.size2_out(2))(
            strips, Uc, Om, xc, mp), sw)
    return total


def loads_function(body, friction: str, res: Resolution = DEFAULT_RESOLUTION,
                   include_base: bool = True, jit: bool = False) -> ca.Function:
    """The exact loads as a cached ``casadi.Function``.

    ``(U_c[3] m/s, Omega[3] rad/s, p[n] body parameters, x_c m, mp[5] medium) -> (F[3] N,
    M[3] N m)``, body axes, M about C = (x_c, 0, 0). ``body`` only supplies the family and its
    structure (e.g. the fin count); its numbers enter through ``p``.
    """
    if friction not in FRICTION_MODELS:
        raise InputError(f"medium.friction = {friction!r} is unknown; allowed: {FRICTION_MODELS}")
    key = ("loads", type(body), body.structure(), friction, res, include_base, jit)
    if key in _KERNELS:
        return _KERNELS[key]
    Uc, Om = ca.MX.sym("U_c", 3), ca.MX.sym("Omega", 3)
    p, xc, mp = ca.MX.sym("p", len(body.PARAM_NAMES)), ca.MX.sym("x_c"), ca.MX.sym("mp", 5)
    total = _group_loads(stations_function(body, res, False), friction, res, p, Uc, Om, xc, mp)
    if include_base:
        # The base (normal +e_x) is loaded only where U_x = U_cx + Oy z - Oz y > 0, which needs
        # U_cx + |(Oy, Oz)| r_max > 0: otherwise it is skipped at run time (short-circuit).
        bsym = [ca.MX.sym(n, *v.shape) for n, v in (("p", p), ("U_c", Uc), ("Omega", Om),
                                                       ("x_c", xc), ("mp", mp))]
        base = _group_loads(stations_function(body, res, True), friction, res, *bsym)
        base_fn = ca.Function("base_loads", bsym, [base])
        r_max = ca.mmax(stations_function(body, res, True)(p)[0][1, :])
        loaded = Uc[0] + ca.norm_2(Om[1:3]) * r_max > 0
        total += ca.if_else(loaded, base_fn(p, Uc, Om, xc, mp), ca.MX.zeros(6, 1), True)
    opts = jit_options() if jit else {}
    fn = ca.Function(f"{body.kind}_loads_{friction}", [Uc, Om, p, xc, mp],
                     [total[0:3], total[3:6]], ["U_c", "Omega", "p", "x_c", "mp"], ["F", "M"], opts)
    _KERNELS[key] = fn
    return fn


def patch_loads(body, medium: Medium, x_c: float, U_c, Omega,
                res: Resolution = DEFAULT_RESOLUTION, include_base: bool = True):
    """Numeric force [N] and moment about C [N m] (body axes) by the symbolic patches."""
    fn = loads_function(body, medium.friction, res, include_base)
    F, M = fn(np.asarray(U_c, float), np.asarray(Omega, float), body.params(), x_c, medium.params())
    return np.array(F).ravel(), np.array(M).ravel()
