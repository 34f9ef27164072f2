"""Volume moments of a body: the one record the body families (closed forms) and the mesh
(the divergence theorem) both fill, in a module of its own so that neither imports the
other for it."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["VolumeMoments"]

Expr = object  # a float, numpy value or CasADi expression


@dataclass(frozen=True)
class VolumeMoments:
    """Geometric moments of the body volume [m^3 .. m^5] (homogeneous unit density).

    ``V = int dV``, ``Sx = int x dV``, ``Sxx = int x^2 dV``, ``Syy = int y^2 dV``,
    ``Szz = int z^2 dV``, ``Syz = int y z dV``.
    """

    V: Expr
    Sx: Expr
    Sxx: Expr
    Syy: Expr
    Szz: Expr
    Syz: Expr

    def __add__(self, o: VolumeMoments) -> VolumeMoments:
        return VolumeMoments(*(a + b for a, b in zip(self.astuple(), o.astuple())))

    def astuple(self):
        return (self.V, self.Sx, self.Sxx, self.Syy, self.Szz, self.Syz)
