"""The robust design problem of a design case with ``[dispersion]`` (theory section 11):
its scatter box and speed range, given in the case or derived from the dispersion (the
central 95 % of each scattered coefficient and of the impact speed), and the spec of the
nominal design when the case's own objective is the robust one. Light: reading a case calls
:func:`robust_spec` to name a bad box before any work.
"""

from __future__ import annotations

from dataclasses import replace

from limstab.models.errors import InputError

from ..nlp import BOX_KEYS

__all__ = ["CENTRAL", "robust_spec", "nominal_spec", "derived_box", "derived_speeds",
           "first_medium_layer", "sources"]

CENTRAL = (0.025, 0.975)
"""The quantiles of a scattered input that bound the derived box and speed range."""


def first_medium_layer(case) -> int:
    """The index of the first target layer with a medium (the one the body enters first)."""
    return next(i for i, la in enumerate(case.target.layers) if la.medium is not None)


def _central(dist) -> tuple:
    return (dist.value(CENTRAL[0]), dist.value(CENTRAL[1]))


def derived_box(case) -> tuple:
    """``((name, low, high), ...)`` (A1 [kg/m^3], C1 [Pa], k [-]): ``[design.medium_box]``,
    else the central 95 % of the dispersion of the first medium layer's A1, C1 and k (a
    ``fixed`` coefficient does not scatter; a k dispersion needs a layer with k, checked
    when the case is read)."""
    if case.spec.medium_box:
        return case.spec.medium_box
    j = first_medium_layer(case)
    out = []
    for key in BOX_KEYS:
        d = case.dispersion.get(f"target.layer[{j}].{key}")
        if d is not None and d.kind != "fixed":
            out.append((key, *_central(d)))
    return tuple(out)


def derived_speeds(case) -> tuple | None:
    """``(speed_min, speed_max)`` [m/s]: the case's, else the central 95 % of the dispersion
    of ``impact.velocity`` (None if neither). One of the case's two alone is an error."""
    sp = case.spec
    if (sp.speed_min is None) != (sp.speed_max is None):
        given, missing = (("speed_min", "speed_max") if sp.speed_min is not None
                          else ("speed_max", "speed_min"))
        raise InputError(f"design.{given} is given without design.{missing}: the robust "
                         "design takes both, or neither (then the central 95 % of the "
                         "impact.velocity dispersion)")
    if sp.speed_min and sp.speed_max:
        return (sp.speed_min, sp.speed_max)
    d = case.dispersion.get("impact.velocity")
    if d is None or d.kind == "fixed":
        return None
    return _central(d)


def robust_spec(case):
    """The :class:`limstab.design.nlp.DesignSpec` of the robust design (module docstring),
    or ``(None, why)`` as ``(spec, note)``: ``spec`` None and ``note`` saying what is
    missing when there is no box or no speed range. Raises InputError for a box whose corner
    is not a medium."""
    sp = case.spec
    if sp.objective == "margin_robust":
        return sp, ""
    box, speeds = derived_box(case), derived_speeds(case)
    missing = [what for what, ok in (
        ("a scatter box of the medium ([design.medium_box], or a dispersion of A1, C1 or k of "
         f"target.layer[{first_medium_layer(case)}])", box),
        ("a speed range (design.speed_min and speed_max, or a dispersion of impact.velocity)",
         speeds)) if not ok]
    if missing:
        return None, ("no robust design: margin_robust needs " + " and ".join(missing))
    spec = replace(sp, objective="margin_robust", medium_box=box, speed_min=speeds[0],
                   speed_max=speeds[1], margin_target=None)
    # every corner a medium: the dispersion's ranges are the medium's, so a derived box
    # always is; the case's own box is checked with its name
    spec.corner_media(case.medium)
    return spec, ""


def nominal_spec(case):
    """The spec of the nominal design when the case's objective is ``margin_robust``: the
    ``margin`` objective at the design speed (no box, no speed range)."""
    return replace(case.spec, objective="margin", medium_box=(), speed_min=None,
                   speed_max=None)


def sources(case) -> str:
    """Where the robust problem's box and speeds come from, in words (for the report)."""
    j = first_medium_layer(case)
    sp = case.spec
    box = ("the case's [design.medium_box]" if sp.medium_box else
           f"the central 95 % of the dispersion of target.layer[{j}]")
    speeds = ("the case's speed_min and speed_max" if sp.speed_min and sp.speed_max else
              "the central 95 % of the dispersion of impact.velocity")
    return f"box: {box}; speeds: {speeds}"
