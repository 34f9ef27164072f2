"""The Cauchy problem: the full nonlinear motion with the exact loads (theory section 6).

:func:`simulate` integrates the planar (3 DOF) or spatial (6 DOF) rigid-body equations of
:mod:`models.motion` from an initial state until the body stops (speed below ``v_stop``),
capsizes (``|alpha| > 90 deg``) or reaches the path limit, and classifies the motion.

Integration: scipy's ``solve_ivp`` with ``LSODA`` (Adams / BDF with automatic stiffness
switching, tolerances ``rtol``/``atol`` on the state scaled to O(1)) over the compiled CasADi
right-hand side (generated C, compiled once and cached on disk between runs:
:func:`models.util.jit.compiled_by_key`); terminal events locate the stop and capsizing. The loads are the symbolic
patches with exact contact clipping: smooth in the state except where a contact boundary or
the mixed-friction switch crosses a patch corner, so a high-order explicit method with error
control would be accurate, but it is not cheap: an unstable slender body settles at
``alpha = beta``, where the lee generator is exactly at the contact boundary, and the load has a
kink there (the lee side loads and unloads). Measured on the unstable steel optimum cone in clay
(planar, alpha0 = 0.5 deg, V0 = 600 m/s): DOP853 90 000 load evaluations, RK45 23 000, LSODA
2 500 (the fastest by far, same depth to 1e-7), BDF 3 100, Radau 76 000 (the times: docs:
performance). So LSODA,
with the Jacobian of the right-hand side from CasADi (compiled at -O0: it is needed a few dozen
times a run, so a fast compile matters more than fast code). The loads are continuous in the
state (:mod:`models.loads`: the contact split moves continuously, and a flat face whose normal
velocity is uniform enters contact over ``U_SWEEP``): an unstable pyramid, which settles where
a lee face is at the contact boundary, used to stall the integrator.

Verdict (judged on the part of the path where ``V >= v_min``; below it the frozen-coefficient
theory does not apply and little path is left, theory section 7):

* ``capsized``: ``|alpha|`` exceeded 90 deg;
* ``unstable``: ``|alpha|`` beyond the first body length of path grows above twice its
  largest value over the first body length (``growth > 2``; in clay it may saturate near beta
  and turn the path, without capsizing), or it does not decay (over the last fifth of the
  judged path it stays above half the smaller of its initial value and beta, :data:`DECAY`:
  a perturbation that neither grows nor decays is not called stable), or the path turns by
  more than ``max(5 deg, 3 |alpha0|)`` (:data:`TURN_MIN`), or the depth falls below
  ``(1 - depth_loss) cos(turn limit) H`` of rectilinear motion;
* ``stable``: otherwise (``|alpha|`` decays).

Angles [rad] inside, SI units; depth is the displacement of C along the initial velocity.
"""

from __future__ import annotations

import math
import sys
import time
from dataclasses import dataclass, field, replace

import numpy as np
from scipy.integrate import solve_ivp

from .errors import InputError, NumericalError
from .loads import DEFAULT_RESOLUTION, Resolution
from .medium import check_finite
from .motion import planar_rhs, quat_matrix, rhs_jacobian, spatial_rhs
from .stability import default_v_min
from .util.jit import bound_call, compile_key, compiled_upgraded

__all__ = ["Trajectory", "simulate", "VERDICTS", "VerdictRules", "RULES", "Verdict",
           "initial_state", "integrate", "kinematics", "classify", "identified_eigenvalues",
           "IntegrationError"]


class IntegrationError(NumericalError):
    """The integrator failed on valid input (a numerical failure, exit code 3)."""


_WHAT_TO_CHANGE = ("a smaller initial angle of attack, a higher simulation.v_stop or "
                   "another dof may avoid the failing state")

VERDICTS = ("stable", "unstable", "capsized")


