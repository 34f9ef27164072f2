"""Case files: TOML -> a validated, frozen :class:`Case` (medium, body, mass, motion).

Every check of a case file lives here, and every message names the parameter as
``table.key`` with its value and the allowed range (:class:`models.medium.InputError`).
A case that loads is complete: the analysis and the mesh export cannot fail on its input.

Format (SI units, angles in degrees at this interface, radians inside the code)::

    [medium]  preset = "clay" | "soft_clay" | "concrete"     (keys next to it override fields)
              concrete by its strength: fc [Pa], density [kg/m^3], strength_law =
              "frew1998" (default) | "forrestal1994" (A1 = density, C1 = S(fc) fc)
              or A1 [kg/m^3], C1 [Pa] (default 0)
              or the clay formula rho0 [kg/m^3], mu [Pa], tau_s [Pa] (seed (1.3))
              friction = "none" | "constant" | "coulomb" | "mixed" | "binomial"
              k [-], tau0 [Pa], tau_s [Pa] ; binomial: A2 [kg/m^3], C2 [Pa]
              (sigma_tau = A2 (U.n)^2 + C2) ; name (a label)
    [body]    kind = "cone" | "finned" | "skirt" | "projectile" ; length [m]
              beta_deg (omit it to use the optimum angle) ; criterion = "drag" | "depth"
              finned: fins, fin_vertex [m], fin_gamma_deg, fin_phase_deg (default 0)
              skirt: skirt_start [m], base_area [m^2]
              projectile (a nose on a cylindrical shank; no beta_deg): diameter [m],
              nose = "ogive" | "hemisphere" | "cone" | "flat" | "profile", crh [-] (ogive;
              with nose_length [m] a secant ogive), nose_length [m] (cone),
              profile = [[x, r], ...] [m] (the nose meridian from the vertex to r = d/2)
    [mass]    mass [kg] or density [kg/m^3] ; optional x_c [m], J [kg m^2], J_x [kg m^2]
    [motion]  velocity [m/s] ; alpha_deg (default 0) ; omega [rad/s] (pitch rate, default 0)
    [simulation]  (optional; the Cauchy problem of ``limstab simulate``)
              alpha0_deg [deg] initial angle of attack (default 0.5: a small perturbation of
              rectilinear motion at motion.velocity) ; omega0 [rad/s] (default 0) ;
              dof = 3 | 6 (default 3) ; roll_deg (plane of a 6-DOF motion, default 0) ;
              v_stop [m/s] (rest, default max(0.2, 1e-3 V)) ;
              v_min [m/s] (lower bound of the judged path and of the speed-range criterion,
              default sqrt(10 C1 S / Y_a))

Unknown tables and keys, keys that have no effect (``fins`` on a cone, ``tau0`` with Coulomb
friction, ``criterion`` next to ``beta_deg``), wrong types, NaN/inf and out-of-range values are
errors. Without ``beta_deg`` the half-angle is
``models.optimum.optimum_angle(criterion, velocity, medium)`` (theory section 3).

>>> case = loads_case('''
... [medium]
... preset = "clay"
... [body]
... kind = "cone"
... length = 1.0
... beta_deg = 5.0
... [mass]
... density = 7850.0
... [motion]
... velocity = 300.0
... ''')
>>> case.body.kind, round(case.mass_properties().mass, 3)
('cone', 62.922)
"""

from __future__ import annotations

import difflib
import math
import sys
from dataclasses import dataclass, field, replace
from pathlib import Path

from limstab.models import optimum
from limstab.models.bodies import Cone, FinnedBody, MassProperties, Projectile, SkirtCone
from limstab.models.bodies.cone import cone_base_area
from limstab.models.bodies.projectile import NOSES
from limstab.models.medium import (
    FRICTION_MODELS,
    FRICTION_PARAMS,
    PRESETS,
    STRENGTH_LAWS,
    InputError,
    Medium,
    check_finite,
    clay,
    concrete,
    preset,
)

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - python 3.10
    import tomli as tomllib

__all__ = ["Case", "MassSpec", "Motion", "SimulationSpec", "load_case", "loads_case", "parse_case",
           "default_case_text", "DEFAULT_CASE", "load_penetration_case", "loads_penetration_case"]

KINDS = ("cone", "finned", "skirt", "projectile")
CRITERIA = optimum.CRITERIA
DEFAULT_CASE = "default.toml"  # in design/cases/, shipped as package data

# Keys of each table. Which of them may appear together is decided below.
_MEDIUM_KEYS = ("preset", "name", "A1", "C1", "friction", "k", "tau0", "tau_s", "A2", "C2",
                "rho0", "mu", "fc", "density", "strength_law", "young_s", "young_target")
_BODY_COMMON = ("kind", "length", "beta_deg", "criterion")
_BODY_KEYS = {
    "cone": _BODY_COMMON,
    "finned": _BODY_COMMON + ("fins", "fin_vertex", "fin_gamma_deg", "fin_phase_deg"),
    "skirt": _BODY_COMMON + ("skirt_start", "base_area"),
    "projectile": ("kind", "length", "diameter", "nose", "crh", "nose_length", "profile"),
}
_MASS_KEYS = ("mass", "density", "x_c", "J", "J_x")
_MOTION_KEYS = ("velocity", "alpha_deg", "omega")
_SIMULATION_KEYS = ("alpha0_deg", "omega0", "dof", "roll_deg", "v_stop", "v_min")
OPTIONAL_TABLES = ("simulation",)
TABLES = {
    "medium": _MEDIUM_KEYS,
    "body": tuple(dict.fromkeys(k for keys in _BODY_KEYS.values() for k in keys)),
    "mass": _MASS_KEYS,
    "motion": _MOTION_KEYS,
    "simulation": _SIMULATION_KEYS,
}

# Friction stress parameters each friction model uses (theory section 2).
_FRICTION_PARAMS = FRICTION_PARAMS


# -- the case -----------------------------------------------------------------------------------

