"""Elementary functions with finite derivatives at their branch points, for CasADi graphs.

``sqrt(y)`` at ``y = 0`` and ``arccos(c)`` at ``c = +-1`` have infinite slopes. In an
algorithmic derivative an infinite partial times a zero seed is NaN, and it spreads to every
output of a Function whose geometry touches such a point: the ribbed bodies and pyramids
(``x_f = 0``, where the ridge lies on the cone, ``r_f = rho`` and ``eta = arccos(1)``) gave
``Y_a = NaN``. These versions evaluate the function at a harmless point where the argument is
outside the open domain and select the branch after ("double where"), so both forward and
reverse derivatives there are 0, the one-sided derivative from inside the domain is the true
one, and every value is the true (clipped) value::

    safe_sqrt(y)  = sqrt(max(y, 0)),                 d/dy = 0 for y <= 0
    safe_acos(c)  = arccos(min(max(c, -1), 1)),       d/dc = 0 for |c| >= 1

Where a quantity's true slope is infinite (e.g. a fin's section in ``x_f`` at ``x_f = 0``) the
derivative at the point itself is 0, not infinity; the design NLP keeps ``x_f >= 1e-5 L``
(:mod:`design.nlp`), where every slope is finite and exact.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

__all__ = ["clip", "safe_sqrt", "safe_acos", "acos_one_minus"]


def clip(v, lo, hi):
    """``min(max(v, lo), hi)`` (CasADi ``fmin``/``fmax``)."""
    return ca.fmin(ca.fmax(v, lo), hi)


def safe_sqrt(y):
    """``sqrt(max(y, 0))`` with zero derivative for ``y <= 0`` (module docstring)."""
    inside = y > 0
    return ca.if_else(inside, ca.sqrt(ca.if_else(inside, y, 1.0)), 0.0)


def safe_acos(c):
    """``arccos(clip(c, -1, 1))`` [rad] with zero derivative for ``|c| >= 1``."""
    inside = ca.logic_and(c > -1.0, c < 1.0)
    inner = ca.acos(ca.if_else(inside, c, 0.0))
    return ca.if_else(inside, inner, ca.if_else(c >= 1.0, 0.0, math.pi))


def acos_one_minus(e):
    """``arccos(1 - e)`` [rad] as ``2 arcsin(sqrt(e/2))``, ``e`` clipped to [0, 2], with zero
    derivative for ``e <= 0`` (:func:`safe_sqrt`). Near ``e = 0`` the plain ``arccos`` of the
    rounded ``1 - e`` is ill-conditioned: a relative error ``u`` of its argument moves it by
    ``u / sqrt(2e)`` (7e-9 rad at ``e = 2e-16``: a finned body with ``x_f`` at round-off scale
    had its drag off ``f S`` by 7e-12, found by the property tests); this form is accurate to
    a few ``u`` relative. Outside (0, 2) the value is selected, not computed, so an undefined
    ``e`` (0/0 at a fin's vertex station) has a zero derivative and the value pi, as
    :func:`safe_acos` of an undefined argument (a ``fmin`` let the NaN into the Jacobian:
    ``Y_a = nan`` for every finned body with ``x_f = 0``)."""
    inside = ca.logic_and(e > 0.0, e < 2.0)
    inner = 2.0 * ca.asin(ca.sqrt(ca.if_else(inside, e, 1.0) / 2.0))
    return ca.if_else(inside, inner, ca.if_else(e <= 0.0, 0.0, math.pi))


def is_symbolic(*xs) -> bool:
    """True if any argument is a CasADi symbol or expression (SX or MX)."""
    return any(isinstance(x, (ca.SX, ca.MX)) for x in xs)


def backend(*xs):
    """The module of elementary functions for the arguments: ``casadi`` for a symbolic one,
    else ``numpy`` (floats and arrays), so a closed form is written once for both."""
    return ca if is_symbolic(*xs) else np