@dataclass(frozen=True)
class VerdictRules:
    """The thresholds of the verdict (module docstring), in one place.

    ``growth_max``: ``|alpha|`` beyond the first ``head_lengths`` body lengths may grow to this
    multiple of its largest value over them. ``decay``: over the last ``tail_share`` of the
    judged path ``|alpha|`` must fall below ``decay`` times the smaller of its initial value and
    beta (an unstable slender body settles near ``alpha = beta``, where the lee side unloads,
    which may be below a large initial angle). ``turn_min`` [rad], ``turn_factor``: the path of
    a stable body turns by 1.3-1.9 times its initial angle of attack while the axis and the
    velocity align (measured on the default finned body, alpha0 = 0.5, 10, 30 deg); a turn
    beyond ``max(turn_min, turn_factor |alpha0|)`` is a turned path (an unstable body
    saturating near beta turns by tens of degrees). ``depth_loss``: the depth may fall below
    that of rectilinear motion by this share (times the cosine of the turn limit).
    ``alpha_floor`` [rad]: the least reference amplitude of the growth test; rectilinear
    motion carries a lateral perturbation of round-off size (~1e-14 rad from the quadrature's
    lateral residual), and growth is counted from this floor, so an unstable body (e-folding
    over a few body lengths) is caught within a penetration while round-off on a stable one
    is not called growth; a motion that starts below the floor (rectilinear motion) is judged
    by growth alone, since the decay of round-off is not a property of the body."""

    growth_max: float = 2.0
    decay: float = 0.5
    turn_min: float = math.radians(5.0)
    turn_factor: float = 3.0
    depth_loss: float = 0.05
    alpha_floor: float = 1e-8
    head_lengths: float = 1.0
    tail_share: float = 0.2

    def turn_limit(self, alpha0: float) -> float:
        """The largest turn [rad] of a stable path from an initial angle ``alpha0`` [rad]."""
        return max(self.turn_min, self.turn_factor * abs(alpha0))


RULES = VerdictRules()
"""The verdict's default thresholds."""


@dataclass(frozen=True)
class Verdict:
    """The classified motion: ``verdict`` (one of :data:`VERDICTS`), ``growth``, ``decay``
    (ratios of ``|alpha|``, module docstring), ``judged_path`` [m], ``turn`` [rad] and the
    ``reason`` in words."""

    verdict: str
    growth: float
    decay: float
    judged_path: float
    turn: float
    reason: str


@dataclass(frozen=True)
class Trajectory:
    """A simulated motion. Arrays over the output times: ``t`` [s], ``path`` [m] (arc length of
    C), ``position`` (n x 3) [m] of C in the inertial frame (origin at the start), ``alpha``
    [rad] (total angle of attack, signed in the planar case), ``q`` (``omega L / V``, planar
    pitch rate; for 6 DOF the transverse rate magnitude), ``speed`` [m/s], ``depth`` [m] along
    the initial velocity, ``lateral`` [m] normal to it; ``states`` the raw states. Scalars:
    ``verdict``, ``capsized``, ``final_speed`` [m/s], ``max_alpha`` [rad], ``growth`` (largest
    ``|alpha|`` after the first body length over its first-body-length value), ``decay``
    (the same over the last fifth of the judged path), ``judged_path`` [m] (where the speed is
    at least ``v_min`` [m/s]), ``turn`` [rad] (angle between the initial velocity and the
    velocity at the end of the judged path), ``reason``."""

    dof: int
    t: np.ndarray = field(repr=False)
    path: np.ndarray = field(repr=False)
    position: np.ndarray = field(repr=False)
    alpha: np.ndarray = field(repr=False)
    q: np.ndarray = field(repr=False)
    speed: np.ndarray = field(repr=False)
    depth: np.ndarray = field(repr=False)
    lateral: np.ndarray = field(repr=False)
    states: np.ndarray = field(repr=False)
    verdict: str
    capsized: bool
    final_speed: float
    max_alpha: float
    growth: float
    decay: float
    judged_path: float
    turn: float
    reason: str
    v_min: float
    n_rhs: int
    n_jac: int
    wall_time: float

    @property
    def final_depth(self) -> float:
        return float(self.depth[-1])

    def to_dict(self) -> dict:
        """The scalar results as plain data (:meth:`summary`; the arrays are attributes)."""
        return self.summary()

    def summary(self) -> dict:
        """JSON-ready scalars (SI, angles in rad and deg)."""
        return {"dof": self.dof, "depth": self.final_depth, "final_speed": self.final_speed,
                "max_alpha": self.max_alpha, "max_alpha_deg": math.degrees(self.max_alpha),
                "capsized": self.capsized, "verdict": self.verdict, "growth": self.growth,
                "decay": self.decay,
                "lateral": float(self.lateral[-1]), "path": float(self.path[-1]),
                "time": float(self.t[-1]), "judged_path": self.judged_path,
                "v_min": self.v_min,
                "path_turn_deg": math.degrees(self.turn),
                "reason": self.reason, "rhs_evaluations": self.n_rhs,
                "jacobian_evaluations": self.n_jac,
                "wall_time": self.wall_time}


