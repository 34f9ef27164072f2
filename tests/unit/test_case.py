"""Case files (design/case/): parsing, defaults, overrides and every rejection.

Each rejection must raise InputError whose message names the parameter as ``table.key``
(and, for numbers, the value and the allowed range).
"""

from __future__ import annotations

import copy
import dataclasses
import math

import pytest
from limstab.design.case import Case, Motion, load_case, loads_case, parse_case
from limstab.models import optimum
from limstab.models.bodies import Cone, FinnedBody, SkirtCone
from limstab.models.medium import InputError, Medium, preset

BASE = {
    "medium": {"preset": "clay"},
    "body": {"kind": "finned", "length": 1.0, "criterion": "drag", "fins": 4,
             "fin_vertex": 0.5, "fin_gamma_deg": 80.0},
    "mass": {"density": 7850.0},
    "motion": {"velocity": 600.0},
}
CONE = {"kind": "cone", "length": 1.0, "beta_deg": 5.0}
SKIRT = {"kind": "skirt", "length": 1.0, "beta_deg": 3.0, "skirt_start": 0.6, "base_area": 0.02}


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return '"' + v + '"'
    if isinstance(v, float):
        return {math.inf: "inf", -math.inf: "-inf"}.get(v, "nan" if v != v else repr(v))
    return repr(v)


def toml(data: dict) -> str:
    """A case as TOML text (tables of scalars)."""
    out = []
    for table, keys in data.items():
        out.append(f"[{table}]")
        out += [f"{k} = {_toml_value(v)}" for k, v in keys.items()]
    return "\n".join(out) + "\n"


def case_with(body=None, drop=(), **tables) -> Case:
    """BASE with tables replaced (``body=``) or keys updated (``medium={...}``) and keys
    dropped (``drop=[("mass", "density")]``), through the TOML text."""
    data = copy.deepcopy(BASE)
    if body is not None:
        data["body"] = dict(body)
    for name, upd in tables.items():
        data.setdefault(name, {}).update(upd)
    for table, key in drop:
        del data[table][key]
    return loads_case(toml(data))


# -- parsing and defaults ---------------------------------------------------------------------

def test_default_case_loads_and_uses_the_drag_optimum_angle():
    case = load_case()
    assert isinstance(case.body, FinnedBody)
    assert case.body.fins == 4 and case.body.fin_vertex == 0.5
    assert case.body.fin_gamma == pytest.approx(math.radians(80.0), rel=1e-15)
    assert case.medium == preset("clay")
    assert case.motion.velocity == 600.0
    assert case.beta_source == "optimum (drag)"
    assert case.body.beta == optimum.optimum_angle("drag", 600.0, preset("clay"))
    assert case.mass.density == 7850.0 and case.mass.mass is None
    mp = case.mass_properties()
    assert mp.mass == pytest.approx(7850.0 * case.body.volume, rel=1e-12)
    # the construction's conditions (theory section 4) hold
    assert case.body.ridge_start < case.body.length


def test_base_case_text_equals_default_case():
    a, b = case_with(), load_case()
    assert (a.medium, a.body, a.mass, a.motion) == (b.medium, b.body, b.mass, b.motion)


def test_defaults():
    case = case_with(body=CONE, motion={"velocity": 300})  # an integer is a number
    assert case.motion == Motion(velocity=300.0, alpha=0.0, omega=0.0)
    assert case.beta_source == "given"
    assert isinstance(case.body, Cone) and case.body.beta == math.radians(5.0)
    fb = case_with().body
    assert fb.fin_phase == 0.0
    no_criterion = case_with(drop=[("body", "criterion")])
    assert no_criterion.body == fb and no_criterion.beta_source == "optimum (drag)"


def test_angles_are_converted_to_radians():
    case = case_with(body=dict(BASE["body"], fin_phase_deg=45.0),
                     motion={"alpha_deg": 2.0, "omega": -3.5})
    assert case.body.fin_phase == pytest.approx(math.pi / 4, rel=1e-15)
    assert case.motion.alpha == pytest.approx(math.radians(2.0), rel=1e-15)
    assert case.motion.omega == -3.5


def test_depth_criterion():
    case = case_with(body={**BASE["body"], "criterion": "depth"})
    assert case.body.beta == optimum.depth_optimum_angle(600.0, preset("clay"))
    assert case.beta_source == "optimum (depth)"


