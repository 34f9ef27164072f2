"""Scattered inputs (design/montecarlo/dispersion.py): distributions and the counter-based
sample stream.

* Sample i of seed s is a function of (s, i) only: the same values in any order, for any
  set of other samples, and for any order of the table's keys.
* A normal's sample moments against its mean and standard deviation; a truncated normal's
  against scipy.stats.truncnorm (a second route of the truncation); a uniform's bounds and
  mean. Tolerances: 4 standard errors of each estimate (for a standard deviation sigma
  sqrt((kurtosis - 1)/(4 n)); n = 20 000; a false alarm about once in 16 000 seeds, and the
  seed is fixed, so the test is deterministic).
* Over random valid distributions (Hypothesis) every value lies in the parameter's range.
* Bad tables are rejected with the parameter named.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from limstab.design.montecarlo.dispersion import parse_dispersion, sample_inputs, valid_range
from limstab.models.errors import InputError
from scipy.stats import truncnorm

from tests.property.strategies import budget

TABLE = {
    "impact.velocity": {"dist": "normal", "mean": 600.0, "std": 20.0},
    "impact.obliquity_deg": {"dist": "uniform", "low": 0.0, "high": 30.0},
    "target.layer[1].C1": {"dist": "normal", "mean": 1.0e5, "std": 1.0e5},  # truncated at 0
    "mass.mass": {"dist": "fixed", "value": 9.45},
}
N = 20_000


def _samples(dists, seed=3, n=N):
    return [sample_inputs(dists, seed, i) for i in range(n)]


def test_a_sample_depends_only_on_seed_and_index():
    d = parse_dispersion(TABLE, n_layers=2)
    fwd = [sample_inputs(d, 11, i) for i in range(20)]
    back = [sample_inputs(d, 11, i) for i in reversed(range(20))][::-1]
    assert fwd == back
    d2 = parse_dispersion(dict(reversed(list(TABLE.items()))), n_layers=2)
    assert [sample_inputs(d2, 11, i) for i in range(20)] == fwd
    assert sample_inputs(d, 12, 0) != fwd[0] and fwd[0] != fwd[1]


def test_moments_of_the_distributions():
    d = parse_dispersion(TABLE, n_layers=2)
    s = _samples(d)
    v = np.array([x["impact.velocity"] for x in s])
    assert abs(v.mean() - 600.0) < 4 * 20.0 / math.sqrt(N)
    assert abs(v.std() - 20.0) < 4 * 20.0 / math.sqrt(2 * N)
    ob = np.array([x["impact.obliquity_deg"] for x in s])
    assert 0.0 < ob.min() and ob.max() < 30.0
    assert abs(ob.mean() - 15.0) < 4 * 30.0 / math.sqrt(12 * N)
    c1 = np.array([x["target.layer[1].C1"] for x in s])
    ref = truncnorm(-1.0, math.inf, loc=1.0e5, scale=1.0e5)
    assert c1.min() >= 0.0
    assert abs(c1.mean() - ref.mean()) < 4 * ref.std() / math.sqrt(N)
    # the standard error of a sample standard deviation: sigma sqrt((kurtosis - 1) / (4 n))
    kurtosis = float(ref.stats(moments="k")) + 3.0
    assert abs(c1.std() - ref.std()) < 4 * ref.std() * math.sqrt((kurtosis - 1) / (4 * N))
    assert {x["mass.mass"] for x in s} == {9.45}


@settings(max_examples=budget(60), deadline=None)
@given(name=st.sampled_from(["impact.velocity", "impact.obliquity_deg", "impact.alpha_deg",
                             "target.layer[0].k", "mass.x_c"]),
       frac=st.floats(0.01, 0.99), width=st.floats(1e-3, 1e3),
       seed=st.integers(0, 2**32), index=st.integers(0, 10**9))
def test_every_value_lies_in_its_range(name, frac, width, seed, index):
    lo, hi, _, _ = valid_range(name)
    hi = 1.0 if name == "mass.x_c" else hi
    top = 10.0 * width if math.isinf(hi) else hi
    base = -10.0 * width if math.isinf(lo) else lo
    mean = base + frac * (top - base)
    d = parse_dispersion({name: {"dist": "normal", "mean": mean, "std": width}}, n_layers=1,
                         length=1.0)
    x = sample_inputs(d, seed, index)[name]
    assert lo < x < hi and math.isfinite(x)


@pytest.mark.parametrize("table, match", [
    ({"impact.speed": {"dist": "fixed", "value": 1.0}}, "cannot scatter"),
    ({"target.layer[2].C1": {"dist": "fixed", "value": 1.0}}, "has 2 layers"),
    ({"impact.velocity": {"dist": "normal", "mean": 600.0, "std": 0.0}}, "std = 0"),
    ({"impact.velocity": {"dist": "normal", "mean": -1.0, "std": 5.0}}, "mean = -1"),
    ({"impact.obliquity_deg": {"dist": "uniform", "low": 10.0, "high": 5.0}}, "below high"),
    ({"impact.obliquity_deg": {"dist": "uniform", "low": 0.0, "high": 90.0}}, "high = 90"),
    ({"impact.velocity": {"dist": "lognormal", "mean": 1.0}}, "allowed: normal"),
    ({"impact.velocity": {"dist": "normal", "mean": 1.0, "sd": 1.0}}, "unknown key"),
    ({"impact.velocity": {"dist": "normal", "mean": "fast", "std": 1.0}}, "finite number"),
    ({"impact.velocity": 600.0}, "must be a table"),
    ({"mass.x_c": {"dist": "fixed", "value": 1.5}}, "mass.x_c.value = 1.5"),
])
def test_bad_tables_are_named(table, match):
    with pytest.raises(InputError, match=match):
        parse_dispersion(table, n_layers=2, length=1.0)


def test_bad_seed_and_index_are_named():
    d = parse_dispersion(TABLE, n_layers=2)
    with pytest.raises(InputError, match="seed"):
        sample_inputs(d, -1, 0)
    with pytest.raises(InputError, match="sample index"):
        sample_inputs(d, 1, -3)
    assert parse_dispersion(TABLE, 2)["impact.velocity"].to_dict() == TABLE["impact.velocity"]


DISPERSION_TOML = """
[dispersion]
"impact.velocity" = { dist = "normal", mean = 600.0, std = 20.0 }
"impact.obliquity_deg" = { dist = "uniform", low = 10.0, high = 30.0 }
"target.layer[0].C1" = { dist = "normal", mean = 1.6e5, std = 3.0e4 }
"mass.mass" = { dist = "normal", mean = 9.45, std = 0.05 }
"mass.x_c" = { dist = "uniform", low = 0.7, high = 0.8 }
"""


def _impact_case(extra=DISPERSION_TOML):
    from limstab.design.case import default_penetration_case_text, parse_penetration_case

    try:
        import tomllib as toml
    except ModuleNotFoundError:  # pragma: no cover
        import tomli as toml
    return parse_penetration_case(toml.loads(default_penetration_case_text() + extra))


def test_an_impact_case_carries_its_dispersion_and_a_sample_applies_to_it():
    from limstab.design.montecarlo.dispersion import apply_sample

    case = _impact_case()
    assert sorted(case.dispersion) == sorted(
        ["impact.velocity", "impact.obliquity_deg", "target.layer[0].C1", "mass.mass",
         "mass.x_c"])
    values = sample_inputs(case.dispersion, 5, 17)
    s = apply_sample(case, values)
    assert s.impact.velocity == values["impact.velocity"]
    assert s.impact.obliquity == pytest.approx(math.radians(values["impact.obliquity_deg"]))
    assert s.impact.alpha == case.impact.alpha  # not scattered: the case's own
    assert s.target.layers[0].medium.C1 == values["target.layer[0].C1"]
    assert s.target.layers[0].medium.A1 == case.target.layers[0].medium.A1
    assert s.target.layers[1] == case.target.layers[1]
    mp = s.mass_properties()
    assert mp.mass == pytest.approx(values["mass.mass"]) and mp.x_c == values["mass.x_c"]
    assert case.mass.density == 7850.0 and s.mass.density is None
    with pytest.raises(InputError, match="dispersion.mass.x_c.high = 1.5"):
        _impact_case(DISPERSION_TOML.replace("high = 0.8", "high = 1.5"))
