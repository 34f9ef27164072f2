"""Hypothesis strategies over the valid input space of a case file (docs/guide/case-files.md).

Every strategy draws the TOML tables of a case as plain dicts, so a drawn case goes through
the same reader as a user's file (:func:`design.case.parse_case`). The ranges are those a
user of the field meets, not only the defaults:

* media: the three presets (optionally with another friction model), or raw coefficients
  ``A1`` 200..20 000 kg/m^3, ``C1`` 0 or 1 kPa..500 MPa, any of the five friction models;
* bodies: optimum cones; finned bodies with N = 2..16, ``x_f`` from 0 (pyramids and ribbed
  bodies, drawn often) to 0.9 L and gamma anywhere in its valid range up to the no-overlap
  limit (drawn at the limit often); cones with a skirt; half-angles 0.5..40 deg; lengths
  0.05..5 m;
* masses by density 500..20 000 kg/m^3 or by mass; speeds 20..2000 m/s; angles of attack up
  to 60 deg with pitch rates ``|q| = |omega| L / V <= 0.5``.

:func:`budget` scales the number of examples by the Hypothesis profile (``tests/conftest.py``):
1 in CI, 10 with ``LIMSTAB_HYPOTHESIS=thorough``.
"""

from __future__ import annotations

import math
import os

from hypothesis import strategies as st
from limstab.models.medium import FRICTION_PARAMS, PRESETS

FACTOR = {"ci": 1, "thorough": 10, "dev": 1}
FIN_COUNTS = st.integers(2, 16)


def budget(n: int) -> int:
    """``n`` examples in CI, ``10 n`` in the thorough profile."""
    return n * FACTOR.get(os.environ.get("LIMSTAB_HYPOTHESIS", "ci"), 1)


def _friction_keys(draw, friction: str) -> dict:
    out = {}
    if "k" in FRICTION_PARAMS[friction]:
        out["k"] = draw(st.sampled_from([0.0, 0.05, 0.1, 0.3, 1.0]) | st.floats(0.0, 1.0))
    if "tau0" in FRICTION_PARAMS[friction]:
        out["tau0"] = draw(st.floats(0.0, 1e6))
    if "tau_s" in FRICTION_PARAMS[friction]:
        out["tau_s"] = draw(st.floats(1e3, 1e6))
    if "A2" in FRICTION_PARAMS[friction]:  # A2 <= 5 A1 for every A1 >= 200 drawn here
        out["A2"] = draw(st.just(0.0) | st.floats(0.0, 1e3))
        out["C2"] = draw(st.just(0.0) | st.floats(0.0, 1e6))
    return out


@st.composite
def media(draw) -> dict:
    """A ``[medium]`` table."""
    if draw(st.booleans()):
        t = {"preset": draw(st.sampled_from(sorted(PRESETS)))}
        if draw(st.booleans()):
            f = draw(st.sampled_from(sorted(FRICTION_PARAMS)))
            t.update({"friction": f, **_friction_keys(draw, f)})
        return t
    f = draw(st.sampled_from(sorted(FRICTION_PARAMS)))
    return {"A1": draw(st.floats(200.0, 2e4)),
            "C1": draw(st.just(0.0) | st.floats(1e3, 5e8)),
            "friction": f, **_friction_keys(draw, f)}


def overlap_limit(N: int, x_f_over_L: float) -> float:
    """The largest fin gamma [rad] for N fins at ``x_f / L``: no overlap at the base,
    ``gamma <= pi/N + arccos(1 - x_f/L)``, and gamma < 90 deg."""
    return min(math.pi / N + math.acos(1 - x_f_over_L), math.radians(89.9))


@st.composite
def finned_keys(draw, fins=FIN_COUNTS, length: float = 1.0) -> dict:
    """The finned keys of a ``[body]`` table: ``fins``, ``fin_vertex``, ``fin_gamma_deg``,
    ``fin_phase_deg``; ``x_f = 0`` and gamma at the overlap limit are drawn often."""
    N = draw(fins)
    xr = draw(st.just(0.0) | st.floats(0.0, 0.9))
    eta = math.acos(1 - xr)
    hi = overlap_limit(N, xr)
    u = draw(st.just(1.0) | st.floats(0.02, 1.0))
    gamma = eta + u * (hi - eta)
    if gamma <= eta:  # the ridge must start before the base: x* < L
        gamma = eta + 0.02 * (hi - eta)
    return {"fins": N, "fin_vertex": xr * length, "fin_gamma_deg": math.degrees(gamma),
            "fin_phase_deg": draw(st.just(0.0) | st.floats(-180.0, 180.0))}


@st.composite
def bodies(draw, kinds=("cone", "finned", "skirt"), fins=FIN_COUNTS) -> dict:
    """A ``[body]`` table with a given half-angle (``beta_deg``)."""
    kind = draw(st.sampled_from(kinds + tuple(k for k in kinds if k == "finned")))
    L = draw(st.just(1.0) | st.floats(0.05, 5.0))
    beta = draw(st.floats(0.5, 40.0))
    t = {"kind": kind, "length": L, "beta_deg": beta}
    if kind == "finned":
        t.update(draw(finned_keys(fins, L)))
    elif kind == "skirt":
        S_oc = math.pi * (L * math.tan(math.radians(beta))) ** 2
        t.update({"skirt_start": draw(st.floats(0.05, 0.95)) * L,
                  "base_area": S_oc * draw(st.floats(1.05, 4.0))})
    return t


@st.composite
def masses(draw) -> dict:
    """A ``[mass]`` table (homogeneous)."""
    if draw(st.booleans()):
        return {"density": draw(st.floats(500.0, 2e4))}
    return {"mass": draw(st.floats(0.01, 1000.0))}


@st.composite
def motions(draw, length: float, attitude: bool = True) -> dict:
    """A ``[motion]`` table: speed, angle of attack up to 60 deg, pitch rate |q| <= 0.5."""
    V = draw(st.sampled_from([20.0, 2000.0]) | st.floats(20.0, 2000.0))
    if not attitude:
        return {"velocity": V}
    q = draw(st.just(0.0) | st.floats(-0.5, 0.5))
    return {"velocity": V, "alpha_deg": draw(st.just(0.0) | st.floats(-60.0, 60.0)),
            "omega": q * V / length}


@st.composite
def cases(draw, kinds=("cone", "finned", "skirt"), fins=FIN_COUNTS,
          attitude: bool = True) -> dict:
    """A whole case (dict of tables) for :func:`design.case.parse_case`."""
    body = draw(bodies(kinds, fins))
    return {"medium": draw(media()), "body": body, "mass": draw(masses()),
            "motion": draw(motions(body["length"], attitude))}