def test_skirt_case():
    case = case_with(body=SKIRT)
    assert isinstance(case.body, SkirtCone)
    assert case.body.base_area == pytest.approx(0.02, rel=1e-15)
    assert case.body.skirt_start == 0.6


def test_preset_overrides():
    case = case_with(medium={"friction": "coulomb", "k": 0.2})
    m = case.medium
    ref = preset("clay")
    assert (m.A1, m.C1, m.friction, m.k) == (ref.A1, ref.C1, "coulomb", 0.2)
    assert "modified" in m.name and "friction" in m.name
    case = case_with(medium={"C1": 1e5, "tau_s": 3e4, "name": "my clay"})
    assert (case.medium.C1, case.medium.tau_s, case.medium.name) == (1e5, 3e4, "my clay")
    assert case.medium.A1 == ref.A1 and case.medium.friction == "mixed"


def test_direct_coefficients_and_clay_formula():
    data = copy.deepcopy(BASE)
    data["body"] = dict(CONE)  # frictionless: no optimum angle, beta_deg given
    data["medium"] = {"A1": 2000.0, "C1": 3e5}
    case = loads_case(toml(data))
    assert case.medium == Medium(A1=2000.0, C1=3e5, friction="none", name="custom")
    data["medium"] = {"A1": 2000.0, "friction": "constant", "tau0": 1e4}
    assert loads_case(toml(data)).medium.C1 == 0.0
    # clay formula, seed (1.3): A1 = 3 rho0 / 2, C1 = 4 tau_s (1 + ln(mu/tau_s)) / 3
    data["medium"] = {"rho0": 1700.0, "mu": 5e6, "tau_s": 4e4}
    m = loads_case(toml(data)).medium
    assert m.A1 == pytest.approx(2550.0, rel=1e-15)
    assert m.C1 == pytest.approx(4 * 4e4 * (1 + math.log(125.0)) / 3, rel=1e-14)
    assert (m.friction, m.k, m.tau_s) == ("mixed", 0.1, 4e4)


def test_binomial_friction_is_its_law():
    """``friction = "binomial"``: sigma_tau = A2 (U.n)^2 + C2 at every normal speed, through
    the mapped parameters the graphs take (k' = A2/A1, tau0' = C2 - k' C1)."""
    data = copy.deepcopy(BASE)
    data["medium"] = {"A1": 2000.0, "C1": 3e5, "friction": "binomial", "A2": 150.0,
                      "C2": 2e4}
    m = loads_case(toml(data)).medium
    assert (m.friction, m.A2, m.C2) == ("binomial", 150.0, 2e4)
    for un in (0.0, 1.0, 37.0, 900.0):
        sn = 2000.0 * un**2 + 3e5
        assert float(m.tangential_stress(sn)) == pytest.approx(150.0 * un**2 + 2e4, rel=1e-13,
                                                               abs=1e-9)
    data["medium"] = {"preset": "concrete", "friction": "binomial", "A2": 0.0, "C2": 0.0}
    data["body"] = dict(CONE)  # frictionless: no optimum angle, beta_deg given
    m = loads_case(toml(data)).medium
    assert m.name == "concrete (modified: A2, C2, friction)"
    assert float(m.tangential_stress(m.C1 + 1e9)) == 0.0


def test_mass_overrides():
    data = copy.deepcopy(BASE)
    data["mass"] = {"mass": 20.0, "x_c": 0.6, "J": 1.5, "J_x": 0.01}
    case = loads_case(toml(data))
    mp = case.mass_properties()
    assert (mp.mass, mp.x_c, mp.J, mp.J_x, mp.homogeneous) == (20.0, 0.6, 1.5, 0.01, False)


def test_case_is_frozen():
    case = load_case()
    with pytest.raises(dataclasses.FrozenInstanceError):
        case.medium = preset("concrete")
    with pytest.raises(dataclasses.FrozenInstanceError):
        case.motion.velocity = 1.0


def test_load_case_from_file(tmp_path):
    p = tmp_path / "c.toml"
    p.write_text(toml(BASE))
    case = load_case(p)
    assert case.source == str(p) and case.body == load_case().body


# -- rejections -------------------------------------------------------------------------------

