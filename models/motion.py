"""Rigid-body equations of motion with the exact LIM loads (theory sections 6 and 7).

All Functions are CasADi expressions of the state and of the design parameters, built on the
cached patch-load Function (:func:`models.loads.loads_function`) and cached themselves.

Planar motion (3 DOF, the x-y plane of theory section 1), :func:`planar_rhs`:
state ``X = (x, y, theta, u, v, omega)``: position of C in an inertial frame [m], pitch angle
of the body axis ``e_x`` from the inertial ``X`` axis [rad], body-axis velocity of C
``U_c = (u, v, 0)`` [m/s] and pitch rate [rad/s]. Equations (body components)::

    m (du/dt - omega v) = F_x,   m (dv/dt + omega u) = F_y,   J domega/dt = M_z,
    dx/dt = u cos(theta) - v sin(theta),  dy/dt = u sin(theta) + v cos(theta),  dtheta/dt = omega.

Spatial motion (6 DOF), :func:`spatial_rhs`: state ``X = (r[3], quat[4], U_c[3], Omega[3])``,
``quat = (w, x, y, z)`` the unit quaternion of the body-to-inertial rotation, ``U_c`` and
``Omega`` in body axes. Body-frame Euler equations about C::

    m (dU_c/dt + Omega x U_c) = F,   I dOmega/dt + Omega x (I Omega) = M,
    dr/dt = R(quat) U_c,   dquat/dt = quat * (0, Omega) / 2   (+ a drift correction).

Path coordinate (theory section 7), :func:`path_equations`: with ``sbar = s/L``, the
angle of attack ``alpha`` and ``q = omega L / V`` in a plane of motion at roll angle ``chi``
(the plane spanned by ``e_x`` and ``e_y' = (0, cos chi, sin chi)``; ``chi = 0`` is the x-y
plane): ``U_c = -V (cos a, sin a e_y')``, ``Omega = omega e_z'``, ``e_z' = e_x x e_y'``; the
planar equations in these components give ``dalpha/dsbar`` and ``dq/dsbar`` exactly (not
linearized). :func:`linear_system` gives the loads' coefficients at ``alpha = q = 0`` and the
matrix of the linearized equations from them (:func:`plane_matrix`); the tests compare it
with the CasADi Jacobian of :func:`path_equations`.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from .loads import DEFAULT_RESOLUTION, Resolution, loads_function

_CACHE: dict = {}


def _length(body, p):
    """The body length [m] as an entry of the parameter vector ``p``."""
    return p[body.PARAM_NAMES.index("length")]


def _syms(body):
    return (ca.MX.sym("p", len(body.PARAM_NAMES)), ca.MX.sym("x_c"), ca.MX.sym("mp", 5))


def _loads(body, friction, res, jit, mesh):
    """``(U_c, Omega, p, x_c, mp) -> (F, M)``: the patch loads, or the loads on ``mesh`` (a
    :class:`models.mesh.TriMesh` of the body; ``p`` is then ignored)."""
    if mesh is None:
        return loads_function(body, friction, res, jit=jit)
    from .mesh_loads import mesh_loads_function
    fm = mesh_loads_function(mesh, friction, jit=jit)
    Uc, Om = ca.MX.sym("U_c", 3), ca.MX.sym("Omega", 3)
    p, xc, mp = _syms(body)
    F, M = fm(Uc, Om, xc, mp)
    return ca.Function("mesh_loads_p", [Uc, Om, p, xc, mp], [F, M])


def planar_rhs(body, friction: str, res: Resolution = DEFAULT_RESOLUTION,
               jit: bool = False, mesh=None) -> ca.Function:
    """``(X[6], p, x_c, mp, m, J) -> dX/dt[6]`` of planar motion (module docstring).

    Units: SI (``m`` [kg], ``J`` [kg m^2] transverse inertia about C); time derivatives per s.
    ``mesh``: use the element-by-element loads on this surface mesh instead of the patches
    (the second route of the Cauchy problem; ``p`` is then ignored by the loads).
    """
    key = ("planar", type(body), body.structure(), friction, res, jit,
           None if mesh is None else mesh.digest)
    if key not in _CACHE:
        loads = _loads(body, friction, res, jit, mesh)
        X = ca.MX.sym("X", 6)
        p, xc, mp = _syms(body)
        m, J = ca.MX.sym("m"), ca.MX.sym("J")
        th, u, v, w = X[2], X[3], X[4], X[5]
        F, M = loads(ca.vertcat(u, v, 0), ca.vertcat(0, 0, w), p, xc, mp)
        c, s = ca.cos(th), ca.sin(th)
        dX = ca.vertcat(u * c - v * s, u * s + v * c, w,
                        F[0] / m + w * v, F[1] / m - w * u, M[2] / J)
        _CACHE[key] = ca.Function("planar_rhs", [X, p, xc, mp, m, J], [dX],
                                  ["X", "p", "x_c", "mp", "m", "J"], ["dX"])
    return _CACHE[key]


def rhs_jacobian(rhs: ca.Function) -> ca.Function:
    """``(X, *params) -> d(dX/dt)/dX`` (dense) of a right-hand side Function, by CasADi's
    forward-mode algorithmic differentiation, one column per call of ``rhs.forward(1)``
    (seed ``e_k``), for implicit integrators; named ``<rhs name>_jac``. One direction at a
    time keeps the generated code small: CasADi's own ``jacobian`` of a finned body's layered
    loads propagated 5 directions at once through every sub-Function and generated 50 MB of C
    (5.6 GB and minutes of gcc), against 7 MB this way."""
    key = ("jac", id(rhs))
    if key not in _CACHE:
        args = [ca.MX.sym(rhs.name_in(i), rhs.sparsity_in(i)) for i in range(rhs.n_in())]
        fwd = rhs.forward(1)
        n = rhs.size1_in(0)
        nominal = [ca.DM.zeros(rhs.sparsity_out(i)) for i in range(rhs.n_out())]  # unused
        used = ca.DM(rhs.jac_sparsity(0, 0), 1.0)  # structurally nonzero columns only
        cols = []
        for k in range(n):
            if not used[:, k].nnz():  # e.g. the position along the surface
                cols.append(ca.DM.zeros(rhs.size1_out(0), 1))
                continue
            seeds = [ca.DM.zeros(rhs.sparsity_in(i)) for i in range(rhs.n_in())]
            seeds[0] = ca.DM.eye(n)[:, k]
            cols.append(ca.densify(fwd(*args, *nominal, *seeds)))
        _CACHE[key] = (rhs, ca.Function(f"{rhs.name()}_jac", args, [ca.horzcat(*cols)],
                                        rhs.name_in(), ["jac"]))
    return _CACHE[key][1]


def quat_rotation(qt):
    """Rotation matrix (body to inertial) of the quaternion ``(w, x, y, z)`` (any norm: it
    is normalized)."""
    w, x, y, z = qt[0], qt[1], qt[2], qt[3]
    n2 = w * w + x * x + y * y + z * z
    R = ca.vertcat(
        ca.horzcat(w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y)),
        ca.horzcat(2 * (x * y + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x)),
        ca.horzcat(2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z))
    return R / n2


def quat_matrix(qt):
    """The rotation matrix (body to inertial) of the quaternion ``(w, x, y, z)``, numpy (any
    norm: it is normalized)."""
    w, x, y, z = np.asarray(qt, float) / np.linalg.norm(qt)
    return np.array([[w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z]])


def spatial_rhs(body, friction: str, res: Resolution = DEFAULT_RESOLUTION,
                jit: bool = False, mesh=None) -> ca.Function:
    """``(X[13], p, x_c, mp, m, I[3x3]) -> dX/dt[13]`` of spatial motion (module docstring).

    ``I`` [kg m^2] is the inertia tensor about C in body axes. The quaternion equation carries
    the usual drift correction ``+ (1 - |quat|^2) quat`` (1/s), which keeps ``|quat| = 1`` an
    attracting invariant without changing the motion. ``mesh`` as in :func:`planar_rhs`.
    """
    key = ("spatial", type(body), body.structure(), friction, res, jit,
           None if mesh is None else mesh.digest)
    if key not in _CACHE:
        loads = _loads(body, friction, res, jit, mesh)
        X = ca.MX.sym("X", 13)
        p, xc, mp = _syms(body)
        m, I = ca.MX.sym("m"), ca.MX.sym("I", 3, 3)
        qt, U, Om = X[3:7], X[7:10], X[10:13]
        F, M = loads(U, Om, p, xc, mp)
        dq = _quaternion_rate(qt, Om)
        dU = F / m - ca.cross(Om, U)
        dOm = ca.solve(I, M - ca.cross(Om, ca.mtimes(I, Om)))
        dX = ca.vertcat(ca.mtimes(quat_rotation(qt), U), dq, dU, dOm)
        _CACHE[key] = ca.Function("spatial_rhs", [X, p, xc, mp, m, I], [dX],
                                  ["X", "p", "x_c", "mp", "m", "I"], ["dX"])
    return _CACHE[key]


def impact_planar_rhs(body, res: Resolution = DEFAULT_RESOLUTION) -> ca.Function:
    """``(X[6], p, x_c, MP, Z, m, J) -> dX/dt[6]``: planar motion through a layered target
    (theory section 10), the target's ``X-Z`` plane being the body's ``x-y`` plane.

    ``X = (X_C, Z_C, theta, u, v, omega)``: the position of C along the surface and its depth
    [m], the angle of ``e_x`` from ``e_X`` toward ``e_Z`` [rad], the body-axis velocity of C and
    the pitch rate (about ``e_z = -e_Y``). The target normal in body axes is
    ``g = (sin theta, cos theta, 0)`` and the vertex depth ``h0 = Z_C - x_c sin theta``;
    ``MP`` and ``Z`` are the non-void layers' medium parameters and depths
    (:func:`limstab.models.layered_loads.target_arrays`). The equations are those of
    :func:`planar_rhs`.
    """
    from .layered_loads import MAX_LAYERS, target_loads_function

    key = ("impact_planar", type(body), body.structure(), res)
    if key not in _CACHE:
        K = MAX_LAYERS
        loads = target_loads_function(body, res)
        X = ca.MX.sym("X", 6)
        p, xc, _ = _syms(body)
        MP, Z = ca.MX.sym("MP", 5, K), ca.MX.sym("Z", 2, K)
        m, J = ca.MX.sym("m"), ca.MX.sym("J")
        th, u, v, w = X[2], X[3], X[4], X[5]
        c, s = ca.cos(th), ca.sin(th)
        g = ca.vertcat(s, c, 0)
        F, M = loads(ca.vertcat(u, v, 0), ca.vertcat(0, 0, w), p, xc, MP, g, X[1] - xc * s, Z)
        dX = ca.vertcat(u * c - v * s, u * s + v * c, w,
                        F[0] / m + w * v, F[1] / m - w * u, M[2] / J)
        _CACHE[key] = ca.Function("impact_planar_rhs", [X, p, xc, MP, Z, m, J], [dX],
                                  ["X", "p", "x_c", "MP", "Z", "m", "J"], ["dX"])
    return _CACHE[key]


def impact_spatial_rhs(body, res: Resolution = DEFAULT_RESOLUTION) -> ca.Function:
    """``(X[13], p, x_c, MP, Z, m, I) -> dX/dt[13]``: spatial motion through a layered target.
    ``X`` as in :func:`spatial_rhs`, with ``r`` the position of C in the target frame
    ``(e_X, e_Y, e_Z)``; the target normal in body axes is ``g = R(quat)' e_Z`` and the
    vertex depth ``h0 = Z_C - x_c g_x``."""
    from .layered_loads import MAX_LAYERS, target_loads_function

    key = ("impact_spatial", type(body), body.structure(), res)
    if key not in _CACHE:
        K = MAX_LAYERS
        loads = target_loads_function(body, res)
        X = ca.MX.sym("X", 13)
        p, xc, _ = _syms(body)
        MP, Z = ca.MX.sym("MP", 5, K), ca.MX.sym("Z", 2, K)
        m, I = ca.MX.sym("m"), ca.MX.sym("I", 3, 3)
        qt, U, Om = X[3:7], X[7:10], X[10:13]
        R = quat_rotation(qt)
        g = R[2, :].T  # e_Z in body axes: the third row of body-to-inertial
        F, M = loads(U, Om, p, xc, MP, g, X[2] - xc * g[0], Z)
        dX = ca.vertcat(ca.mtimes(R, U), _quaternion_rate(qt, Om), F / m - ca.cross(Om, U),
                        ca.solve(I, M - ca.cross(Om, ca.mtimes(I, Om))))
        _CACHE[key] = ca.Function("impact_spatial_rhs", [X, p, xc, MP, Z, m, I], [dX],
                                  ["X", "p", "x_c", "MP", "Z", "m", "I"], ["dX"])
    return _CACHE[key]


def _quaternion_rate(qt, Om):
    """``dquat/dt = quat * (0, Omega) / 2`` with the drift correction (module docstring)."""
    w, x, y, z = qt[0], qt[1], qt[2], qt[3]
    ox, oy, oz = Om[0], Om[1], Om[2]
    dq = 0.5 * ca.vertcat(-x * ox - y * oy - z * oz, w * ox + y * oz - z * oy,
                          w * oy + z * ox - x * oz, w * oz + x * oy - y * ox)
    return dq + (1 - ca.dot(qt, qt)) * qt


def plane_axes(chi):
    """``(e_y', e_z')`` of the plane of motion at roll angle ``chi`` [rad] (module docstring)."""
    return ca.vertcat(0, ca.cos(chi), ca.sin(chi)), ca.vertcat(0, -ca.sin(chi), ca.cos(chi))


def plane_state(V, alpha, q, L, chi=0.0):
    """``(U_c, Omega)`` [m/s, rad/s] of the planar state ``(V, alpha, q = omega L/V)`` in the
    plane at roll ``chi`` (expressions or numbers; ``chi = 0`` is theory section 1)."""
    ey, ez = plane_axes(chi)
    U = -V * (ca.vertcat(ca.cos(alpha), 0, 0) + ca.sin(alpha) * ey)
    return U, (q * V / L) * ez


def path_equations(body, friction: str, res: Resolution = DEFAULT_RESOLUTION) -> ca.Function:
    """``(z = (alpha, q), V, chi, p, x_c, mp, m, J) -> (dz/dsbar[2], dlnV/dsbar)``.

    The planar equations in the plane at roll ``chi`` [rad], rewritten with the path
    coordinate ``sbar = s/L`` (``d/dt = (V/L) d/dsbar``), exact (module docstring):
    ``dalpha/dsbar = (L/V^2)(u dv/dt - v du/dt)/V``, ``dq/dsbar = (L^2/V^2) domega/dt
    - q dlnV/dsbar``, ``dlnV/dsbar = (L/V^2)(u du/dt + v dv/dt)/V``, with ``(u, v)`` the
    in-plane components of ``U_c`` and ``F_y = F.e_y'``, ``M_z = M.e_z'``. ``J`` [kg m^2] is
    the inertia about ``e_z'``.
    """
    key = ("path", type(body), body.structure(), friction, res)
    if key not in _CACHE:
        loads = loads_function(body, friction, res)
        z, V, chi = ca.MX.sym("z", 2), ca.MX.sym("V"), ca.MX.sym("chi")
        p, xc, mp = _syms(body)
        m, J = ca.MX.sym("m"), ca.MX.sym("J")
        L = _length(body, p)
        alpha, q = z[0], z[1]
        Uc, Om = plane_state(V, alpha, q, L, chi)
        F, M = loads(Uc, Om, p, xc, mp)
        ey, ez = plane_axes(chi)
        u, v, w = -V * ca.cos(alpha), -V * ca.sin(alpha), q * V / L
        du = F[0] / m + w * v
        dv = ca.dot(F, ey) / m - w * u
        dw = ca.dot(M, ez) / J
        k = L / V**3
        dlnV = k * (u * du + v * dv)
        dalpha = k * (u * dv - v * du)
        dq = (L / V) ** 2 * dw - q * dlnV
        _CACHE[key] = ca.Function("path_equations", [z, V, chi, p, xc, mp, m, J],
                                  [ca.vertcat(dalpha, dq), dlnV],
                                  ["z", "V", "chi", "p", "x_c", "mp", "m", "J"], ["dz", "dlnV"])
    return _CACHE[key]


def plane_matrix(coef, length, m, J):
    """The matrix ``A`` of ``dz/dsbar = A z`` (theory section 7) from ``coef = (d0, Y_a, Y_q,
    M_a, M_q)`` (per ``V^2``: kg/m, kg/m, kg/m, kg, kg), the length ``L`` [m], mass ``m``
    [kg] and inertia ``J`` [kg m^2] about the plane's normal::

        A = [[(L/m)(d0 - Y_a),  -(1 + L Y_q/m)     ],
             [L^2 M_a / J,      L^2 M_q / J + L d0/m]]

    CasADi expressions or numbers. The tests check it against the CasADi Jacobian of
    :func:`path_equations` at ``z = 0`` (the linearization of the exact path equations)."""
    d0, Ya, Yq, Ma, Mq = (coef[i] for i in range(5))
    L = length
    return ca.vertcat(ca.horzcat(L / m * (d0 - Ya), -(1 + L * Yq / m)),
                      ca.horzcat(L**2 * Ma / J, L**2 * Mq / J + L * d0 / m))


def linear_system(body, friction: str, res: Resolution = DEFAULT_RESOLUTION) -> ca.Function:
    """``(V, chi, p, x_c, mp, m, J) -> (A[2x2], coef[5])`` at rectilinear motion.

    ``coef = (d0, Y_a, Y_q, M_a, M_q)`` of theory section 7, from the Jacobian of the loads
    in the plane at roll ``chi`` (CasADi AD): ``d0 = F_x / V^2`` [kg/m],
    ``Y_a = dF_y/dalpha / V^2`` [kg/m], ``Y_q = dF_y/dq / V^2`` [kg/m],
    ``M_a = dM_z/dalpha / V^2`` [kg], ``M_q = dM_z/dq / V^2`` [kg], ``q = omega L / V``;
    ``A`` from them (:func:`plane_matrix`). One evaluation of the loads and their Jacobian:
    half the work of differentiating :func:`path_equations` as well, which gives the same
    ``A`` to round-off (tested).
    """
    key = ("linear", type(body), body.structure(), friction, res)
    if key not in _CACHE:
        loads = loads_function(body, friction, res)
        z, V, chi = ca.MX.sym("z", 2), ca.MX.sym("V"), ca.MX.sym("chi")
        p, xc, mp = _syms(body)
        m, J = ca.MX.sym("m"), ca.MX.sym("J")
        L = _length(body, p)
        Uc, Om = plane_state(V, z[0], z[1], L, chi)
        F, M = loads(Uc, Om, p, xc, mp)
        ey, ez = plane_axes(chi)
        lat = ca.vertcat(ca.dot(F, ey), ca.dot(M, ez))
        Jl = ca.substitute(ca.jacobian(lat, z), z, ca.DM.zeros(2)) / V**2
        d0 = ca.substitute(F[0], z, ca.DM.zeros(2)) / V**2
        coef = ca.vertcat(d0, Jl[0, 0], Jl[0, 1], Jl[1, 0], Jl[1, 1])
        A = plane_matrix(coef, L, m, J)
        _CACHE[key] = ca.Function("linear_system", [V, chi, p, xc, mp, m, J], [A, coef],
                                  ["V", "chi", "p", "x_c", "mp", "m", "J"], ["A", "coef"])
    return _CACHE[key]


