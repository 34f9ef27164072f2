"""Seed claim 2 as a sweep: the margin of stability of motion of an optimum cone in clay
against its mass (fixed shape and radius of gyration), with the critical mass.

Run: ``python -m limstab.design.examples.margin_vs_mass [figure.png]``.
"""

import sys

import numpy as np
from limstab.models.bodies import Cone
from limstab.models.bodies.base import MassProperties
from limstab.models.medium import preset
from limstab.models.optimum import drag_optimum_angle
from limstab.models.stability import linear_stability

clay = preset("clay")
V = 600.0
cone = Cone(1.0, drag_optimum_angle(V, clay))
steel = cone.mass_properties(density=7850.0)
masses = np.geomspace(0.2, 5.0, 25) * steel.mass
margins = []
for m in masses:  # same shape, x_c and radius of gyration: the inertia scales with the mass
    s = m / steel.mass
    mp = MassProperties(mass=m, density=steel.density * s, volume=steel.volume,
                        x_c=steel.x_c, inertia=steel.inertia * s, homogeneous=False)
    margins.append(linear_stability(cone, clay, mp, V).margin)
m_cr = linear_stability(cone, clay, steel, V).critical_mass
print(f"critical mass {m_cr:.4g} kg (steel cone: {steel.mass:.4g} kg)")
for m, d in zip(masses[::6], margins[::6]):
    print(f"  m = {m:8.4g} kg   Delta = {d:+.4f}")
if len(sys.argv) > 1:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.semilogx(masses, margins)
    ax.axhline(0, color="0.5", lw=0.8)
    ax.axvline(m_cr, color="C3", ls="--", label=f"m_cr = {m_cr:.3g} kg")
    ax.set_xlabel("mass [kg]")
    ax.set_ylabel("Delta")
    ax.legend()
    fig.savefig(sys.argv[1], dpi=120)
