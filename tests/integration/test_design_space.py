"""The design job across the design space (issue 9, item 3), not only at the default case.

``run_design`` (NLPs, comparison bodies, studies, simulations) must succeed for base areas from
just above the optimum cone's to the largest the fin counts allow, across the pyramid's area
(where the ribbed comparison body appears and disappears), for N = 2 and for many fins, for
every objective and each medium preset. Checks that need no reference value: every row is
computed (no ``error``), the optimum bodies' drag is the closed form ``f(beta, V) S``
(:func:`models.optimum.resistance`, theory section 3: every loaded face has the same
normal velocity, so the patch integral is the face's projected area times ``f``; 1e-8 relative:
the Gauss rule of a fin face's curved inner edge ``s = tan(beta) sqrt(x_f (2u - x_f))`` was
measured at 1.8e-9 for the NLP's long thin fins), a ribbed row exists exactly where ``S`` is at most
the pyramid's ``N (L tan beta)^2 tan(pi/N)``, and the ribbed body, a homogeneous body with
homothetic sections (x_c = 3L/4) and N >= 3, has the cone's static margin (theory
section 7). The objective ``min_span`` runs end to end in ``test_design.py``. The report's
(m, S) map is cut to a 4 x 4 grid to keep the run short. Many fins:
the NLP for 12 fins is tested in ``test_nlp.py``; the whole job with fins = [2, 12] passes too
but costs 290 s on a cold compile cache (the 12-fin right-hand side is compiled for its
simulation), so CI runs fin counts whose code the other tests compile anyway.
"""

from __future__ import annotations

import copy
import json
import math

import limstab.design.job as job
import pytest
from limstab.design.case import parse_design_case
from limstab.design.comparison import pyramid_area
from limstab.design.nlp import area_range
from limstab.models import optimum

pytestmark = pytest.mark.slow

BASE = {"medium": {"preset": "clay"}, "body": {"criterion": "drag"},
        "motion": {"velocity": 600.0},
        "design": {"mass": 9.0, "length": 1.0, "base_area": 0.005, "fins": [4],
                   "objective": "margin", "fin_gamma_max_deg": 85.0}}


@pytest.fixture(autouse=True)
def small_map(monkeypatch):
    monkeypatch.setattr(job, "MAP_POINTS", 4)


def _case(medium=None, **design):
    d = copy.deepcopy(BASE)
    if medium is not None:
        d["medium"] = medium
    d["design"].update(design)
    return parse_design_case(d)


def _areas(case):
    """The optimum cone's base area and the largest every fin count of the case allows."""
    L = case.spec.length
    S_cone = math.pi * (L * math.tan(case.beta)) ** 2
    return S_cone, min(area_range(N, case.beta, case.spec)[1] for N in case.spec.fins)


def _check(res):
    case = res.case
    out = job.result_json(res, None)
    json.dumps(out, allow_nan=False)
    assert res.failures == {}, res.failures
    for name, row in res.rows.items():
        assert row["error"] is None, (name, row["error"])
        if row["kind"] in ("cone", "finned"):
            f = float(optimum.resistance(case.beta, case.velocity, case.medium))
            assert row["drag"] == pytest.approx(f * row["base_area"], rel=1e-8), name
    assert math.isfinite(out["best"]["margin"])
    assert set(res.trajectories) >= {"finned", "cone"}
    return out


def test_design_across_the_pyramid_area():
    """S from just above the cone's area, across the 4-sided pyramid's, to near the largest
    the fins allow: the job completes at each, and the ribbed row is there iff S <= S_pyr."""
    case = _case()
    S_cone, S_max = _areas(case)
    S_pyr = pyramid_area(4, case.beta, 1.0)
    assert S_cone < S_pyr < S_max
    for S in (S_cone * 1.002, S_pyr, S_pyr * 1.001, 0.98 * S_max):
        res = job.run_design(_case(base_area=S))
        _check(res)
        ribbed = [r for n, r in res.rows.items() if n.startswith("ribbed")]
        assert len(ribbed) == (1 if S <= S_pyr * (1 + 1e-12) else 0), S
        for r in ribbed:
            # homothetic sections: x_c = 3L/4 as for the cone, and N >= 3: the cone's x_cp
            assert r["x_c"] == pytest.approx(0.75, rel=1e-12)
            assert r["static_margin"] == pytest.approx(res.rows["cone"]["static_margin"],
                                                       rel=1e-5)


@pytest.mark.parametrize("medium, design", [
    ({"preset": "clay"}, {"objective": "margin", "fins": [2, 6]}),
    ({"preset": "soft_clay"}, {"objective": "margin_high_speed", "fins": [4]}),
    ({"preset": "concrete", "friction": "coulomb", "k": 0.1},
     {"objective": "margin_worst", "speed_min": 200.0, "speed_max": 600.0, "fins": [4]}),
], ids=["clay-margin-N2,6", "soft_clay-high_speed-N4", "concrete-worst-N4"])
def test_design_for_each_preset_objective_and_fin_count(medium, design):
    case = _case(medium, **design)
    S_cone, S_max = _areas(case)
    res = job.run_design(_case(medium, base_area=S_cone + 0.5 * (S_max - S_cone), **design))
    out = _check(res)
    assert out["objective"] == design["objective"]
    if design["objective"] == "min_span":
        assert out["best"]["margin"] >= design["margin_target"] - 1e-6
