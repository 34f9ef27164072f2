"""The public API (limstab.design.Penetrator, DesignCase.create, DesignSpec, to_dict) against
the functions it puts together and against closed forms.

Routes: the drag of an optimum body is f(beta, V) S (theory section 3, closed form); the
depth of a frictionless cone is m/(2 a S) ln(1 + a V0^2/C1); the stability is the worst-plane
analysis of limstab.models; a simulation's dict is the `limstab simulate --json` object.
"""

from __future__ import annotations

import json
import math

import pytest
from limstab.design import DesignCase, DesignSpec, Penetrator, load_case
from limstab.design.analysis import simulate_case
from limstab.models import (
    Cone,
    FinnedBody,
    InputError,
    Medium,
    SkirtCone,
    drag_optimum_angle,
    preset,
    resistance,
    worst_plane,
)
from limstab.models.util.serialize import json_ready

CLAY = preset("clay")
BETA = drag_optimum_angle(600.0, CLAY)
BODIES = {
    "cone": Cone(1.0, BETA),
    "finned": FinnedBody(1.0, BETA, 4, 0.5, math.radians(80.0)),
    "two_fins": FinnedBody(1.0, BETA, 2, 0.4, math.radians(75.0)),
    "skirt": SkirtCone(1.0, BETA, 0.6, 3.0 * Cone(1.0, BETA).base_area),
}


@pytest.mark.parametrize("name", ["cone", "finned", "two_fins"])
def test_drag_is_f_S_for_optimum_bodies(name):
    pen = Penetrator.of(BODIES[name], CLAY, mass=9.0)
    f = float(resistance(BETA, 600.0, CLAY))
    assert pen.drag(600.0) == pytest.approx(f * BODIES[name].base_area, rel=1e-9)


def test_depth_of_a_frictionless_cone():
    med = Medium(A1=2000.0, C1=1.0e6, friction="none")
    cone = Cone(1.0, math.radians(8.0))
    a = med.A1 * math.sin(cone.beta) ** 2
    H = 7.0 / (2 * a * cone.base_area) * math.log1p(a * 400.0**2 / med.C1)
    assert Penetrator.of(cone, med, mass=7.0).depth(400.0) == pytest.approx(H, rel=1e-12)


@pytest.mark.parametrize("name", sorted(BODIES))
def test_stability_is_the_worst_plane(name):
    body = BODIES[name]
    pen = Penetrator.of(body, CLAY, density=7850.0, x_c=0.6)
    ref = worst_plane(body, CLAY, body.mass_properties(density=7850.0, x_c=0.6), 600.0)
    lin = pen.stability(600.0)
    assert (lin.chi, lin.margin) == (ref.chi, ref.margin)
    d = lin.to_dict()
    assert set(d) == set(lin.FIELDS)
    assert d["margin"] == lin.margin and d["eigenvalues"][0] == [
        lin.eigenvalues[0].real, lin.eigenvalues[0].imag]
    assert pen.stability(600.0, chi=0.0).chi == 0.0


def test_speed_range_and_summary():
    pen = Penetrator.of(BODIES["finned"], CLAY, mass=9.0)
    sr = pen.speed_range(600.0, n=16)
    assert sr.v_max == 600.0 and len(sr.to_dict()["margins"]) == 16
    s = pen.summary(600.0)
    assert s["depth"] == pytest.approx(pen.depth(600.0)) and s["margin"] == pen.stability(
        600.0).margin
    json.dumps(json_ready(s), allow_nan=False)


def test_info_prints_the_key_numbers(capsys):
    Penetrator.of(BODIES["cone"], CLAY, mass=5.0).info(600.0)
    out = capsys.readouterr().out
    for key in ("static_margin", "margin", "critical_mass", "depth", "drag"):
        assert key in out


@pytest.mark.slow  # end-to-end (tier: tests/conftest.py)
def test_simulation_is_the_simulate_command(tmp_path):
    case = load_case()
    result, traj, lin, H = simulate_case(case)
    sim = case.simulation
    run = Penetrator.from_case(case).simulate(case.motion.velocity, sim.alpha0, sim.omega0,
                                             v_stop=sim.v_stop, v_min=sim.v_min)
    d = run.to_dict()
    assert set(d) == set(result)
    assert d["depth"] == result["depth"] and d["verdict"] == result["verdict"]
    assert run.agrees == result["agrees"]
    fig = run.plot(str(tmp_path / "a.png"))
    assert fig is not None and (tmp_path / "a.png").stat().st_size > 1000


@pytest.mark.parametrize("name", sorted(BODIES))
def test_draw_every_family(tmp_path, name):
    Penetrator.of(BODIES[name], CLAY, mass=9.0).draw(str(tmp_path / "b.png"))
    assert (tmp_path / "b.png").stat().st_size > 5000


