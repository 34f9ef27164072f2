"""Results as plain data: the one place where numbers become JSON-ready values.

Every result object's ``to_dict()`` is :func:`record` of its named fields; the command line's
JSON goes through :func:`json_ready`, which also refuses non-finite numbers (JSON has no NaN
or infinity: one would be a bug, not a result).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["plain", "record", "json_ready"]


def plain(v):
    """``v`` as JSON-ready Python data: NumPy scalars and arrays to floats and lists, a complex
    number to ``[re, im]``, tuples to lists, objects with ``to_dict`` to their dict."""
    if v is None or isinstance(v, (bool, str, int)):
        return v
    if isinstance(v, (complex, np.complexfloating)):
        return [float(v.real), float(v.imag)]
    if isinstance(v, (float, np.floating)):
        return float(v)
    if isinstance(v, (np.integer, np.bool_)):
        return v.item()
    if isinstance(v, np.ndarray):
        return [plain(x) for x in v.tolist()] if v.dtype.kind != "c" else [plain(x) for x in v]
    if isinstance(v, (list, tuple)):
        return [plain(x) for x in v]
    if isinstance(v, dict):
        return {str(k): plain(x) for k, x in v.items()}
    if hasattr(v, "to_dict"):
        return v.to_dict()
    raise TypeError(f"no plain form for {type(v).__name__}")


def record(obj, names) -> dict:
    """``{name: plain(obj.name)}`` for the given attribute (field or property) names."""
    return {n: plain(getattr(obj, n)) for n in names}


def json_ready(result, where: str = "result"):
    """``result`` unchanged, after checking that no number in it is NaN or infinite
    (``RuntimeError`` naming the key otherwise)."""
    if isinstance(result, dict):
        for k, v in result.items():
            json_ready(v, f"{where}.{k}")
    elif isinstance(result, (list, tuple)):
        for i, v in enumerate(result):
            json_ready(v, f"{where}[{i}]")
    elif isinstance(result, float) and not math.isfinite(result):
        raise RuntimeError(f"{where} = {result} is not finite")
    return result