def simulate(body, medium, mass_props, V0: float, alpha0: float = 0.0, omega0: float = 0.0,
             dof: int = 3, chi: float = 0.0, v_stop: float | None = None,
             v_min: float | None = None, max_path: float | None = None,
             rtol: float = 1e-8, atol: float = 1e-9, depth_H: float | None = None,
             depth_loss: float | None = None, res: Resolution = DEFAULT_RESOLUTION,
             jit: bool = True, progress: bool = False, n_out: int = 4000,
             mesh=None, rules: VerdictRules = RULES) -> Trajectory:
    """Integrate the motion from speed ``V0`` [m/s], angle of attack ``alpha0`` [rad] and pitch
    rate ``omega0`` [rad/s] (planar state of theory section 1; for ``dof=6`` in the plane at
    roll ``chi`` [rad]) until rest, capsizing or ``max_path`` [m], and classify it.

    ``v_stop`` [m/s] (default ``max(0.2, 1e-3 V0)``) ends the motion; ``v_min`` [m/s] bounds
    the judged path (default :func:`limstab.models.stability.default_v_min`, the lower bound
    of the speed-range criterion: ``sqrt(C1 S / (0.1 Y_a))``, at most ``V0/2``); ``depth_H``
    [m] is the rectilinear depth for the depth-loss test (skipped if None). ``rtol``/``atol``
    are the integrator's tolerances on the scaled state (lengths / L, velocities / V0,
    angles). ``progress`` prints the speed and the path to stderr as the integration goes.
    ``mesh`` (a :class:`limstab.models.mesh.TriMesh` of the body) replaces the patch loads by
    the element-by-element mesh loads: the second route, second-order accurate in the element
    size and much slower (tests only). ``rules``: the verdict's thresholds (``depth_loss``, if
    given, replaces ``rules.depth_loss``).

    Three steps: :func:`initial_state`, :func:`integrate`, :func:`classify`.
    """
    V0 = check_finite("motion.velocity", V0, 0.0, None, lo_open=True)
    alpha0 = check_finite("motion.alpha", alpha0, -math.pi / 2, math.pi / 2, True, True)
    omega0 = check_finite("motion.omega", omega0)
    if dof not in (3, 6):
        raise InputError(f"simulate.dof = {dof!r} must be 3 or 6")
    if depth_loss is not None:
        rules = replace(rules, depth_loss=depth_loss)
    L = float(body.length)
    v_stop = max(0.2, 1e-3 * V0) if v_stop is None else check_finite(
        "simulate.v_stop", v_stop, 0.0, V0, lo_open=True, hi_open=True)
    if v_min is None:  # the one default, shared with the speed-range criterion
        v_min = default_v_min(body, medium, mass_props, V0)
    v_min = check_finite("simulate.v_min", v_min, 0.0, V0, hi_open=True)
    max_path = 1e4 * L if max_path is None else check_finite("simulate.max_path", max_path,
                                                             0.0, None, lo_open=True)
    X0, scale = initial_state(dof, L, V0, alpha0, omega0, chi)
    run = integrate(body, medium, mass_props, X0, scale, v_stop, max_path, rtol, atol, res,
                    jit, progress, mesh)
    kin = kinematics(run, X0, L, n_out)
    verdict = classify(kin, L, float(body.beta), alpha0, v_min, depth_H, run.capsize_event,
                       rules)
    reason = verdict.reason
    if not run.reached_event and verdict.verdict != "capsized":
        reason += f"; stopped at the time limit (path limit {max_path:g} m at v_stop)"
    return Trajectory(dof=dof, t=kin.t, path=kin.path, position=kin.position, alpha=kin.alpha,
                      q=kin.q, speed=kin.speed, depth=kin.depth, lateral=kin.lateral,
                      states=kin.states, verdict=verdict.verdict,
                      capsized=verdict.verdict == "capsized",
                      final_speed=float(kin.speed[-1]),
                      max_alpha=float(np.max(np.abs(kin.alpha))), growth=verdict.growth,
                      decay=verdict.decay, judged_path=verdict.judged_path, turn=verdict.turn,
                      reason=reason, v_min=float(v_min), n_rhs=run.n_rhs, n_jac=run.n_jac,
                      wall_time=run.wall_time)


