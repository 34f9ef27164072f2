"""Patch loads (symbolic, exact contact clipping) against mesh loads (element by element).

The two routes share only the traction formula (models/stress.py): the patches integrate the
exact surface with Gauss rules on the loaded pieces; the mesh applies the midpoint rule on
flat triangles and decides contact per element. The faceting error is O(h^2); the elements
cut by the contact boundary add an error that is O(h^2) too here (the traction vanishes
smoothly toward the boundary except for the C1 and friction terms, whose cut-element error
is a line integral of O(h) width times an O(h) mean mis-assignment). Measured on 16..128
subdivisions: order 1.95-2.05 for every body, friction model and attitude up to 85 deg (see
the issue's closing note); the tests hold order > 1.7 and the 64-subdivision error.
"""

import math

import numpy as np
import pytest
from limstab.models.bodies import Cone, FinnedBody, SkirtCone
from limstab.models.loads import patch_loads, planar_state
from limstab.models.medium import Medium, preset
from limstab.models.mesh_loads import mesh_loads

BETA = math.radians(10.0)
V = 400.0
BODIES = {
    "cone": Cone(1.0, BETA),
    "finned": FinnedBody(1.0, BETA, 4, 0.5, math.radians(80)),
    "skirt": SkirtCone(1.0, BETA, 0.6, 0.15),
}
STATES = [(math.radians(2), 0.0), (math.radians(30), 0.3), (math.radians(60), -0.5),
          (math.radians(85), 1.0)]
MEDIA = [Medium(A1=2700.0, C1=4e5, friction="coulomb", k=0.1), preset("clay")]


def _errors(body, medium, alpha, q, resolutions):
    Uc, Om = planar_state(V, alpha, q * V / body.length)
    Fp, Mp = patch_loads(body, medium, 0.7, Uc, Om)
    ref = np.r_[Fp, Mp / body.length]
    scale = np.abs(ref).max()
    errs = []
    for n in resolutions:
        Fm, Mm = mesh_loads(body.mesh(n), medium, 0.7, Uc, Om)
        errs.append(np.abs(np.r_[Fm, Mm / body.length] - ref).max() / scale)
    return np.array(errs)


@pytest.mark.parametrize("kind", list(BODIES))
@pytest.mark.parametrize("medium", MEDIA, ids=lambda m: m.friction)
def test_mesh_converges_to_patches(kind, medium):
    body = BODIES[kind]
    res = [16, 32, 64]
    for alpha, q in STATES:
        e = _errors(body, medium, alpha, q, res)
        order = np.log2(e[:-1] / e[1:])
        # second order on the last doubling; at 64 subdivisions the measured relative error
        # is 3e-4..4e-3 (largest at alpha = 2 deg, where the drag dominates the scale)
        assert order[-1] > 1.7, (kind, alpha, q, e)
        assert e[-1] < 6e-3, (kind, alpha, q, e)


def test_full_contact_is_second_order():
    body = BODIES["cone"]
    e = _errors(body, MEDIA[0], math.radians(3), 0.0, [16, 32, 64])
    order = np.log2(e[:-1] / e[1:])
    assert order.min() > 1.8, e
