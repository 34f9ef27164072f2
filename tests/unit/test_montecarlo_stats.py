"""The statistics of a Monte Carlo's rows (design/montecarlo/run.py) on synthetic rows whose law is
known: the rest-point ellipse and the binned sensitivity."""

import math

import numpy as np
import pytest
from limstab.design.montecarlo import CHI2_2_95, rest_ellipse, sensitivity
from scipy.stats import chi2


def _row(outcome="stopped", X=0.0, Y=0.0, margin=0.1, **inputs):
    return {"outcome": outcome, "X": X, "Y": Y, "margin": margin, "depth": 1.0, "lateral": 0.0,
            "residual_speed": 0.0, "peak_deceleration_g": 1.0, "error": "", **inputs}


def test_ellipse_holds_95_percent_of_normal_rest_points():
    """4000 normal points with a rotated covariance: the fitted ellipse holds 95 % of them
    (binomial standard error 0.34 %, bound 4 of them), its axes are those of the law to the
    sampling error of the eigenvalues (sqrt(2/N) = 2.2 %, bound 4 of them in the axes'
    square roots: 4.5 %), and its major axis points along the law's."""
    assert CHI2_2_95 == pytest.approx(chi2.ppf(0.95, 2), rel=1e-12)
    rng = np.random.default_rng(3)
    th = math.radians(30.0)
    R = np.array([[math.cos(th), -math.sin(th)], [math.sin(th), math.cos(th)]])
    cov = R @ np.diag([4.0, 0.25]) @ R.T
    pts = rng.multivariate_normal([10.0, -2.0], cov, size=4000)
    rows = [_row(X=x, Y=y) for x, y in pts] + [_row("ricochet", X=1e3, Y=1e3)]  # not a rest
    e = rest_ellipse(rows)
    assert e["count"] == 4000
    C = np.array(e["cov"])
    d = pts - np.array(e["mean"])
    inside = np.mean(np.einsum("ij,jk,ik->i", d, np.linalg.inv(C), d) <= CHI2_2_95)
    assert abs(inside - 0.95) < 4 * math.sqrt(0.95 * 0.05 / 4000)
    a, b = e["semi_axes"]
    assert a == pytest.approx(math.sqrt(CHI2_2_95 * 4.0), rel=0.045)
    assert b == pytest.approx(math.sqrt(CHI2_2_95 * 0.25), rel=0.045)
    assert (e["angle_deg"] - 30.0 + 90.0) % 180.0 - 90.0 == pytest.approx(0.0, abs=3.0)
    assert rest_ellipse(rows[:2] + rows[-1:]) is None  # fewer than 3 rest points


def test_sensitivity_ranks_the_input_that_decides():
    """The outcome is decided by x1 (ricochet where x1 > 0.5, the middle of the third quintile), Delta's sign by x2, x3 is
    noise and x4 fixed: the binned rates are 0 and 1 on either side of the step, the
    influences of x1 and x2 are about 1, that of x3 is the binomial noise of 5 bins of 400
    (standard error of a rate below 0.025; bound 0.15), and x4 is left out."""
    rng = np.random.default_rng(5)
    x = rng.uniform(size=(2000, 3))
    rows = [_row("ricochet" if a > 0.5 else "stopped", margin=b - 0.5, x1=a, x2=b, x3=c, x4=1.0)
            for a, b, c in x]
    s = sensitivity(rows, ["x1", "x2", "x3", "x4"], bins=5)
    assert set(s) == {"x1", "x2", "x3"}
    ric = [p for p, *_ in s["x1"]["rates"]["ricochet"]]
    assert ric[0] == 0.0 and ric[1] == 0.0 and ric[3] == 1.0 and ric[4] == 1.0
    assert 0.3 < ric[2] < 0.7  # the bin across the step: about half
    assert s["x1"]["influence"] > 0.95 and s["x2"]["influence"] > 0.95
    assert s["x3"]["influence"] < 0.15
    for p, lo, hi, n in s["x3"]["rates"]["margin_positive"]:  # each rate within its Wilson interval
        assert lo <= p <= hi and n > 0
    assert sum(n for *_, n in s["x1"]["rates"]["stopped"]) == 2000