def test_bad_input_names_the_parameter():
    with pytest.raises(InputError, match="mass"):
        Penetrator.of(BODIES["cone"], CLAY, mass=-1.0)
    with pytest.raises(InputError, match="medium"):
        Penetrator.of(BODIES["cone"], "clay", mass=1.0)
    with pytest.raises(InputError, match="design.base_area"):
        DesignSpec(mass=9.0, length=1.0, base_area=0.0)
    with pytest.raises(InputError, match="design.fins"):
        DesignSpec(mass=9.0, length=1.0, base_area=0.005, fins=(1,))
    with pytest.raises(InputError, match="design.speed_min"):
        DesignSpec(mass=9.0, length=1.0, base_area=0.005, objective="margin_worst")


def test_design_case_create_derives_what_it_can():
    spec = DesignSpec(mass=9.0, length=1.0, base_area=0.005)
    c = DesignCase.create(CLAY, 600.0, spec)
    assert (c.beta, c.beta_source, c.criterion) == (BETA, "optimum (drag)", "drag")
    c = DesignCase.create(CLAY, 600.0, spec, beta=math.radians(2.0))
    assert (c.beta, c.beta_source, c.criterion) == (math.radians(2.0), "given", None)
    with pytest.raises(InputError, match="body.criterion"):
        DesignCase.create(CLAY, 600.0, spec, beta=0.03, criterion="drag")
    with pytest.raises(InputError, match="motion.velocity"):
        DesignCase.create(CLAY, -1.0, spec)
    with pytest.raises(InputError, match="spec"):
        DesignCase.create(CLAY, 600.0, {"mass": 9.0})


def test_subnormal_dimensions_are_zero():
    """A fin vertex of 2e-311 m (found by the property tests) gave Y_a = NaN: subnormal body
    fields are taken as 0, which is the ribbed body here and out of range for beta."""
    b = FinnedBody(1.0, math.radians(3.0), 3, 2.225073858507e-311, math.radians(60.0))
    assert b.fin_vertex == 0.0
    ref = FinnedBody(1.0, math.radians(3.0), 3, 0.0, math.radians(60.0))
    a = Penetrator.of(b, CLAY, density=7850.0).stability(20.0)
    r = Penetrator.of(ref, CLAY, density=7850.0).stability(20.0)
    assert math.isfinite(a.Y_a) and a.margin == r.margin
    with pytest.raises(InputError, match="body.beta_deg"):
        Cone(1.0, 1e-311)


@pytest.mark.slow  # end-to-end (tier: tests/conftest.py)
def test_impact_is_the_penetrate_of_models():
    """Penetrator.impact puts an Impact together (speed first, radians) and calls
    limstab.models.penetrate: the same Penetration as the direct call; an attack out of the
    plane of obliquity defaults to 6 DOF."""
    from limstab.models import Impact, Layer, Target, penetrate

    cone = Cone(1.0, math.radians(8.0))
    pen = Penetrator.of(cone, CLAY, density=7850.0)
    target = Target((Layer(CLAY, 0.5), Layer(preset("concrete"))))
    r = pen.impact(300.0, target, obliquity=math.radians(15.0), alpha0=math.radians(1.0))
    d = penetrate(cone, target, pen.mass_properties,
                  Impact(300.0, math.radians(15.0), math.radians(1.0)), dof=3)
    assert r.dof == 3 and r.summary()["depth"] == d.summary()["depth"]
    assert r.outcome == d.outcome
    r6 = pen.impact(300.0, target, obliquity=math.radians(15.0), alpha0=math.radians(1.0),
                    attack_plane=0.5)
    assert r6.dof == 6 and abs(r6.position[-1, 1]) > 0  # out of the plane of obliquity


def test_one_import_gives_the_public_api():
    """``import limstab as ls``: every public name of limstab.models and limstab.design, the
    same objects, imported on first use; an unknown name is an AttributeError."""
    import limstab as ls
    import limstab.design
    import limstab.models

    for pkg in (limstab.models, limstab.design):
        for name in pkg.__all__:
            assert getattr(ls, name) is getattr(pkg, name), name
    same_name = {"calibrate"}  # limstab.design.calibrate is the module: ls has the function
    assert set(ls.__all__) == set(limstab.models.__all__) | set(limstab.design.__all__) | same_name
    from limstab.design.calibrate import calibrate
    assert ls.calibrate is calibrate
    assert set(dir(ls)) >= set(ls.__all__)
    with pytest.raises(AttributeError, match="no_such_name"):
        ls.no_such_name  # noqa: B018


def test_import_limstab_imports_no_numerics():
    """The namespace is lazy: ``import limstab`` loads neither CasADi nor matplotlib."""
    import subprocess
    import sys

    code = "import limstab, sys; print(sorted(m for m in ('casadi', 'matplotlib', 'scipy') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
