"""The report's number formats, in one place: the summary and the tests read the same
precision (:data:`KEY_FORMATS`), and every page prints its numbers with :func:`sig`,
:func:`num` or :func:`fmt`.

The command line (``design/cli.py``) keeps its own ``_fmt``: it prints the JSON's words and
precision (``null`` for a missing value, six significant digits, tuples in parentheses),
where the report's :func:`fmt` prints ``none`` and four digits.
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


def fmt(v, nd=4):
    if v is None:
        return "none"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return f"{v:.{nd}g}"
    return str(v)
