"""A layered target behind a free surface (theory section 10).

Target frame (inertial): origin at the impact point on the free surface, ``e_Z`` the unit
normal into the target, so a point at ``X`` has the depth ``Z = X . e_Z``. Layer ``j``
occupies ``z_j <= Z < z_{j+1}``, ``z_0 = 0``; the last layer may be a half-space
(``thickness = inf``). A layer is a LIM medium (its own ``A1``, ``C1`` and friction) or void
(an air gap, no stress); ``Z < 0`` is void. Gravity is neglected.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .errors import InputError
from .medium import Medium, check_finite

__all__ = ["Layer", "Target", "half_space", "DEEP"]

DEEP = 1e12
"""m: the depth that stands for the bottom of a half-space inside the load graphs (a finite
number keeps every expression finite; no body reaches it)."""


@dataclass(frozen=True)
class Layer:
    """One layer: ``medium`` (a :class:`~limstab.models.medium.Medium`, or None for a void
    gap) and ``thickness`` [m] (``math.inf`` for a half-space, allowed only last)."""

    medium: Medium | None
    thickness: float = math.inf

    def __post_init__(self):
        if self.medium is not None and not isinstance(self.medium, Medium):
            raise InputError(f"target.layer.medium must be a Medium or None (void), got "
                             f"{self.medium!r}")
        if not (isinstance(self.thickness, (int, float)) and not isinstance(self.thickness, bool)):
            raise InputError(f"target.layer.thickness = {self.thickness!r} must be a number [m]")
        if math.isinf(self.thickness) and self.thickness > 0:
            return
        check_finite("target.layer.thickness", self.thickness, 0.0, None, lo_open=True)

    @property
    def void(self) -> bool:
        return self.medium is None


@dataclass(frozen=True)
class Target:
    """Layers from the free surface down (at least one; only the last may be infinite)."""

    layers: tuple

    def __post_init__(self):
        layers = tuple(self.layers)
        object.__setattr__(self, "layers", layers)
        if not layers:
            raise InputError("target: at least one [[target.layer]] is needed")
        for i, layer in enumerate(layers):
            if not isinstance(layer, Layer):
                raise InputError(f"target.layer[{i}] must be a Layer, got {layer!r}")
            if math.isinf(layer.thickness) and i != len(layers) - 1:
                raise InputError(f"target.layer[{i}].thickness is missing (a half-space): only "
                                 "the last layer may omit its thickness")
        if all(layer.void for layer in layers):
            raise InputError("target: every layer is void; at least one needs a medium")
        if layers[-1].void and math.isinf(layers[-1].thickness):
            raise InputError(f"target.layer[{len(layers) - 1}]: a void half-space behind the "
                             "target is the default; give the void layer a thickness or drop it")

    @property
    def interfaces(self) -> np.ndarray:
        """Depths ``z_0 = 0 < z_1 < ... < z_K`` [m] of the layers' tops and the last bottom
        (``inf`` for a half-space)."""
        return np.concatenate([[0.0], np.cumsum([layer.thickness for layer in self.layers])])

    @property
    def finite(self) -> bool:
        """True if the target has a back face (the last layer has a thickness)."""
        return not math.isinf(self.layers[-1].thickness)

    def loaded_layers(self) -> list:
        """``(index, medium, z_top, z_bottom)`` of the non-void layers (``z_bottom`` [m]
        capped at :data:`DEEP` for a half-space)."""
        z = self.interfaces
        return [(i, layer.medium, float(z[i]), float(min(z[i + 1], DEEP)))
                for i, layer in enumerate(self.layers) if not layer.void]

    def structure(self) -> tuple:
        """The friction model of each non-void layer: the structure of the load graph."""
        return tuple(m.friction for _, m, _, _ in self.loaded_layers())

    def medium_at(self, Z: float) -> Medium | None:
        """The medium at depth ``Z`` [m] (None: void, above the surface or in a gap)."""
        if Z < 0:
            return None
        z = self.interfaces
        for i, layer in enumerate(self.layers):
            if z[i] <= Z < z[i + 1]:
                return layer.medium
        return None


def half_space(medium: Medium) -> Target:
    """A target that is one half-space of ``medium``."""
    return Target((Layer(medium),))
