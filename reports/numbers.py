"""Number formats, in one place for the reports and the command line: the design report's
summary and its tests read the same precision (:data:`KEY_FORMATS`), every page prints its
numbers with :func:`sig`, :func:`num` or :func:`fmt`, and ``limstab``'s plain-text output
uses :func:`fmt` with the JSON's words and precision (``fmt(v, 6, "null")``).
"""

from __future__ import annotations

import math

KEY_FORMATS = {"fins": "d", "fin_vertex": ".5f", "fin_gamma_deg": ".4f", "span": ".5f",
               "base_area": ".5g", "margin": "+.5f", "static_margin": "+.5f",
               "critical_mass": "sig5", "drag": "sig5", "depth": "sig5", "density": "sig5",
               "x_c": ".5f"}
"""How the summary prints each key number of ``result_json()['best']``: a format spec, or
``sigN`` (N significant digits in fixed notation, :func:`sig`)."""


def sig(v: float, n: int = 5) -> str:
    """``v`` to ``n`` significant digits without an exponent for ``1e-3 <= |v| < 1e7`` (a table
    column of 14800, 8111.9, 216040 instead of 2.1604e+05), else ``.{n}g``."""
    if v == 0 or not 1e-3 <= abs(v) < 1e7:
        return f"{v:.{n}g}"
    digits = math.floor(math.log10(abs(v))) + 1
    return f"{v:.{max(0, n - digits)}f}"


def num(v, spec: str, missing: str = "n/a") -> str:
    """``format(v, spec)`` (``sigN``: :func:`sig`), or ``missing`` where a failed row has
    no value."""
    if v is None:
        return missing
    if spec.startswith("sig"):
        return sig(v, int(spec[3:]))
    return format(v, spec)


def fmt(v, nd: int = 4, missing: str = "none") -> str:
    """``v`` for a reader: a float to ``nd`` significant digits, a bool as yes/no, a list or
    tuple in parentheses (each item so), ``missing`` for None, anything else by ``str``.

    Example
    -------
    >>> fmt(0.0512345), fmt(None), fmt((1.5, None, True), 6, "null")
    ('0.05123', 'none', '(1.5, null, yes)')
    """
    if v is None:
        return missing
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return f"{v:.{nd}g}"
    if isinstance(v, (list, tuple)):
        return "(" + ", ".join(fmt(x, nd, missing) for x in v) + ")"
    return str(v)
