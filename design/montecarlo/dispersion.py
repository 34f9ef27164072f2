"""Scattered inputs for a Monte Carlo of impacts (theory section 11): distributions and a
sample stream that depends only on the seed and the sample's index.

A ``[dispersion]`` table names case parameters by their case-file keys and gives each a
distribution::

    [dispersion]
    "impact.velocity" = { dist = "normal", mean = 600.0, std = 20.0 }
    "impact.obliquity_deg" = { dist = "uniform", low = 0.0, high = 30.0 }
    "target.layer[0].C1" = { dist = "normal", mean = 1.6e5, std = 3.0e4 }
    "mass.mass" = { dist = "fixed", value = 9.45 }

A normal distribution is truncated to the parameter's valid range (:data:`PARAMETERS`): it is
the normal conditioned on that range, drawn by the inverse of its distribution function. Sample
``i`` of seed ``s`` draws one uniform number per parameter, in the sorted order of the names,
from ``numpy.random.default_rng(SeedSequence(s, spawn_key=(i,)))``: the same values for any
number of workers and any order of computation.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np
from limstab.models.errors import InputError
from scipy.special import ndtr, ndtri

__all__ = ["Distribution", "PARAMETERS", "parse_dispersion", "sample_inputs", "valid_range",
           "apply_sample"]

PARAMETERS = {
    "impact.velocity": (0.0, math.inf, True, True),
    "impact.obliquity_deg": (0.0, 90.0, False, True),
    "impact.alpha_deg": (-90.0, 90.0, True, True),
    "impact.attack_plane_deg": (-math.inf, math.inf, True, True),
    "impact.omega": (-math.inf, math.inf, True, True),
    "impact.roll_deg": (-math.inf, math.inf, True, True),
    "target.layer[i].A1": (0.0, math.inf, True, True),
    "target.layer[i].C1": (0.0, math.inf, False, True),
    "target.layer[i].k": (0.0, 5.0, False, False),
    "mass.mass": (0.0, math.inf, True, True),
    "mass.x_c": (0.0, math.inf, True, True),
}
"""The parameters that may scatter, with their valid ranges ``(lo, hi, lo_open, hi_open)``
(units as in the case file: m/s, deg, rad/s, kg/m^3, Pa, kg, m); ``layer[i]`` for any layer.
``mass.x_c`` is further bounded by the body's length."""
_LAYER = re.compile(r"^target\.layer\[(\d+)\]\.(A1|C1|k)$")
KINDS = ("normal", "uniform", "fixed")


def valid_range(name: str) -> tuple:
    """``(lo, hi, lo_open, hi_open)`` of a dispersible parameter (InputError if it is not)."""
    m = _LAYER.match(name)
    key = f"target.layer[i].{m.group(2)}" if m else name
    if key not in PARAMETERS:
        raise InputError(f"dispersion: {name!r} cannot scatter; allowed: "
                         + ", ".join(PARAMETERS))
    return PARAMETERS[key]


def _range_text(lo, hi, lo_open, hi_open) -> str:
    return f"{'(' if lo_open else '['}{lo:g}, {hi:g}{')' if hi_open else ']'}"


@dataclass(frozen=True)
class Distribution:
    """One parameter's scatter: ``kind`` (:data:`KINDS`), ``a`` and ``b`` (normal: mean and
    standard deviation; uniform: low and high; fixed: the value twice), and the valid range
    ``lo``, ``hi`` the normal is truncated to."""

    name: str
    kind: str
    a: float
    b: float
    lo: float = -math.inf
    hi: float = math.inf

    def value(self, u: float) -> float:
        """The value at the uniform number ``u`` in (0, 1) (the inverse distribution
        function; a truncated normal's by ``ndtri`` of the rescaled ``u``)."""
        if self.kind == "fixed":
            return self.a
        if self.kind == "uniform":
            return self.a + (self.b - self.a) * u
        p_lo = ndtr((self.lo - self.a) / self.b) if math.isfinite(self.lo) else 0.0
        p_hi = ndtr((self.hi - self.a) / self.b) if math.isfinite(self.hi) else 1.0
        x = self.a + self.b * float(ndtri(p_lo + (p_hi - p_lo) * u))
        # round-off at the ends of the range: stay strictly inside it
        return min(max(x, np.nextafter(self.lo, math.inf)), np.nextafter(self.hi, -math.inf))

    def to_dict(self) -> dict:
        keys = {"normal": ("mean", "std"), "uniform": ("low", "high"), "fixed": ("value",)}
        return {"dist": self.kind, **dict(zip(keys[self.kind], (self.a, self.b)))}


def _number(name, t, key) -> float:
    v = t.get(key)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise InputError(f"dispersion.{name}.{key} = {v!r} must be a finite number")
    return float(v)


def _inside(x, lo, hi, lo_open, hi_open) -> bool:
    return (x > lo if lo_open else x >= lo) and (x < hi if hi_open else x <= hi)


