"""The verdict of a simulated motion (theory section 7) on synthetic angle-of-attack histories:
the thresholds are the only input, so each case's verdict follows from the rules by hand."""

import math

import numpy as np
import pytest
from limstab.models.simulation import RULES, Kinematics, classify

L, BETA = 1.0, math.radians(1.7)


def _kinematics(alpha):
    """A straight path of 100 body lengths at a constant 100 m/s carrying ``alpha`` [rad]."""
    n = alpha.size
    path = np.linspace(0.0, 100.0 * L, n)
    vel = np.tile([100.0, 0.0, 0.0], (n, 1))
    zeros = np.zeros(n)
    return Kinematics(t=path / 100.0, states=np.zeros((n, 1)), position=np.c_[path, zeros, zeros],
                      speed=np.full(n, 100.0), alpha=alpha, q=zeros, velocity=vel,
                      e_d=np.array([1.0, 0.0, 0.0]), depth=path, lateral=zeros, path=path)


@pytest.mark.parametrize("tail", [0.3, 0.7, 1.5])
def test_round_off_below_the_floor_is_rectilinear(tail):
    """A motion that starts at alpha = 0 and carries round-off below the floor (here up to
    ``tail`` times the floor at the end, but never twice it) is stable: it has nothing to
    decay, and it does not grow past twice the floor (found: a light stable cone called
    unstable because its 7e-9 rad of round-off did not fall below half the 1e-8 floor)."""
    s = np.linspace(0.0, 1.0, 2001)
    alpha = tail * RULES.alpha_floor * s**4
    v = classify(_kinematics(alpha), L, BETA, 0.0, 1.0)
    assert v.verdict == "stable", v.reason


def test_growth_from_round_off_is_unstable():
    """From alpha = 0, growth to three times the floor is growth (the rule that catches an
    unstable body started on the straight path)."""
    s = np.linspace(0.0, 1.0, 2001)
    v = classify(_kinematics(3.0 * RULES.alpha_floor * s**4), L, BETA, 0.0, 1.0)
    assert v.verdict == "unstable"
    assert v.growth == pytest.approx(3.0, rel=1e-3)


@pytest.mark.parametrize("end, verdict", [(0.3, "stable"), (0.5, "unstable")])
def test_a_perturbation_above_the_floor_must_decay(end, verdict):
    """alpha0 = 1e-3 rad, falling linearly to ``end`` times it: the decay rule asks for less
    than half of min(alpha0, beta) = alpha0 over the last fifth of the path, where the largest
    value is ``1 - 0.8 (1 - end)`` times alpha0: 0.44 (stable) and 0.6 (unstable)."""
    a0 = 1e-3
    s = np.linspace(0.0, 1.0, 2001)
    alpha = a0 * (1.0 - (1.0 - end) * s)
    assert classify(_kinematics(alpha), L, BETA, a0, 1.0).verdict == verdict
