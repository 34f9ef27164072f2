"""Results are objects (issue 25, point 4): every result type has named fields, ``to_dict()``
(all of it as plain, JSON-ready data) and ``summary()`` (the headline, also plain data, each
value the same as in ``to_dict()``), and serializing computes nothing: the design result's
JSON comes out with every physics function of the job replaced by one that raises."""

import dataclasses
import json
import math

import numpy as np
import pytest
from limstab import design, models
from limstab.design.comparison import SkirtDesign
from limstab.design.impact_study import ImpactStudy
from limstab.design.job import DesignResult
from limstab.design.montecarlo import MonteCarlo, summarize
from limstab.design.montecarlo.robust_study import DesignComparison
from limstab.design.nlp import BodyDesign, FinDesign
from limstab.design.opti import OptiSolution
from limstab.design.penetrator import Simulation
from limstab.design.studies import (
    CentreSweep,
    MarginMap,
    MassSweep,
    margin_vs_centre,
    margin_vs_mass,
)
from limstab.models.bodies import Cone, FinnedBody, Projectile, SkirtCone
from limstab.models.impact import Penetration
from limstab.models.medium import preset
from limstab.models.simulation import Trajectory
from limstab.models.stability import LinearStability, worst_plane
from limstab.reports.rows import Row, label, ribbed_key

from .test_report import hand_made_result

RESULT_TYPES = (BodyDesign, FinDesign, SkirtDesign, DesignResult, MassSweep, CentreSweep,
                MarginMap, Penetration, Trajectory, Simulation, LinearStability, MonteCarlo,
                DesignComparison, ImpactStudy, OptiSolution)
CLAY = preset("clay")


def test_every_result_type_has_named_fields_to_dict_and_summary():
    for T in RESULT_TYPES:
        assert dataclasses.is_dataclass(T), T
        assert T.__dataclass_params__.frozen, T
        for name in ("to_dict", "summary"):
            assert callable(getattr(T, name, None)), (T, name)


def _plain(d):
    """``d`` survives strict JSON (no NaN, no infinity, no objects) unchanged."""
    assert json.loads(json.dumps(d, allow_nan=False)) == d
    return d


def _headline_agrees(obj):
    full, head = _plain(obj.to_dict()), _plain(obj.summary())
    for k, v in head.items():
        if k in full:
            assert v == full[k], k
    return full, head


def test_bodies_round_trip_through_to_dict():
    beta = math.radians(3.0)  # the skirt's S = 0.01 m^2 is above the cone's 0.0086 m^2
    for body in (Cone(1.0, beta), FinnedBody(1.0, beta, 4, 0.5, 1.2, 0.1),
                 SkirtCone(1.0, beta, 0.8, 0.01),
                 Projectile(diameter=0.08, length=0.7, nose="ogive", crh=3.0)):
        d = _plain(body.to_dict())
        assert d["kind"] == body.kind
        assert type(body)(**{k: v for k, v in d.items() if k != "kind"}) == body


def test_a_symbolic_body_has_no_plain_form():
    opti = design.Opti()
    body = FinnedBody(1.0, math.radians(12.0), 4, opti.variable(0.5), 1.3)
    with pytest.raises(models.InputError, match="decision variables"):
        body.to_dict()


def test_linear_stability_and_the_sweeps():
    cone = Cone(1.0, math.radians(12.0))
    mp = cone.mass_properties(mass=9.0)
    lin = worst_plane(cone, CLAY, mp, 600.0)
    full, head = _headline_agrees(lin)
    assert head["margin"] == lin.margin and full["eigenvalues"][0] == [
        lin.eigenvalues[0].real, lin.eigenvalues[0].imag]
    sweep = margin_vs_mass(cone, CLAY, 600.0, [1.0, 9.0, 40.0], "cone")
    full, head = _headline_agrees(sweep)
    assert full["margins"] == sweep.margins.tolist() and head["name"] == "cone"
    centre = margin_vs_centre(cone, CLAY, 600.0, 9.0, [0.5, 0.7], "cone")
    full, _ = _headline_agrees(centre)
    assert full["x_c"] == [0.5, 0.7] and full["x_cp"] == centre.x_cp