def _reject(text: str, *fragments: str):
    with pytest.raises(InputError) as ei:
        loads_case(text)
    msg = str(ei.value)
    for f in fragments:
        assert f in msg, f"{f!r} not in {msg!r}"
    return msg


def _with(table, **kw):
    data = copy.deepcopy(BASE)
    data[table].update(kw)
    return toml(data)


def test_negative_mass():
    data = copy.deepcopy(BASE)
    data["mass"] = {"mass": -40.0}
    _reject(toml(data), "mass.mass", "-40", "allowed range (0, inf)")


@pytest.mark.parametrize("table,key", [
    ("medium", "k"), ("medium", "C1"), ("medium", "A2"), ("medium", "C2"), ("body", "length"), ("body", "fin_vertex"),
    ("body", "fin_gamma_deg"), ("body", "fin_phase_deg"), ("mass", "density"),
    ("motion", "velocity"), ("motion", "alpha_deg"), ("motion", "omega"),
])
@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
def test_non_finite_values(table, key, value):
    data = copy.deepcopy(BASE)
    data[table][key] = value
    _reject(toml(data), f"{table}.{key}", "not finite")


def test_nan_from_toml_text():
    text = toml(BASE).replace("velocity = 600.0", "velocity = nan")
    assert "nan" in text
    _reject(text, "motion.velocity = nan", "allowed range")


@pytest.mark.parametrize("table,kw,fragments", [
    ("medium", {"friction": "magic"}, ("medium.friction", "'magic'", "'coulomb'")),
    ("medium", {"preset": "mud"}, ("medium.preset", "'mud'", "'clay'")),
    ("medium", {"k": -0.1}, ("medium.k", "-0.1", "[0, 5]")),
    ("medium", {"k": 0.3, "friction": "constant", "tau0": 1e4}, ("medium.k", "no effect")),
    ("medium", {"tau0": 1e4}, ("medium.tau0", "no effect", "'constant'")),
    ("medium", {"rho0": 1800.0}, ("medium.rho0", "clay formula")),
    ("medium", {"friction": "constant"}, ("medium.tau0", "missing")),
    ("medium", {"A2": 100.0}, ("medium.A2", "no effect", "'binomial'")),
    ("medium", {"C2": 1e4}, ("medium.C2", "no effect", "'binomial'")),
    ("medium", {"friction": "binomial", "A2": 100.0}, ("medium.C2", "missing")),
    ("medium", {"friction": "binomial", "A2": -1.0, "C2": 0.0}, ("medium.A2", "-1", "[0, inf)")),
    ("medium", {"friction": "binomial", "A2": 0.0, "C2": -5.0}, ("medium.C2", "-5", "[0, inf)")),
    ("medium", {"friction": "binomial", "A2": 2e4, "C2": 0.0},  # clay: A1 = 2700 kg/m^3
     ("medium.A2", "20000", "[0, 13500]")),
    ("medium", {"lambda": 1.0}, ("medium.lambda", "unknown key")),
    ("body", {"lenght": 1.0}, ("body.lenght", "unknown key")),
    ("body", {"kind": "ogive"}, ("body.kind", "'ogive'", "'finned'")),
    ("body", {"length": -1.0}, ("body.length", "-1", "(0, inf)")),
    ("body", {"length": "1.0"}, ("body.length", "'1.0'", "must be a number")),
    ("body", {"fins": 4.0}, ("body.fins", "integer")),
    ("body", {"fins": True}, ("body.fins", "integer")),
    ("body", {"fins": 1}, ("body.fins", "[2, 64]")),
    ("body", {"fin_vertex": 1.0}, ("body.fin_vertex", "[0, 1)")),
    ("body", {"fin_gamma_deg": 90.0}, ("body.fin_gamma_deg", "(0, 90)")),
    ("body", {"skirt_start": 0.5}, ("body.skirt_start", "unknown key", "'finned'")),
    ("body", {"criterion": "speed"}, ("body.criterion", "'speed'", "'drag'")),
    ("body", {"beta_deg": 2.0}, ("body.criterion", "no effect", "body.beta_deg")),
    ("body", {"criterion": "drag", "beta_deg": 95.0}, ("body.beta_deg", "95", "(0, 90)")),
    ("mass", {"mass": 10.0}, ("mass.mass", "mass.density", "exactly one", "both")),
    ("mass", {"x_c": 2.0}, ("mass.x_c", "2", "(0, 1)")),
    ("mass", {"J": 0.0}, ("mass.J", "(0, inf)")),
    ("motion", {"velocity": 0.0}, ("motion.velocity", "(0, inf)")),
    ("motion", {"alpha_deg": 95.0}, ("motion.alpha_deg", "95", "(-90, 90)")),
    ("motion", {"speed": 600.0}, ("motion.speed", "unknown key")),
])
def test_rejections(table, kw, fragments):
    _reject(_with(table, **kw), *fragments)