@dataclass(frozen=True)
class MassSpec:
    """The ``[mass]`` table: exactly one of ``mass`` [kg] / ``density`` [kg/m^3]; optional
    inhomogeneous overrides ``x_c`` [m] from the vertex, ``J``, ``J_x`` [kg m^2] about C."""

    mass: float | None = None
    density: float | None = None
    x_c: float | None = None
    J: float | None = None
    J_x: float | None = None

    def kwargs(self) -> dict:
        """Keyword arguments of ``body.mass_properties``."""
        return {"mass": self.mass, "density": self.density, "x_c": self.x_c, "J": self.J,
                "J_x": self.J_x}


@dataclass(frozen=True)
class Motion:
    """The ``[motion]`` table in SI: speed ``velocity`` [m/s] > 0, angle of attack ``alpha``
    [rad], pitch rate ``omega`` [rad/s]; planar state of theory section 1."""

    velocity: float
    alpha: float = 0.0
    omega: float = 0.0


@dataclass(frozen=True)
class SimulationSpec:
    """The optional ``[simulation]`` table in SI: initial ``alpha0`` [rad] and ``omega0``
    [rad/s] of the Cauchy problem (speed ``motion.velocity``), ``dof`` 3 or 6, ``roll`` [rad]
    of the plane of a 6-DOF motion, ``v_stop`` and ``v_min`` [m/s] or None (defaults of
    :func:`models.simulation.simulate`)."""

    alpha0: float = math.radians(0.5)
    omega0: float = 0.0
    dof: int = 3
    roll: float = 0.0
    v_stop: float | None = None
    v_min: float | None = None


@dataclass(frozen=True)
class YoungSpec:
    """Young's empirical reference for a medium (``young_s``, ``young_target``): the S-number
    ``S`` [-] and the ``target`` material (:data:`limstab.models.young.TARGETS`)."""

    S: float
    target: str

    def to_dict(self) -> dict:
        return {"S": self.S, "target": self.target}


@dataclass(frozen=True)
class Case:
    """A validated case. ``body`` is a :class:`~models.bodies.Cone`,
    :class:`~models.bodies.FinnedBody` or :class:`~models.bodies.SkirtCone` (half-angle in
    radians, given or optimum); ``beta_source`` says which (``"given"``, ``"optimum (drag)"``,
    ``"optimum (depth)"``); ``source`` is the file it came from."""

    medium: Medium
    body: Cone | FinnedBody | SkirtCone
    mass: MassSpec
    motion: Motion
    beta_source: str = "given"
    source: str = "<string>"
    simulation: SimulationSpec = SimulationSpec()
    young: YoungSpec | None = None

    def mass_properties(self) -> MassProperties:
        """The body's mass properties for the ``[mass]`` table (validated at load time)."""
        return self.body.mass_properties(**self.mass.kwargs())


# -- reading ------------------------------------------------------------------------------------

def default_case_text() -> str:
    """The text of the embedded default case ``design/cases/default.toml``."""
    from importlib.resources import files

    return (files("limstab.design.cases") / DEFAULT_CASE).read_text(encoding="utf-8")


def load_case(path: str | Path | None = None) -> Case:
    """Read and validate a case file; ``None`` gives the embedded default case.

    Raises
    ------
    InputError
        Missing or unreadable file, TOML syntax error, or any invalid parameter.
    """
    if path is None:
        return loads_case(default_case_text(), source=f"<embedded {DEFAULT_CASE}>")
    return loads_case(_read_case_text(path), source=str(path))


def _read_case_text(path: str | Path) -> str:
    """The UTF-8 text of a case file; every failure is a one-line :class:`InputError`."""
    p = Path(path)
    try:
        return p.read_bytes().decode("utf-8")
    except FileNotFoundError:
        raise InputError(f"case file {str(p)!r} does not exist") from None
    except IsADirectoryError:
        raise InputError(f"case file {str(p)!r} is a directory, not a TOML file") from None
    except UnicodeDecodeError as e:
        raise InputError(f"case file {str(p)!r} is not UTF-8 text ({e.reason})") from None
    except OSError as e:
        raise InputError(f"cannot read case file {str(p)!r}: {e.strerror or e}") from None


def _parse_toml(text: str, source: str) -> dict:
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise InputError(f"{source}: TOML syntax error: {e}") from None


def loads_case(text: str, source: str = "<string>") -> Case:
    """Parse and validate the text of a case file (see the module docstring)."""
    return parse_case(_parse_toml(text, source), source=source)


def parse_case(data: dict, source: str = "<dict>") -> Case:
    """Validate a parsed case (a dict of tables) and build the :class:`Case`."""
    if not isinstance(data, dict):
        raise InputError(f"a case must be a table of tables, got {type(data).__name__}")
    for name in data:
        if name not in TABLES:
            raise InputError(f"unknown table [{name}]; allowed tables: "
                             + ", ".join(f"[{t}]" for t in TABLES))
    tables = {}
    for name in TABLES:
        t = data.get(name)
        if t is None and name in OPTIONAL_TABLES:
            t = {}
        if t is None:
            raise InputError(f"table [{name}] is missing; it takes the keys "
                             + ", ".join(TABLES[name]))
        if not isinstance(t, dict):
            raise InputError(f"{name} must be a table [{name}], got {t!r}")
        if name != "body":  # the body's keys depend on body.kind: checked in _body
            _check_keys(name, t, TABLES[name])
        tables[name] = t
    medium = _medium(tables["medium"])
    motion = _motion(tables["motion"])
    body, beta_source = _body(tables["body"], medium, motion)
    mass = _mass(tables["mass"])
    body.mass_properties(**mass.kwargs())  # x_c within the body, exactly one of mass/density
    simulation = _simulation(tables["simulation"], motion)
    return Case(medium=medium, body=body, mass=mass, motion=motion, beta_source=beta_source,
                source=source, simulation=simulation, young=_young("medium", tables["medium"]))


# -- value checks -------------------------------------------------------------------------------

