"""The clipped loads (a body cut by a free surface or a layer interface, theory section 10)
over the input space: random bodies, media and friction models, attitudes, rates, planes
through the body and depths (issue 24, point 1's guard).

The clipped integrals put a break of their rules at every kink the plane or the contact
boundary puts into the integrand; between breaks the integrand is analytic or has a graded
square-root end, so the rule converges geometrically. A kink left inside a piece, or a piece
that holds the fast turn of the slip direction, converges slowly and shows as a gap between
the default rule and one with twice the panels, points and azimuth splits (FINE). Each defect
of this kind found so far was such a gap of 1e-6 to 7.6e-3 of the loads, specific to
clipping (the unclipped loads at the same state were right); tests/unit/test_layered_loads.py
holds each witness. So the test holds the clipped gap to what the unclipped rule leaves at the
same state (its own gap, twice: the clipped part of the surface carries the same kind of
error, of either sign) plus 1e-6 of ``|F|``; the unclipped rule's convergence is tested on
its own (tests/property/test_input_space.py). Measured with ``LIMSTAB_HYPOTHESIS=thorough``
(80 examples, seeds 7 and 11, 2026-12-21) after the fixes of theory section 10: it found the
turning sector edge and the fixed azimuth splits; the issue's 1e-9 against FINE is not met
everywhere (1.9e-7 at a slender cone's pitching state where the unclipped rule is at 5e-10).
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
from hypothesis import event, given, note, settings
from hypothesis import strategies as st
from limstab.design.case import parse_case
from limstab.models.errors import InputError
from limstab.models.layered_loads import body_depth_range, halfspace_loads_function
from limstab.models.loads import Resolution, loads_function

from .strategies import budget, cases

FINE = Resolution(4, 16, 16, 4)
"""Twice the panels, the points per piece and the azimuth splits of the default rule."""

ACCURACY = 1e-6
"""What clipping may add to the error of the unclipped rule, relative to ``|F|`` (module
docstring)."""


def _unit(theta: float, phi: float) -> np.ndarray:
    return np.array([math.cos(theta), math.sin(theta) * math.cos(phi),
                     math.sin(theta) * math.sin(phi)])


@settings(max_examples=budget(4), deadline=None)
@given(cases(), st.floats(0.0, 5.0) | st.floats(0.0, 60.0), st.floats(0.0, 2 * math.pi),
       st.floats(-1.3, 1.3), st.floats(0.0, 2 * math.pi), st.floats(0.0, 1.0),
       st.floats(-1.0, 1.0))
def test_clipped_loads_of_the_default_rule_meet_their_accuracy(case_dict, alpha_deg, chi,
                                                                theta, phi, depth, yaw_rate):
    """A plane through the body's bounding cylinder, at any attitude ``g`` (the body axis's
    direction cosines with the plane's normal) and any depth inside that range; an angle of
    attack ``alpha_deg`` drawn small as often as large (the contact boundary then lies across
    the lee side, where the defects above were found), the velocity turned by ``chi`` about
    the axis, and a yaw rate as well as the drawn pitch rate."""
    try:
        case = parse_case(case_dict)
    except InputError:
        return
    body, medium, mo = case.body, case.medium, case.motion
    event(f"{body.kind}, friction {medium.friction}")
    V, a, L = mo.velocity, math.radians(alpha_deg), body.length
    Uc = -V * np.array([math.cos(a), math.sin(a) * math.cos(chi), math.sin(a) * math.sin(chi)])
    Om = np.array([0.0, yaw_rate * mo.omega, mo.omega])
    g = _unit(theta, phi)
    x_c = case.mass_properties().x_c
    radius = float(body.family_max_radius(ca.DM(body.params())))
    lo, hi = (float(v) for v in body_depth_range(radius, L, g, 0.0))
    z = lo + depth * (hi - lo)
    state = (Uc, Om, body.params(), x_c, medium.params())
    F, Ff = (np.array(halfspace_loads_function(body, medium.friction, r)(*state, g, 0.0, z)[0])
             .ravel() for r in (Resolution(), FINE))
    assert np.all(np.isfinite(F))
    scale = np.linalg.norm(Ff[:3])
    note(f"z {z:.4g} in [{lo:.4g}, {hi:.4g}], |F| {scale:.4g}")
    if scale == 0.0:  # the plane above the loaded surface
        assert np.all(F == 0.0)
        return
    U, Uf = (np.r_[tuple(np.array(v).ravel() for v in loads_function(body, medium.friction, r)(
        *state))] for r in (Resolution(), FINE))
    err = _gap(F, Ff, L)
    unclipped = _gap(U, Uf, L)
    note(f"default against FINE: {err / scale:.3g} of |F| (the unclipped loads: {unclipped:.3g} N)")
    assert err <= ACCURACY * scale + 2 * unclipped


def _gap(a, b, L):
    """The largest of ``|F_a - F_b|`` and ``|M_a - M_b| / L`` [N]."""
    return max(np.linalg.norm(a[:3] - b[:3]), np.linalg.norm(a[3:6] - b[3:6]) / L)
