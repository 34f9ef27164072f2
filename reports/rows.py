"""The rows of ``limstab design``'s comparison: their keys and their display labels.

A row is keyed by a :class:`Row` (a ``str`` enum, so the key is also its JSON name) or, for
the ribbed bodies (one per fin count), by :func:`ribbed_key`. The words a reader sees ("skirt
(same Delta)") are :func:`label`'s, here and nowhere else: the design layer, the JSON and the
tests use the keys. The module lives in ``reports`` because both layers need it and the
design layer may import the report's, not the other way round.

Example
-------
>>> from limstab.reports.rows import Row, label, ribbed_key
>>> Row.SKIRT_SAME_MARGIN == "skirt_same_margin", label(Row.SKIRT_SAME_MARGIN)
(True, 'skirt (same Delta)')
>>> ribbed_key(4), label(ribbed_key(4))
('ribbed_4', 'ribbed, 4 ribs')
"""

from __future__ import annotations

from enum import Enum

__all__ = ["Row", "ribbed_key", "is_ribbed", "label", "SIMULATED", "IMPACTED", "OGIVE_CRH"]


class Row(str, Enum):
    """The comparison rows with one body each (:func:`ribbed_key` for the ribbed ones)."""

    FINNED = "finned"
    """The designed finned optimum body (the best fin count)."""
    CONE = "cone"
    """The optimum cone of the same length and mass."""
    SKIRT_SAME_MARGIN = "skirt_same_margin"
    """The least-drag cone with a skirt that reaches the designed body's Delta."""
    SKIRT_BEST_MARGIN = "skirt_best_margin"
    """The cone with a skirt of the largest Delta."""
    OGIVE = "ogive"
    """The conventional penetrator: a tangent ogive on a shank of the same L and S."""

    def __str__(self) -> str:
        return self.value


OGIVE_CRH = 3.0
"""The calibre radius head of the comparison's ogive (the CRH-3 tangent ogive of the
published test series, design/cases/validation); its label names it."""
_LABELS = {Row.FINNED: "finned", Row.CONE: "cone",
           Row.SKIRT_SAME_MARGIN: "skirt (same Delta)",
           Row.SKIRT_BEST_MARGIN: "skirt (best Delta)", Row.OGIVE: f"ogive (CRH {OGIVE_CRH:g})"}
RIBBED = "ribbed_"

SIMULATED = (Row.FINNED, Row.CONE, Row.SKIRT_SAME_MARGIN)
"""The rows whose perturbed motion ``limstab design`` simulates."""
IMPACTED = (Row.FINNED, Row.CONE, Row.SKIRT_SAME_MARGIN, Row.SKIRT_BEST_MARGIN)
"""The candidates of the impact study: the design, the cone and one skirt (the same-Delta
skirt, or the best-Delta one where no skirt reaches the design's Delta)."""


def ribbed_key(fins: int) -> str:
    """The key of the ribbed body with ``fins`` ribs (``"ribbed_4"``)."""
    return f"{RIBBED}{int(fins)}"


def is_ribbed(key: str) -> bool:
    """Whether ``key`` is a ribbed body's (:func:`ribbed_key`)."""
    return str(key).startswith(RIBBED)


def label(key: str) -> str:
    """The display label of a row key (the key itself if it is not a comparison row's, e.g.
    a body named by a script)."""
    try:
        return _LABELS[Row(key)]
    except ValueError:
        pass
    if is_ribbed(key) and key[len(RIBBED):].isdigit():
        return f"ribbed, {key[len(RIBBED):]} ribs"
    return str(key)