def _check_keys(table: str, t: dict, allowed, why: str = "") -> None:
    for key in t:
        if key not in allowed:
            close = difflib.get_close_matches(str(key), allowed, n=1)
            hint = f" (did you mean {table}.{close[0]}?)" if close else ""
            raise InputError(f"unknown key {table}.{key}{why}{hint}; allowed keys: "
                             + ", ".join(allowed))


def _number(table: str, t: dict, key: str, lo=None, hi=None, lo_open=False, hi_open=False,
            default=None, unit: str = ""):
    """``t[key]`` as a float in the range, or ``default`` when the key is absent."""
    name = f"{table}.{key}"
    if key not in t:
        return default
    v = t[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise InputError(f"{name} = {v!r} must be a number{unit}")
    if hi is None:
        hi_open = True
    return check_finite(name, v, lo, hi, lo_open, hi_open)


def _choice(table: str, t: dict, key: str, allowed, default=None):
    name = f"{table}.{key}"
    if key not in t:
        return default
    v = t[key]
    if v not in allowed or not isinstance(v, str):
        raise InputError(f"{name} = {v!r} is unknown; allowed: "
                         + ", ".join(repr(a) for a in allowed))
    return v


def _text(table: str, t: dict, key: str, default: str) -> str:
    v = t.get(key, default)
    if not isinstance(v, str) or not v.strip():
        raise InputError(f"{table}.{key} = {v!r} must be a non-empty string")
    return v


# -- tables -------------------------------------------------------------------------------------

def _medium(t: dict) -> Medium:
    """``[medium]``: a preset with overrides, ``A1``/``C1`` directly, or the clay formula."""
    name_p = _choice("medium", t, "preset", tuple(PRESETS))
    num = {
        "A1": _number("medium", t, "A1", 0.0, None, lo_open=True, unit=" [kg/m^3]"),
        "C1": _number("medium", t, "C1", 0.0, unit=" [Pa]"),
        "k": _number("medium", t, "k", 0.0, 5.0, unit=" [-]"),
        "tau0": _number("medium", t, "tau0", 0.0, unit=" [Pa]"),
        "tau_s": _number("medium", t, "tau_s", 0.0, None, lo_open=True, unit=" [Pa]"),
        "A2": _number("medium", t, "A2", 0.0, unit=" [kg/m^3]"),
        "C2": _number("medium", t, "C2", 0.0, unit=" [Pa]"),
        "rho0": _number("medium", t, "rho0", 0.0, None, lo_open=True, unit=" [kg/m^3]"),
        "mu": _number("medium", t, "mu", 0.0, None, lo_open=True, unit=" [Pa]"),
    }
    friction = _choice("medium", t, "friction", FRICTION_MODELS)
    strength = _concrete_strength(t, name_p)
    given = {k for k, v in num.items() if v is not None}
    formula = given & {"rho0", "mu"}
    direct = given & {"A1", "C1"}

    if name_p is not None:
        if formula:
            key = sorted(formula)[0]
            raise InputError(
                f"medium.{key} enters only the clay formula (rho0, mu, tau_s without a preset); "
                f"with medium.preset = {name_p!r} override medium.A1 / medium.C1 instead")
        base = preset(name_p) if strength is None else strength
        supplied = set(_FRICTION_PARAMS[base.friction])
        label = name_p if strength is None else strength.name
    elif formula:
        if direct:
            key = sorted(direct)[0]
            raise InputError(
                f"medium.{key} conflicts with the clay formula (medium.rho0, medium.mu, "
                "medium.tau_s give A1 = 3 rho0/2 and C1 = 4 tau_s (1 + ln(mu/tau_s))/3); "
                "give one or the other")
        for key in ("rho0", "mu", "tau_s"):
            if num[key] is None:
                raise InputError(f"medium.{key} is missing: the clay formula needs medium.rho0 "
                                 "[kg/m^3], medium.mu [Pa] and medium.tau_s [Pa]")
        if num["mu"] <= num["tau_s"]:
            raise InputError(f"medium.mu = {num['mu']:g} is out of range; allowed range "
                             f"(tau_s, inf) = ({num['tau_s']:g}, inf) Pa")
        base = clay(num["rho0"], num["mu"], num["tau_s"], friction=friction or "mixed",
                    k=num["k"] if num["k"] is not None else 0.1, name="clay formula")
        supplied = {"k", "tau_s"}  # the formula's defaults: k = 0.1; tau_s enters C1
        given -= {"rho0", "mu", "tau_s", "k"}
        label = "clay formula"
    elif "A1" in given:
        base = Medium(A1=num["A1"])
        supplied = set()
        label = "custom"
    else:
        raise InputError(
            "medium: give medium.preset (" + ", ".join(repr(p) for p in PRESETS) + "), or "
            "medium.A1 [kg/m^3] (and medium.C1 [Pa]), or the clay formula medium.rho0, "
            "medium.mu, medium.tau_s")

    fr = friction or base.friction
    used = _FRICTION_PARAMS[fr]
    for key in ("k", "tau0", "tau_s", "A2", "C2"):
        if num[key] is not None and key not in used and not (formula and key == "tau_s"):
            users = [f for f, ps in _FRICTION_PARAMS.items() if key in ps]
            raise InputError(
                f"medium.{key} = {num[key]:g} has no effect with medium.friction = {fr!r}; it "
                "enters only " + " and ".join(repr(u) for u in users) + " friction")
    for key in used:
        if num[key] is None and key not in supplied:
            raise InputError(f"medium.{key} is missing: medium.friction = {fr!r} needs it")
    overrides = {k: num[k] for k in given if k in ("A1", "C1", "k", "tau0", "tau_s", "A2", "C2")}
    if friction is not None:
        overrides["friction"] = friction
    if name_p is not None and overrides:
        label = f"{name_p} (modified: {', '.join(sorted(overrides))})"
    overrides["name"] = _text("medium", t, "name", label)
    return replace(base, **overrides)


def _young(table: str, t: dict) -> YoungSpec | None:
    """``young_s`` [-] and ``young_target`` of a medium table (the target material defaults
    to "concrete" for ``preset = "concrete"``, else "soil"); None without ``young_s``."""
    from limstab.models.young import TARGETS

    S = _number(table, t, "young_s", 0.0, None, lo_open=True, unit=" [-]")
    target = _choice(table, t, "young_target", TARGETS)
    if S is None:
        if target is not None:
            raise InputError(f"{table}.young_target = {target!r} has no effect without "
                             f"{table}.young_s (Young's S-number of the medium)")
        return None
    return YoungSpec(S=S, target=target or ("concrete" if t.get("preset") == "concrete"
                                            else "soil"))


def _layer_youngs(raw: list) -> tuple:
    """The :class:`YoungSpec` (or None) of each ``[[target.layer]]`` table (validated ones)."""
    return tuple(None if t.get("void") else _young(f"target.layer[{i}]", t)
                 for i, t in enumerate(raw))


def _concrete_strength(t: dict, name_p: str | None) -> Medium | None:
    """``fc`` [Pa], ``density`` [kg/m^3] and ``strength_law`` of ``preset = "concrete"``
    (:func:`limstab.models.medium.concrete`); None where none is given."""
    keys = [k for k in ("fc", "density", "strength_law") if k in t]
    if not keys:
        return None
    if name_p != "concrete":
        raise InputError(f"medium.{keys[0]} enters only preset = 'concrete' (A1 = density, "
                         "C1 = S(fc) fc); with another medium give medium.A1 / medium.C1")
    if "A1" in t or "C1" in t:
        raise InputError(f"medium.{'A1' if 'A1' in t else 'C1'} conflicts with medium.fc / "
                         "medium.density (A1 = density, C1 = S(fc) fc); give one or the other")
    fc = _number("medium", t, "fc", 0.0, None, lo_open=True, default=35.0e6, unit=" [Pa]")
    rho = _number("medium", t, "density", 0.0, None, lo_open=True, default=2300.0,
                  unit=" [kg/m^3]")
    law = _choice("medium", t, "strength_law", tuple(STRENGTH_LAWS), default="frew1998")
    return concrete(fc, rho, law, name=f"concrete fc = {fc / 1e6:g} MPa ({law})")


def _motion(t: dict) -> Motion:
    V = _number("motion", t, "velocity", 0.0, None, lo_open=True, unit=" [m/s]")
    if V is None:
        raise InputError("motion.velocity is missing: give the speed [m/s] > 0")
    a = _number("motion", t, "alpha_deg", -90.0, 90.0, True, True, default=0.0, unit=" [deg]")
    w = _number("motion", t, "omega", default=0.0, unit=" [rad/s]")
    return Motion(velocity=V, alpha=math.radians(a), omega=w)


def _half_angle(t: dict, medium: Medium, motion: Motion):
    """``(beta [rad], source, criterion)`` from ``body.beta_deg`` or ``body.criterion`` (the
    optimum angle at ``motion.velocity``; default ``"drag"``); criterion is None if given."""
    beta_deg = _number("body", t, "beta_deg", 0.0, 90.0, True, True, unit=" [deg]")
    criterion = _choice("body", t, "criterion", CRITERIA)
    if beta_deg is not None:
        if criterion is not None:
            raise InputError(f"body.criterion = {criterion!r} has no effect when body.beta_deg "
                             "is given; omit body.beta_deg to use the optimum angle, or drop "
                             "body.criterion")
        return math.radians(beta_deg), "given", None
    criterion = criterion or "drag"
    try:
        beta = optimum.optimum_angle(criterion, motion.velocity, medium)
    except InputError as e:
        raise InputError(f"body.beta_deg is omitted and {e}") from None
    return beta, f"optimum ({criterion})", criterion


def _body(t: dict, medium: Medium, motion: Motion):
    kind = _choice("body", t, "kind", KINDS)
    if kind is None:
        raise InputError("body.kind is missing; allowed: " + ", ".join(repr(k) for k in KINDS))
    _check_keys("body", t, _BODY_KEYS[kind], why=f" for body.kind = {kind!r}")
    L = _number("body", t, "length", 0.0, None, lo_open=True, unit=" [m]")
    if L is None:
        raise InputError("body.length is missing: give the body length [m] > 0")
    if kind == "projectile":
        return projectile_body(t, L), "given"
    beta, source, _ = _half_angle(t, medium, motion)

    if kind == "cone":
        return Cone(length=L, beta=beta), source
    if kind == "finned":
        fins = t.get("fins")
        if fins is None:
            raise InputError("body.fins is missing: give the number of fins, 0 or 2..64")
        if isinstance(fins, bool) or not isinstance(fins, int):
            raise InputError(f"body.fins = {fins!r} must be an integer, 0 or in [2, 64]")
        xf = _number("body", t, "fin_vertex", 0.0, L, hi_open=True, unit=" [m]")
        if xf is None:
            raise InputError("body.fin_vertex is missing: give x_f [m] in [0, length)")
        g = _number("body", t, "fin_gamma_deg", 0.0, 90.0, True, True, unit=" [deg]")
        if g is None:
            raise InputError("body.fin_gamma_deg is missing: give gamma [deg] in (0, 90)")
        ph = _number("body", t, "fin_phase_deg", default=0.0, unit=" [deg]")
        return FinnedBody(length=L, beta=beta, fins=fins, fin_vertex=xf,
                          fin_gamma=math.radians(g), fin_phase=math.radians(ph)), source
    xs = _number("body", t, "skirt_start", 0.0, L, True, True, unit=" [m]")
    if xs is None:
        raise InputError("body.skirt_start is missing: give x_s [m] in (0, length)")
    S = _number("body", t, "base_area", 0.0, None, lo_open=True, unit=" [m^2]")
    S_oc = float(cone_base_area(beta, L))
    if S is None:
        raise InputError(f"body.base_area is missing: give S [m^2] > pi (L tan beta)^2 = {S_oc:.6g}")
    if S <= S_oc:
        raise InputError(
            f"body.base_area = {S:g} m^2 is out of range: a skirt needs a base larger than the "
            f"nose cone's, allowed range ({S_oc:.6g}, inf) m^2 at beta = "
            f"{math.degrees(beta):.4g} deg, length = {L:g} m")
    return SkirtCone(length=L, beta=beta, skirt_start=xs, base_area_=S), source


def projectile_body(t: dict, L: float) -> Projectile:
    """``[body] kind = "projectile"`` (:class:`~models.bodies.Projectile`): its keys, checked;
    the geometry's own checks name the key and the allowed range."""
    d = _number("body", t, "diameter", 0.0, None, lo_open=True, unit=" [m]")
    if d is None:
        raise InputError("body.diameter is missing: give the shank diameter [m] > 0")
    nose = _choice("body", t, "nose", NOSES, default="ogive")
    crh = _number("body", t, "crh", 0.0, None, lo_open=True, unit=" [-]")
    ln = _number("body", t, "nose_length", 0.0, L, True, True, unit=" [m]")
    profile = t.get("profile")
    if profile is not None:
        if not isinstance(profile, list) or not all(
                isinstance(p, list) and len(p) == 2 and all(
                    isinstance(v, (int, float)) and not isinstance(v, bool) for v in p)
                for p in profile):
            raise InputError(f"body.profile = {profile!r} must be a list of [x, r] pairs of "
                             "numbers [m]")
        profile = tuple(tuple(float(v) for v in p) for p in profile)
    return Projectile(diameter=d, length=L, nose=nose, crh=crh, nose_length=ln, profile=profile)


def _mass(t: dict) -> MassSpec:
    m = _number("mass", t, "mass", 0.0, None, lo_open=True, unit=" [kg]")
    rho = _number("mass", t, "density", 0.0, None, lo_open=True, unit=" [kg/m^3]")
    if (m is None) == (rho is None):
        what = "both are given" if m is not None else "neither is given"
        raise InputError(f"mass.mass / mass.density: give exactly one of mass.mass [kg] or "
                         f"mass.density [kg/m^3] ({what})")
    return MassSpec(
        mass=m, density=rho,
        x_c=_number("mass", t, "x_c", 0.0, None, lo_open=True, unit=" [m]"),
        J=_number("mass", t, "J", 0.0, None, lo_open=True, unit=" [kg m^2]"),
        J_x=_number("mass", t, "J_x", 0.0, None, lo_open=True, unit=" [kg m^2]"))


def _simulation(t: dict, motion: Motion) -> SimulationSpec:
    V = motion.velocity
    a = _number("simulation", t, "alpha0_deg", -90.0, 90.0, True, True, default=0.5,
                unit=" [deg]")
    w = _number("simulation", t, "omega0", default=0.0, unit=" [rad/s]")
    dof = t.get("dof", 3)
    if isinstance(dof, bool) or dof not in (3, 6):
        raise InputError(f"simulation.dof = {dof!r} must be 3 or 6")
    roll = _number("simulation", t, "roll_deg", -360.0, 360.0, default=0.0, unit=" [deg]")
    v_stop = _number("simulation", t, "v_stop", 0.0, V, True, True, unit=" [m/s] (below "
                     "motion.velocity)")
    v_min = _number("simulation", t, "v_min", 0.0, V, False, True, unit=" [m/s] (below "
                    "motion.velocity)")
    return SimulationSpec(alpha0=math.radians(a), omega0=w, dof=int(dof),
                          roll=math.radians(roll), v_stop=v_stop, v_min=v_min)


# -- design cases (limstab design) --------------------------------------------------------------

DESIGN_DEFAULT_CASE = "design_default.toml"
_DESIGN_KEYS = ("mass", "length", "base_area", "fins", "objective", "margin_target",
                "speed_min", "speed_max", "fin_gamma_max_deg", "span_max", "density_min",
                "density_max", "medium_box")
_IMPACT_KEYS = ("velocity", "obliquity_deg", "alpha_deg", "attack_plane_deg", "omega",
                "roll_deg")
_STUDY_KEYS = ("obliquities_deg", "alphas_deg")
_MONTECARLO_KEYS = ("samples", "seed")
_DESIGN_TABLES = {"medium": _MEDIUM_KEYS, "body": ("criterion", "beta_deg"),
                  "motion": ("velocity",), "design": _DESIGN_KEYS,
                  "simulation": _SIMULATION_KEYS, "target": ("layer",),
                  "impact": (*_IMPACT_KEYS, *_STUDY_KEYS), "dispersion": None,
                  "montecarlo": _MONTECARLO_KEYS}
_OPTIONAL_DESIGN_TABLES = ("target", "impact", "dispersion", "montecarlo")


@dataclass(frozen=True)
class MonteCarloSpec:
    """The optional ``[montecarlo]`` table of a design case with ``[dispersion]``: the number
    of ``samples`` of each design's Monte Carlo (default 100) and the ``seed`` (default 0).
    Both designs take the same samples (common random numbers)."""

    samples: int = 100
    seed: int = 0


def _montecarlo(t: dict) -> MonteCarloSpec:
    out = {}
    for key, lo in (("samples", 1), ("seed", 0)):
        v = t.get(key, getattr(MonteCarloSpec, key))
        if isinstance(v, bool) or not isinstance(v, int) or v < lo:
            raise InputError(f"montecarlo.{key} = {v!r} must be an integer >= {lo}")
        out[key] = v
    return MonteCarloSpec(**out)


@dataclass(frozen=True)
class DesignCase:
    """A validated design case: the medium, the design speed ``velocity`` [m/s], the nose
    half-angle ``beta`` [rad] (given, or the optimum by ``criterion`` at ``velocity``), the
    :class:`design.nlp.DesignSpec`, the simulation settings, and the case text."""

    medium: Medium
    velocity: float
    beta: float
    beta_source: str
    criterion: str | None
    spec: object
    simulation: SimulationSpec
    source: str = "<string>"
    text: str = ""
    target: object = None
    impact: object = None
    impact_grid: tuple = (None, None)
    dispersion: dict = field(default_factory=dict)
    montecarlo: MonteCarloSpec = MonteCarloSpec()
    young: YoungSpec | None = None
    target_young: tuple = ()
    """Per layer of ``target``, its :class:`YoungSpec` or None (a case with [impact])."""

    @classmethod
    def create(cls, medium: Medium, velocity: float, spec, beta: float | None = None,
               criterion: str | None = None, simulation: SimulationSpec | None = None,
               source: str = "<script>") -> DesignCase:
        """A design case from Python values, checked as a case file is: the ``medium``, the
        design speed ``velocity`` [m/s], the :class:`limstab.design.nlp.DesignSpec`, and either
        the half-angle ``beta`` [rad] or the ``criterion`` (``"drag"``, the default, or
        ``"depth"``) whose optimum angle at ``velocity`` is taken. The derived fields
        (``beta_source``, ``criterion``) cannot contradict the given ones."""
        if not isinstance(medium, Medium):
            raise InputError(f"medium must be a limstab.models.Medium, got {medium!r}")
        motion = Motion(velocity=check_finite("motion.velocity", velocity, 0.0, None,
                                              lo_open=True))
        body = {"criterion": criterion} if criterion is not None else {}
        if beta is not None:
            body["beta_deg"] = math.degrees(check_finite("body.beta", beta, 0.0, math.pi / 2,
                                                         True, True))
        b, bsrc, crit = _half_angle(body, medium, motion)
        from .nlp import DesignSpec

        if not isinstance(spec, DesignSpec):
            raise InputError(f"spec must be a limstab.design.nlp.DesignSpec, got {spec!r}")
        return cls(medium=medium, velocity=motion.velocity, beta=b, beta_source=bsrc,
                   criterion=crit, spec=spec, simulation=simulation or SimulationSpec(),
                   source=source)


def default_design_case_text() -> str:
    from importlib.resources import files
    return (files("limstab.design.cases") / DESIGN_DEFAULT_CASE).read_text(encoding="utf-8")


def load_design_case(path: str | Path | None = None) -> DesignCase:
    """Read and validate a design case file (``None``: the embedded default design case).

    Tables: ``[medium]`` (as in analysis cases), ``[body]`` (``criterion`` or ``beta_deg``),
    ``[motion]`` (``velocity``), ``[design]`` (``mass``, ``length``, ``base_area`` required;
    ``fins`` (list), ``objective``, ``margin_target``, ``speed_min``, ``speed_max``,
    ``fin_gamma_max_deg`` (default 85), ``span_max``, ``density_min``, ``density_max``),
    optional ``[simulation]``.
    """
    if path is None:
        text, source = default_design_case_text(), f"<embedded {DESIGN_DEFAULT_CASE}>"
    else:
        text, source = _read_case_text(path), str(path)
    data = _parse_toml(text, source)
    return parse_design_case(data, source, text)


def _fin_counts(fins: list) -> tuple:
    """The distinct fin counts in increasing order (left as given if not all integers, for
    :class:`DesignSpec` to reject with its message)."""
    if all(isinstance(n, int) and not isinstance(n, bool) for n in fins):
        return tuple(sorted(set(fins)))
    return tuple(fins)


def _medium_box(t) -> tuple:
    """``[design.medium_box]``: ``A1 = [low, high]`` (and ``C1``, ``k``) as ``((name, low,
    high), ...)``; the value rules are :class:`limstab.design.nlp.DesignSpec`'s."""
    if not isinstance(t, dict):
        raise InputError(f"design.medium_box must be a table [design.medium_box] of [low, high]"
                         f" pairs, got {t!r}")
    out = []
    for name, pair in t.items():
        if (not isinstance(pair, list) or len(pair) != 2
                or any(isinstance(v, bool) or not isinstance(v, (int, float)) for v in pair)):
            raise InputError(f"design.medium_box.{name} = {pair!r} must be [low, high]")
        out.append((name, float(pair[0]), float(pair[1])))
    return tuple(out)


def parse_design_case(data: dict, source: str = "<dict>", text: str = "") -> DesignCase:
    from .nlp import OBJECTIVES, DesignSpec

    for name in data:
        if name not in _DESIGN_TABLES:
            raise InputError(f"unknown table [{name}] in a design case; allowed tables: "
                             + ", ".join(f"[{t}]" for t in _DESIGN_TABLES))
    tables = {}
    for name, keys in _DESIGN_TABLES.items():
        if name in _OPTIONAL_DESIGN_TABLES and name not in data:
            continue
        t = data.get(name, {} if name in ("body", "simulation") else None)
        if t is None:
            raise InputError(f"table [{name}] is missing; it takes the keys " + ", ".join(keys))
        if not isinstance(t, dict):
            raise InputError(f"{name} must be a table [{name}], got {t!r}")
        if keys is not None:  # [dispersion] names parameters: parse_dispersion checks them
            _check_keys(name, t, keys)
        tables[name] = t
    medium = _medium(tables["medium"])
    motion = _motion(tables["motion"])
    b = tables["body"]
    beta, bsrc, criterion = _half_angle(b, medium, motion)
    d = tables["design"]
    req = {}
    for key, unit in (("mass", " [kg]"), ("length", " [m]"), ("base_area", " [m^2]")):
        v = _number("design", d, key, 0.0, None, lo_open=True, unit=unit)
        if v is None:
            raise InputError(f"design.{key} is missing: give it{unit} > 0")
        req[key] = v
    fins = d.get("fins", [3, 4, 6])
    if isinstance(fins, int) and not isinstance(fins, bool):
        fins = [fins]
    if not isinstance(fins, list):
        raise InputError(f"design.fins = {fins!r} must be a list of fin counts in [2, 64]")
    objective = _choice("design", d, "objective", OBJECTIVES, default="margin")
    target = _number("design", d, "margin_target", unit="")
    vmin = _number("design", d, "speed_min", 0.0, None, lo_open=True, unit=" [m/s]")
    vmax = _number("design", d, "speed_max", 0.0, None, lo_open=True, unit=" [m/s]")
    gmax = _number("design", d, "fin_gamma_max_deg", 0.0, 90.0, True, True, default=85.0,
                   unit=" [deg]")
    span_max = _number("design", d, "span_max", 0.0, None, lo_open=True, unit=" [m]")
    rmin = _number("design", d, "density_min", 0.0, None, lo_open=True, unit=" [kg/m^3]")
    rmax = _number("design", d, "density_max", 0.0, None, lo_open=True, unit=" [kg/m^3]")
    box = _medium_box(d.get("medium_box", {}))
    # the value rules across fields (fins, min_span's target, margin_worst's speeds, the
    # density bounds) are DesignSpec's own
    spec = DesignSpec(mass=req["mass"], length=req["length"], base_area=req["base_area"],
                      fins=_fin_counts(fins), objective=objective,
                      margin_target=target, speed_min=vmin, speed_max=vmax,
                      gamma_max=math.radians(gmax), span_max=span_max, density_min=rmin,
                      density_max=rmax, medium_box=box)
    spec.corner_media(medium)  # every corner of the box a valid medium, before any work
    target = impact = None
    grid, target_young = (None, None), ()
    if "impact" in tables:
        from limstab.models.target import Target, half_space

        it = tables["impact"]
        impact = _impact({k: v for k, v in it.items() if k not in _STUDY_KEYS})
        grid = (_angle_list("impact", it, "obliquities_deg"),
                _angle_list("impact", it, "alphas_deg"))
        target = (Target(tuple(_layers(tables["target"].get("layer")))) if "target" in tables
                  else half_space(medium))
        target_young = (_layer_youngs(tables["target"]["layer"]) if "target" in tables
                        else (_young("medium", tables["medium"]),))
    else:
        for name in ("target", "dispersion"):
            if name in tables:
                what = "[[target.layer]]" if name == "target" else "[dispersion]"
                raise InputError(f"{what} without [impact]: give the impact state "
                                 "(impact.velocity, obliquity_deg, alpha_deg, ...)")
    dispersion = {}
    if "dispersion" in tables:
        from .montecarlo.dispersion import parse_dispersion

        dispersion = parse_dispersion(tables["dispersion"], len(target.layers), spec.length,
                                      tuple(la.medium for la in target.layers))
    elif "montecarlo" in tables:
        raise InputError("[montecarlo] without [dispersion]: give the scatter of the inputs "
                         "(e.g. \"impact.velocity\" = { dist = \"normal\", mean = 600.0, "
                         "std = 20.0 })")
    mc = _montecarlo(tables.get("montecarlo", {}))
    case = DesignCase(medium=medium, velocity=motion.velocity, beta=beta, beta_source=bsrc,
                      criterion=criterion, spec=spec,
                      simulation=_simulation(tables["simulation"], motion), source=source,
                      text=text, target=target, impact=impact, impact_grid=grid,
                      dispersion=dispersion, montecarlo=mc,
                      young=_young("medium", tables["medium"]), target_young=target_young)
    if dispersion:
        from .montecarlo.robust_box import robust_spec

        robust_spec(case)  # the robust design's box and speeds, named before any work
    return case


# -- impact cases (limstab penetrate) -----------------------------------------------------------

PENETRATE_DEFAULT_CASE = "penetrate_default.toml"
_LAYER_KEYS = (*_MEDIUM_KEYS, "thickness", "void")
_PENETRATE_TABLES = {"medium": _MEDIUM_KEYS, "body": None, "mass": _MASS_KEYS,
                     "target": ("layer",), "impact": _IMPACT_KEYS,
                     "simulation": ("dof", "v_stop"), "dispersion": None}


@dataclass(frozen=True)
class PenetrationCase:
    """A validated impact case: the body, its ``[mass]``, the ``target`` (layers), the
    ``impact`` state, ``dof`` and ``v_stop`` [m/s] (None: the default), the medium the
    body's angle refers to, and the case text."""

    body: object
    mass: MassSpec
    target: object
    impact: object
    medium: Medium
    beta_source: str
    dof: int = 3
    v_stop: float | None = None
    source: str = "<string>"
    text: str = ""
    dispersion: dict = field(default_factory=dict)
    young: tuple = ()
    """Per layer of ``target``, its :class:`YoungSpec` or None."""

    def mass_properties(self) -> MassProperties:
        return self.body.mass_properties(**self.mass.kwargs())


def default_penetration_case_text() -> str:
    from importlib.resources import files
    return (files("limstab.design.cases") / PENETRATE_DEFAULT_CASE).read_text(encoding="utf-8")


def load_penetration_case(path: str | Path | None = None) -> PenetrationCase:
    """Read and validate an impact case file (``None``: the embedded default).

    Tables: ``[body]`` and ``[mass]`` as in analysis cases; ``[[target.layer]]`` from the
    surface down, each a medium as in ``[medium]`` (``preset`` or ``A1``, ``C1``, friction)
    with a ``thickness`` [m] (omit it in the last layer for a half-space), or ``void = true``
    with a thickness (an air gap); ``[impact]`` (``velocity`` [m/s], ``obliquity_deg``,
    ``alpha_deg``, ``attack_plane_deg``, ``omega`` [rad/s], ``roll_deg``); optional
    ``[medium]`` (the medium of the body's optimum angle; default the first layer's) and
    ``[simulation]`` (``dof`` 3 or 6, ``v_stop`` [m/s]). Without ``[[target.layer]]`` the
    target is a half-space of ``[medium]``.
    """
    if path is None:
        text, source = default_penetration_case_text(), f"<embedded {PENETRATE_DEFAULT_CASE}>"
    else:
        text, source = _read_case_text(path), str(path)
    return parse_penetration_case(_parse_toml(text, source), source, text)


def _layers(raw) -> list:
    from limstab.models.target import Layer

    if not isinstance(raw, list) or not raw or not all(isinstance(x, dict) for x in raw):
        raise InputError("target.layer must be a list of tables [[target.layer]]")
    out = []
    for i, t in enumerate(raw):
        name = f"target.layer[{i}]"
        _check_keys(name, t, _LAYER_KEYS)
        thickness = _number(name, t, "thickness", 0.0, None, lo_open=True, unit=" [m]")
        void = t.get("void", False)
        if not isinstance(void, bool):
            raise InputError(f"{name}.void = {void!r} must be true or false")
        if void:
            extra = [k for k in t if k not in ("void", "thickness")]
            if extra:
                raise InputError(f"{name}: a void layer takes only a thickness, not "
                                 + ", ".join(extra))
            if thickness is None:
                raise InputError(f"{name}.thickness is missing: a void layer needs one [m]")
            out.append(Layer(None, thickness))
            continue
        medium = _medium({k: v for k, v in t.items() if k != "thickness"})
        if thickness is None and i != len(raw) - 1:
            raise InputError(f"{name}.thickness is missing: only the last layer may be a "
                             "half-space")
        out.append(Layer(medium, math.inf if thickness is None else thickness))
    return out


def _impact(it: dict):
    """The :class:`limstab.models.impact.Impact` of an ``[impact]`` table."""
    from limstab.models.impact import Impact

    V = _number("impact", it, "velocity", 0.0, None, lo_open=True, unit=" [m/s]")
    if V is None:
        raise InputError("impact.velocity is missing: give the impact speed [m/s] > 0")
    return Impact(
        velocity=V,
        obliquity=math.radians(_number("impact", it, "obliquity_deg", 0.0, 90.0, False, True,
                                       default=0.0, unit=" [deg]")),
        alpha=math.radians(_number("impact", it, "alpha_deg", -90.0, 90.0, True, True,
                                   default=0.0, unit=" [deg]")),
        attack_plane=math.radians(_number("impact", it, "attack_plane_deg", default=0.0,
                                          unit=" [deg]")),
        omega=_number("impact", it, "omega", default=0.0, unit=" [rad/s]"),
        roll=math.radians(_number("impact", it, "roll_deg", default=0.0, unit=" [deg]")))


def _angle_list(table: str, t: dict, key: str):
    """The grid's list of angles [deg] ``t[key]``, sorted, without repeats
    (:func:`design.impact_study.grid_angles` checks them), or None."""
    v = t.get(key)
    if v is None:
        return None
    if not isinstance(v, list):
        raise InputError(f"{table}.{key} = {v!r} must be a non-empty list of angles [deg]")
    from .impact_study import grid_angles

    return tuple(sorted(set(grid_angles(key, v))))


def loads_penetration_case(text: str, source: str = "<string>") -> PenetrationCase:
    """Parse and validate the text of an impact case (:func:`load_penetration_case`).

    Example
    -------
    >>> from limstab.design.case import loads_penetration_case
    >>> case = loads_penetration_case('''
    ... [body]
    ... kind = "cone"
    ... length = 1.0
    ... beta_deg = 8.0
    ... [mass]
    ... density = 7850.0
    ... [[target.layer]]
    ... preset = "clay"
    ... [impact]
    ... velocity = 300.0
    ... ''')
    >>> case.target.layers[0].medium.name, case.impact.velocity
    ('clay', 300.0)
    """
    return parse_penetration_case(_parse_toml(text, source), source, text)


def parse_penetration_case(data: dict, source: str = "<dict>", text: str = "") -> PenetrationCase:
    from limstab.models.target import Target, half_space

    if not isinstance(data, dict):
        raise InputError(f"a case must be a table of tables, got {type(data).__name__}")
    for name in data:
        if name not in _PENETRATE_TABLES:
            raise InputError(f"unknown table [{name}] in an impact case; allowed tables: "
                             + ", ".join(f"[{t}]" for t in _PENETRATE_TABLES))
    for name in ("body", "mass", "impact"):
        if not isinstance(data.get(name), dict):
            raise InputError(f"table [{name}] is missing or not a table")
    for name, keys in _PENETRATE_TABLES.items():
        if keys is not None and name in data:
            if not isinstance(data[name], dict):
                raise InputError(f"{name} must be a table [{name}], got {data[name]!r}")
            _check_keys(name, data[name], keys)
    impact = _impact(data["impact"])
    V = impact.velocity
    layers = _layers(data["target"].get("layer")) if "target" in data else None
    if "medium" in data:
        medium = _medium(data["medium"])
    elif layers:
        media = [la.medium for la in layers if la.medium is not None]
        if not media:
            raise InputError("target: every layer is void; at least one needs a medium")
        medium = media[0]
    else:
        raise InputError("impact case: give [[target.layer]] tables or a [medium] (a "
                         "half-space)")
    target = Target(tuple(layers)) if layers else half_space(medium)
    body, bsrc = _body(data["body"], medium, Motion(velocity=V))
    mass = _mass(data["mass"])
    body.mass_properties(**mass.kwargs())
    sim = data.get("simulation", {})
    dof = sim.get("dof", 3)
    if isinstance(dof, bool) or dof not in (3, 6):
        raise InputError(f"simulation.dof = {dof!r} must be 3 or 6")
    v_stop = _number("simulation", sim, "v_stop", 0.0, V, True, True,
                     unit=" [m/s] (below impact.velocity)")
    dispersion = {}
    if "dispersion" in data:
        from .montecarlo.dispersion import parse_dispersion

        dispersion = parse_dispersion(data["dispersion"], len(target.layers),
                                      float(body.length),
                                      tuple(la.medium for la in target.layers))
    if layers:
        young = _layer_youngs(data["target"]["layer"])
    else:
        young = (_young("medium", data["medium"]),)
    return PenetrationCase(body=body, mass=mass, target=target, impact=impact, medium=medium,
                           beta_source=bsrc, dof=int(dof), v_stop=v_stop, source=source,
                           text=text, dispersion=dispersion, young=young)