def test_a_map_with_no_body_at_a_point_has_none_there():
    margin = np.array([[np.nan, 0.1], [-0.2, 0.3]])
    mm = MarginMap(masses=np.array([1.0, 2.0]), areas=np.array([0.004, 0.005]), length=1.0,
                   beta=0.2, margin=margin, fins=np.array([[0, 4], [3, 4]]),
                   cone_margin=np.array([-0.5, -0.4]), S_cone=0.0035,
                   per_fin_count={4: margin}, elapsed=1.5, evaluations=4)
    full, head = _headline_agrees(mm)
    assert full["margin"] == [[None, 0.1], [-0.2, 0.3]]
    assert full["per_fin_count"] == {"4": [[None, 0.1], [-0.2, 0.3]]}
    assert head["feasible_points"] == 3 and head["positive_fraction"] == pytest.approx(2 / 3)
    assert head["least_margin"] == -0.2 and head["points"] == 4


def test_design_solutions_share_their_base():
    beta = math.radians(3.0)
    fd = FinDesign(fins=4, body=FinnedBody(1.0, beta, 4, 0.5, 1.2), objective="margin",
                   objective_value=0.05, margin=0.05, status="Solve_Succeeded", iterations=9,
                   active=("fin_gamma_max",), violation=0.0, solve_time=0.3)
    sd = SkirtDesign(SkirtCone(1.0, beta, 0.8, 0.01), "least_drag", 1.2e5, 0.05,
                     "Solve_Succeeded", 7, ("margin_target",))
    for d in (fd, sd):
        assert isinstance(d, BodyDesign)
        full, head = _headline_agrees(d)
        assert full["body"] == d.body.to_dict() and head["active"] == list(d.active)
    assert fd.summary()["fins"] == 4 and "fins" not in sd.summary()


def test_montecarlo_run():
    rows = {0: {"outcome": "stopped", "X": 0.1, "Y": 0.0, "depth": 3.0, "lateral": 0.1,
                "peak_deceleration_g": 1e4, "margin": 0.02, "residual_speed": 0.0},
            1: {"outcome": "", "X": None, "Y": None, "depth": None, "lateral": None,
                "peak_deceleration_g": None, "margin": None, "residual_speed": None}}
    mc = MonteCarlo(rows=rows, computed=2, wall_time=1.0, seed=7,
                    statistics=summarize(list(rows.values()), 1.0, 2))
    full, head = _headline_agrees(mc)
    assert full["rows"]["0"]["depth"] == 3.0 and head["failed"] == 1 and head["seed"] == 7
    assert head["probabilities"] == full["statistics"]["probabilities"]


def test_the_design_json_computes_nothing(monkeypatch):
    res = hand_made_result()  # its trajectories are stand-ins for the report's plots
    res = dataclasses.replace(res, trajectories={})

    def refuse(*args, **kw):
        raise AssertionError("the serializer computed physics")

    for name in ("body_summary", "worst_plane", "axial_drag", "penetration_depth",
                 "solve_fins", "solve_skirt", "margin_map"):
        monkeypatch.setattr(design.job, name, refuse)
    d = _plain(design.job.result_json(res, "r.pdf"))
    assert d["report"] == "r.pdf"
    assert set(d["comparison"]) == {Row.FINNED, Row.CONE, Row.SKIRT_BEST_MARGIN}
    assert d["best"]["margin"] == res.rows[Row.FINNED]["margin"]
    assert d["per_fin_count"]["3"] == {"error": "infeasible (injected)"}
    head = res.summary()
    assert head["margin"] == d["best"]["margin"] and head["status"] == d["status"]


def test_row_keys_are_not_labels():
    """The keys are identifiers; the words are the report's (one home, reports/rows.py)."""
    for key in (*Row, ribbed_key(3)):
        assert str(key).isidentifier()
    assert label(Row.SKIRT_SAME_MARGIN) == "skirt (same Delta)"
    assert label(ribbed_key(6)) == "ribbed, 6 ribs" and label("custom body") == "custom body"
    assert json.dumps({Row.OGIVE: 1}) == '{"ogive": 1}'