def initial_state(dof: int, L: float, V0: float, alpha0: float, omega0: float,
                  chi: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """``(X0, scale)``: the state at the start (SI) and the scale of each component (lengths
    ``L``, velocities ``V0``, rates ``V0/L``; the integrator works on ``X / scale``).

    Planar (theory section 1): ``X = (x, y, theta, u, v, omega)``, body-axis velocity of C
    ``U_c = -V0 (cos alpha0, sin alpha0)``. Spatial: ``X = (r, quaternion, U_c, Omega)`` with
    the angle of attack in the plane at roll ``chi`` [rad] and the pitch rate about that
    plane's normal.
    """
    if dof == 3:
        X0 = np.array([0, 0, 0, -V0 * math.cos(alpha0), -V0 * math.sin(alpha0), omega0])
        return X0, np.array([L, L, 1.0, V0, V0, V0 / L])
    ey = np.array([0, math.cos(chi), math.sin(chi)])
    ez = np.cross([1.0, 0, 0], ey)
    U0 = -V0 * (np.array([math.cos(alpha0), 0, 0]) + math.sin(alpha0) * ey)
    X0 = np.r_[np.zeros(3), 1.0, 0, 0, 0, U0, omega0 * ez]
    return X0, np.r_[np.full(3, L), np.ones(4), np.full(3, V0), np.full(3, V0 / L)]


@dataclass(frozen=True)
class Integration:
    """What :func:`integrate` returns: the dense solution ``sol`` of ``solve_ivp`` (scaled
    state, time in units of ``L/V0``), the ``scale``, the time unit ``T`` [s], whether it ended
    on the stop or capsize event, the counts of right-hand-side and Jacobian evaluations and
    the wall time [s]."""

    sol: object = field(repr=False)
    scale: np.ndarray = field(repr=False)
    T: float
    reached_event: bool
    capsize_event: bool
    n_rhs: int
    n_jac: int
    wall_time: float


def _rhs_functions(body, medium, dof: int, res: Resolution, jit: bool, mesh):
    """The right-hand side and its Jacobian: compiled and cached on disk (looked up by key,
    no graph built on a hit), or in the virtual machine for the mesh route."""
    build = planar_rhs if dof == 3 else spatial_rhs
    if not (jit and mesh is None):
        f = build(body, medium.friction, res, mesh=mesh)
        return f, rhs_jacobian(f)
    name = build.__name__
    # the right-hand side: -O1 at once, -O3 in the background for the next runs (a finned
    # body's planar one: gcc 17.6 s at -O1 against 27.2 s at -O3, 85 s on a loaded machine;
    # the -O3 code is about 20 % faster, 2.5-3.5 against 3.0-4.4 ms a call, alternated;
    # measured 2026-12-17)
    f = compiled_upgraded(compile_key(name, body, medium.friction, res),
                          lambda: build(body, medium.friction, res), now="-O1", later="-O3")
    # the Jacobian is needed a few dozen times a run: -O0 compiles it 4x faster than -O1
    # (spatial, 4 fins: 42 s instead of 186 s), but runs 1.6-5x slower (planar: 4 fins 114
    # against 69 ms a call, the cone 22 against 4 ms), most of a run's compiled time: -O0 at
    # once, -O1 in the background for the next runs
    fjac = compiled_upgraded(compile_key(f"{name}_jac", body, medium.friction, res),
                             lambda: rhs_jacobian(build(body, medium.friction, res)))
    return f, fjac


def integrate(body, medium, mass_props, X0, scale, v_stop: float, max_path: float,
              rtol: float = 1e-8, atol: float = 1e-9, res: Resolution = DEFAULT_RESOLUTION,
              jit: bool = True, progress: bool = False, mesh=None) -> Integration:
    """Integrate from ``X0`` (LSODA with the CasADi Jacobian, module docstring) until the
    speed falls to ``v_stop`` [m/s], ``|alpha|`` reaches 90 deg, or the time of ``max_path``
    [m] at ``v_stop``. Raises :class:`IntegrationError` if LSODA fails."""
    dof = 3 if len(X0) == 6 else 6
    L, V0 = float(scale[0]), float(scale[-1] * scale[0])
    T = L / V0
    f, fjac = _rhs_functions(body, medium, dof, res, jit, mesh)
    inertia = mass_props.J if dof == 3 else np.asarray(mass_props.inertia, float)
    args = (body.params(), mass_props.x_c, medium.params(), mass_props.mass, inertia)
    f_of, jac_of = bound_call(f, *args), bound_call(fjac, *args)  # ~1 us a call, not ~50 us
    count = [0, 0]
    last = [time.perf_counter()]
    vel = slice(3, 5) if dof == 3 else slice(7, 10)

    def speed_of(Y):
        return float(np.linalg.norm(Y[vel])) * V0

    def show(tau, Y):
        now = time.perf_counter()
        if now - last[0] > 0.5:
            last[0] = now
            print(f"\r  simulate: V = {speed_of(Y):8.2f} m/s, t = {tau * T:.4g} s, "
                  f"{count[0]} load evaluations", end="", file=sys.stderr, flush=True)

    def rhs(tau, Y):
        count[0] += 1
        if progress and count[0] % 64 == 0:
            show(tau, Y)
        return f_of(Y * scale).ravel() * (T / scale)

    def jac(tau, Y):
        count[1] += 1
        return jac_of(Y * scale) * (T / scale)[:, None] * scale[None, :]

    def ev_stop(tau, Y):
        return speed_of(Y) - v_stop
    ev_stop.terminal, ev_stop.direction = True, -1

    def ev_capsize(tau, Y):
        Uv = Y[vel]
        return math.atan2(float(np.linalg.norm(Uv[1:])), -float(Uv[0])) - math.pi / 2
    ev_capsize.terminal, ev_capsize.direction = True, 1

    Uv0 = X0[vel]
    lat = -float(Uv0[1]) if dof == 3 else float(np.linalg.norm(Uv0[1:]))  # signed if planar
    a0 = math.degrees(math.atan2(lat, -float(Uv0[0])))
    t0 = time.perf_counter()
    try:
        # the time to rest is below V0 m / (C1 S) + (path limit) / v_stop; the events end it
        tau_max = max_path / L * V0 / v_stop
        sol = solve_ivp(rhs, (0.0, tau_max), X0 / scale, method="LSODA", rtol=rtol,
                        atol=atol, jac=jac, events=(ev_stop, ev_capsize), dense_output=True)
    except (ArithmeticError, RuntimeError, ValueError) as e:
        raise IntegrationError(f"simulate: LSODA failed ({e}) from V0 = {V0:g} m/s, alpha0 = "
                               f"{a0:g} deg; {_WHAT_TO_CHANGE}") from e
    if sol.status < 0:
        raise IntegrationError(f"simulate: LSODA stopped at t = {sol.t[-1] * T:.4g} s: "
                               f"{sol.message}; {_WHAT_TO_CHANGE}")
    wall = time.perf_counter() - t0
    if progress:
        print(file=sys.stderr)
    return Integration(sol=sol, scale=scale, T=T, reached_event=sol.status == 1,
                       capsize_event=len(sol.t_events[1]) > 0, n_rhs=count[0],
                       n_jac=count[1], wall_time=wall)


@dataclass(frozen=True)
class Kinematics:
    """The motion on the output grid: ``t`` [s], ``states`` (SI), ``position`` (n x 3) [m]
    of C, ``speed`` [m/s], ``alpha`` [rad], ``q = omega L / V``, ``velocity`` (n x 3, inertial)
    [m/s], ``depth`` and ``lateral`` [m] along and across the initial velocity ``e_d``, and
    the arc length ``path`` [m]."""

    t: np.ndarray
    states: np.ndarray
    position: np.ndarray
    speed: np.ndarray
    alpha: np.ndarray
    q: np.ndarray
    velocity: np.ndarray
    e_d: np.ndarray
    depth: np.ndarray
    lateral: np.ndarray
    path: np.ndarray


def kinematics(run: Integration, X0, L: float, n_out: int = 4000) -> Kinematics:
    """Sample the dense solution on a grid uniform in time (``n_out`` points, plus the
    integrator's own steps, which are dense where the perturbation is) and derive the
    kinematics in the inertial frame (origin at the start)."""
    scale, T, sol = run.scale, run.T, run.sol
    tau = np.unique(np.r_[np.linspace(0, sol.t[-1], n_out), sol.t])
    X = sol.sol(tau).T * scale
    t = tau * T
    if len(X0) == 6:
        pos = np.c_[X[:, 0], X[:, 1], np.zeros(len(t))]
        u, v, w = X[:, 3], X[:, 4], X[:, 5]
        speed = np.hypot(u, v)
        alpha = np.arctan2(-v, -u)
        qq = w * L / speed
        inertial_v0 = np.array([X0[3], X0[4], 0.0])
        c, sn = np.cos(X[:, 2]), np.sin(X[:, 2])
        vel_i = np.c_[u * c - v * sn, u * sn + v * c, np.zeros(len(t))]
    else:
        pos = X[:, 0:3]
        U = X[:, 7:10]
        speed = np.linalg.norm(U, axis=1)
        alpha = np.arctan2(np.linalg.norm(U[:, 1:], axis=1), -U[:, 0])
        qq = np.linalg.norm(X[:, 11:13], axis=1) * L / speed
        inertial_v0 = quat_matrix(X0[3:7]) @ X0[7:10]
        vel_i = np.array([quat_matrix(X[i, 3:7]) @ U[i] for i in range(len(t))])
    e_d = inertial_v0 / np.linalg.norm(inertial_v0)
    depth = pos @ e_d
    lateral = np.linalg.norm(pos - np.outer(depth, e_d), axis=1)
    ds = np.hypot(np.diff(pos[:, 0]), np.hypot(np.diff(pos[:, 1]), np.diff(pos[:, 2])))
    return Kinematics(t=t, states=X, position=pos, speed=speed, alpha=alpha, q=qq,
                      velocity=vel_i, e_d=e_d, depth=depth, lateral=lateral,
                      path=np.r_[0.0, np.cumsum(ds)])


def classify(kin: Kinematics, L: float, beta: float, alpha0: float, v_min: float,
             depth_H: float | None = None, capsize_event: bool = False,
             rules: VerdictRules = RULES) -> Verdict:
    """The verdict of a motion (module docstring), judged where the speed is at least
    ``v_min`` [m/s]; ``L`` [m], ``beta`` [rad] (the settling angle of an unstable slender
    body), ``alpha0`` [rad]; ``depth_H`` [m] the rectilinear depth (None: no depth test)."""
    alpha, path, depth = kin.alpha, kin.path, kin.depth
    capsized = bool(capsize_event or np.max(np.abs(alpha)) > math.pi / 2)
    n_j = max(int(np.count_nonzero(kin.speed >= v_min)), 2)
    s_j = float(path[n_j - 1])
    a, s = np.abs(alpha[:n_j]), path[:n_j]
    head = s <= rules.head_lengths * L
    seen = max(float(np.max(a[head])), abs(alpha0))
    a0 = max(seen, rules.alpha_floor)
    growth = float(np.max(a[~head])) / a0 if np.any(~head) else 1.0
    tail = s >= (1 - rules.tail_share) * s_j
    decay = float(np.max(a[tail])) / a0 if np.any(tail) else 1.0
    decay_max = rules.decay * min(a0, beta) / a0
    vj = kin.velocity[:n_j] / np.linalg.norm(kin.velocity[:n_j], axis=1)[:, None]
    turn = float(np.max(np.arccos(np.clip(vj @ kin.e_d, -1.0, 1.0))))
    turn_max = rules.turn_limit(alpha0)
    if capsized:
        return Verdict("capsized", growth, decay, s_j, turn, "|alpha| exceeded 90 deg")
    # a stable body's path turns by up to turn_max while it aligns: allow for it
    lost = depth_H is not None and \
        depth[-1] < (1 - rules.depth_loss) * math.cos(min(turn_max, math.pi / 2)) * depth_H
    # a motion that starts below the floor has nothing but round-off to decay: growth judges it
    undamped = decay > decay_max and seen >= rules.alpha_floor
    unstable = growth > rules.growth_max or lost or turn > turn_max or undamped
    reasons = [f"max |alpha| x{growth:.3g} of its first-body-length value over the judged "
               f"path ({s_j:.4g} m, V >= {v_min:g} m/s)",
               f"x{decay:.3g} over its last fifth (limit {decay_max:.3g})"
               if seen >= rules.alpha_floor else
               "decay not judged (it started below the round-off floor)",
               f"the path turned by {math.degrees(turn):.3g} deg "
               f"(limit {math.degrees(turn_max):.3g} deg)"]
    if depth_H is not None:
        reasons.append(f"depth {depth[-1]:.4g} m = {depth[-1] / depth_H:.4f} H")
    return Verdict("unstable" if unstable else "stable", growth, decay, s_j, turn,
                   "; ".join(reasons))


def identified_eigenvalues(traj: Trajectory, length: float, s_range: tuple) -> np.ndarray:
    """Eigenvalues per unit ``sbar`` of the linear map fitted to the simulated ``(alpha, q)``
    on ``sbar in s_range`` (least squares ``z_{k+1} = Phi z_k`` on a uniform grid,
    ``lambda = log(eig(Phi)) / dsbar``): the simulation's second route to ``eig(A)``."""
    sb = traj.path / length
    grid = np.linspace(s_range[0], s_range[1], 400)
    z = np.vstack([np.interp(grid, sb, traj.alpha), np.interp(grid, sb, traj.q)])
    Z0, Z1 = z[:, :-1], z[:, 1:]
    Phi = Z1 @ np.linalg.pinv(Z0)
    mu = np.linalg.eigvals(Phi).astype(complex)
    lam = np.log(mu) / (grid[1] - grid[0])
    return lam[np.argsort(-lam.real)]
