"""The default 4-fin design of `limstab design` as a script of its own, through ls.Opti.

The fin vertex x_f and the fin angle gamma are decision variables; the body gives its base
area and its validity (the ridge before the base, no overlap) as expressions, the penetrator
its margin of stability of motion Delta. Run: ``python examples/opti_default_design.py``
(a few seconds). Prints the optimum and Delta at the default quadrature.
"""

import math

import limstab as ls

clay = ls.preset("clay")                     # A1 = 2700 kg/m^3, C1 = 0.42 MPa, mixed friction
V = 600.0                                    # design speed [m/s]
beta = ls.drag_optimum_angle(V, clay)        # nose and fin planes at the drag optimum
opti = ls.Opti()
body = ls.FinnedBody(length=1.0, beta=beta, fins=4,
                     fin_vertex=opti.variable(0.5, lower_bound=0.0, upper_bound=1.0),
                     fin_gamma=opti.variable(math.radians(80.0), lower_bound=math.radians(1.0),
                                             upper_bound=math.radians(85.0)))
opti.subject_to(body.geometry_constraints())             # named rows: ridge, overlap, x_f > 0
opti.subject_to(body.base_area == 0.005)                 # S [m^2]
pen = ls.Penetrator.of(body, clay, mass=9.0)             # homogeneous, 9 kg
opti.maximize(pen.stability(V).margin)
sol = opti.solve()
best = sol(pen)                                          # the numeric penetrator
print(f"{sol}\nx_f = {best.body.fin_vertex:.6f} m, gamma = "
      f"{math.degrees(best.body.fin_gamma):.6f} deg, Delta = {best.stability(V).margin:.9f}")
