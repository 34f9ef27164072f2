"""limstab: stability of motion of slender bodies in dense media (local interaction model).

``import limstab as ls`` gives the public API in one namespace: the physics of
:mod:`limstab.models` (media, body families, loads, stability, motion, penetration) and the
design layer of :mod:`limstab.design` (the penetrator, the design problem, case files, jobs).
Names are imported on first use, so ``import limstab`` (and ``limstab --help``) costs nothing
until a name is used. The layers stay as they are (models <- reports <- design); this
namespace only re-exports them, so it sits above all three (in the source tree it lives in
``design/api``; installed it is ``limstab/__init__.py``).

>>> import limstab as ls
>>> clay = ls.preset("clay")
>>> cone = ls.Cone(length=1.0, beta=ls.drag_optimum_angle(600.0, clay))
>>> pen = ls.Penetrator.of(cone, clay, mass=9.0)
>>> round(pen.mass_properties.x_c / cone.length, 6)   # a homogeneous cone: 3L/4
0.75
"""

from limstab.design import __all__ as _design_names
from limstab.models import __all__ as _model_names
from limstab.models.exports import lazy_exports

_EXPORTS = {**{n: "models" for n in _model_names}, **{n: "design" for n in _design_names}}
__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS, globals())