def parse_dispersion(table: dict, n_layers: int, length: float | None = None,
                     media: tuple | None = None) -> dict:
    """The distributions of a ``[dispersion]`` table (module docstring): name ->
    :class:`Distribution`, checked against the case (``n_layers`` target layers, the body
    ``length`` [m] bounding ``mass.x_c``; ``media``: each layer's Medium or None for a void
    one, where a layer's coefficient must have something to scatter). Each error names the
    parameter and its range."""
    if not isinstance(table, dict):
        raise InputError(f"dispersion must be a table [dispersion], got {table!r}")
    out = {}
    for name in sorted(table):
        t = table[name]
        lo, hi, lo_open, hi_open = valid_range(name)
        m = _LAYER.match(name)
        if m and int(m.group(1)) >= n_layers:
            raise InputError(f"dispersion: {name!r}: the target has {n_layers} layers "
                             f"(indices 0 to {n_layers - 1})")
        if m and media is not None:
            med = media[int(m.group(1))]
            if med is None:
                raise InputError(f"dispersion: {name!r}: layer {m.group(1)} is void; only a "
                                 "layer with a medium has coefficients to scatter")
            if m.group(2) == "k" and not med.uses("k"):
                raise InputError(f"dispersion: {name!r}: layer {m.group(1)}'s friction model "
                                 f"{med.friction!r} has no k; scatter k only with coulomb or "
                                 "mixed friction")
        if name == "mass.x_c" and length is not None:
            hi = float(length)
        if not isinstance(t, dict):
            raise InputError(f"dispersion.{name} = {t!r} must be a table such as "
                             "{ dist = \"normal\", mean = ..., std = ... }")
        kind = t.get("dist")
        if kind not in KINDS:
            raise InputError(f"dispersion.{name}.dist = {kind!r}; allowed: {', '.join(KINDS)}")
        keys = {"normal": ("mean", "std"), "uniform": ("low", "high"), "fixed": ("value",)}[kind]
        extra = sorted(set(t) - {"dist", *keys})
        if extra:
            raise InputError(f"dispersion.{name}: unknown key(s) {', '.join(extra)} for "
                             f"dist = {kind!r} (it takes {', '.join(keys)})")
        vals = [_number(name, t, k) for k in keys]
        rng = _range_text(lo, hi, lo_open, hi_open)
        if kind == "normal":
            mean, std = vals
            if not std > 0:
                raise InputError(f"dispersion.{name}.std = {std:g} must be > 0 (use "
                                 "dist = \"fixed\" for no scatter)")
            if not _inside(mean, lo, hi, lo_open, hi_open):
                raise InputError(f"dispersion.{name}.mean = {mean:g} is outside the valid "
                                 f"range {rng}")
            out[name] = Distribution(name, kind, mean, std, lo, hi)
        elif kind == "uniform":
            low, high = vals
            if not low < high:
                raise InputError(f"dispersion.{name}: low = {low:g} must be below high = "
                                 f"{high:g}")
            for k, v in (("low", low), ("high", high)):
                if not _inside(v, lo, hi, False, False) or (
                        (lo_open and v == lo and k == "low") or (hi_open and v == hi)):
                    raise InputError(f"dispersion.{name}.{k} = {v:g} is outside the valid "
                                     f"range {rng}")
            out[name] = Distribution(name, kind, low, high, lo, hi)
        else:
            (value,) = vals
            if not _inside(value, lo, hi, lo_open, hi_open):
                raise InputError(f"dispersion.{name}.value = {value:g} is outside the valid "
                                 f"range {rng}")
            out[name] = Distribution(name, kind, value, value, lo, hi)
    return out


def sample_inputs(dists: dict, seed: int, index: int) -> dict:
    """Sample ``index`` (>= 0) of ``seed``: name -> value, one uniform number per parameter in
    the sorted order of the names from the counter-based stream of (seed, index)."""
    if not (isinstance(seed, int) and seed >= 0):
        raise InputError(f"seed = {seed!r} must be an integer >= 0")
    if not (isinstance(index, (int, np.integer)) and index >= 0):
        raise InputError(f"sample index = {index!r} must be an integer >= 0")
    names = sorted(dists)
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(int(index),)))
    u = rng.random(len(names))
    # (0, 1): random() is in [0, 1); 0 maps a half-open range's end, so nudge it inside
    u = np.where(u == 0.0, np.nextafter(0.0, 1.0), u)
    return {n: dists[n].value(float(ui)) for n, ui in zip(names, u)}


_IMPACT_FIELDS = {"velocity": ("velocity", 1.0), "obliquity_deg": ("obliquity", math.pi / 180),
                  "alpha_deg": ("alpha", math.pi / 180),
                  "attack_plane_deg": ("attack_plane", math.pi / 180),
                  "omega": ("omega", 1.0), "roll_deg": ("roll", math.pi / 180)}


def apply_sample(case, values: dict):
    """The impact case (:class:`limstab.design.case.penetration.PenetrationCase`) with the
    sampled ``values`` (name -> value, case-file units) in place of its own: the impact state,
    a layer's medium coefficients, the mass (a sampled ``mass.mass`` replaces a density) and
    the centre of mass. Every value is checked as in a case file."""
    from dataclasses import replace

    from limstab.models.target import Layer, Target

    imp, layers, mass = {}, list(case.target.layers), {}
    for name, v in values.items():
        if name.startswith("impact."):
            attr, unit = _IMPACT_FIELDS[name[len("impact."):]]
            imp[attr] = v * unit
        elif name.startswith("target.layer["):
            m = _LAYER.match(name)
            i, key = int(m.group(1)), m.group(2)
            if layers[i].medium is None:
                raise InputError(f"dispersion: {name!r}: layer {i} is void")
            layers[i] = Layer(layers[i].medium.with_(**{key: v}), layers[i].thickness)
        elif name == "mass.mass":
            mass.update(mass=v, density=None)
        else:
            mass["x_c"] = v
    return replace(case, impact=replace(case.impact, **imp), target=Target(tuple(layers)),
                   mass=replace(case.mass, **mass))