def test_unknown_table_and_missing_table():
    data = copy.deepcopy(BASE)
    data["bodyy"] = {"kind": "cone"}
    _reject(toml(data), "[bodyy]", "unknown table")
    data = copy.deepcopy(BASE)
    del data["motion"]
    _reject(toml(data), "[motion]", "missing")
    with pytest.raises(InputError, match=r"\[mass\]"):
        parse_case({**BASE, "mass": 3})


def test_missing_keys():
    for table, key in [("mass", "density"), ("motion", "velocity"), ("body", "length"),
                       ("body", "fins"), ("body", "fin_vertex"), ("body", "fin_gamma_deg"),
                       ("body", "kind")]:
        data = copy.deepcopy(BASE)
        del data[table][key]
        msg = _reject(toml(data), f"{table}.{key}" if key != "density" else "mass.density")
        assert "missing" in msg or "neither" in msg


def test_medium_needs_a_definition():
    data = copy.deepcopy(BASE)
    data["medium"] = {"friction": "none"}
    _reject(toml(data), "medium.preset", "medium.A1", "medium.rho0")
    data["medium"] = {"rho0": 1800.0, "mu": 1e7}
    _reject(toml(data), "medium.tau_s", "missing")
    data["medium"] = {"rho0": 1800.0, "mu": 1e4, "tau_s": 5e4}
    _reject(toml(data), "medium.mu = 10000", "(50000, inf)")
    data["medium"] = {"rho0": 1800.0, "mu": 1e7, "tau_s": 5e4, "A1": 2700.0}
    _reject(toml(data), "medium.A1", "conflicts")
    data["medium"] = {"A1": 2700.0, "friction": "coulomb"}
    _reject(toml(data), "medium.k", "missing")


def test_fins_overlap():
    msg = _reject(_with("body", fins=8, fin_gamma_deg=89.0), "body.fin_gamma_deg", "overlap")
    assert "8 fins" in msg


def test_fin_ridge_not_before_the_base():
    # x* = x_f / (1 - cos gamma) = 0.9 / (1 - cos 30 deg) = 6.7 m > L = 1 m
    _reject(_with("body", fin_vertex=0.9, fin_gamma_deg=30.0), "body.fin_gamma_deg", "x* =",
            "not before the base")


def test_fins_on_a_cone():
    _reject(toml({**BASE, "body": {**CONE, "fins": 4}}), "body.fins", "unknown key", "'cone'")


def test_skirt_base_area_too_small():
    beta = math.radians(3.0)
    s_oc = math.pi * math.tan(beta) ** 2
    body = {**SKIRT, "base_area": 0.9 * s_oc}
    _reject(toml({**BASE, "body": body}), "body.base_area", "allowed range", f"{s_oc:.6g}")
    _reject(toml({**BASE, "body": {k: v for k, v in SKIRT.items() if k != "base_area"}}),
            "body.base_area", "missing")


def test_no_optimum_angle_for_a_frictionless_medium():
    data = copy.deepcopy(BASE)
    data["medium"] = {"preset": "concrete"}
    _reject(toml(data), "body.beta_deg", "no optimum angle")
    data["body"]["criterion"] = "depth"
    _reject(toml(data), "body.beta_deg", "no optimum angle")
    del data["body"]["criterion"]
    data["body"]["beta_deg"] = 10.0
    assert loads_case(toml(data)).body.beta == math.radians(10.0)


def test_toml_syntax_error_and_missing_file(tmp_path):
    _reject("[medium\npreset = 'clay'", "TOML syntax error", "line 1")
    with pytest.raises(InputError, match="does not exist"):
        load_case(tmp_path / "nope.toml")
    with pytest.raises(InputError, match="is a directory"):
        load_case(tmp_path)
