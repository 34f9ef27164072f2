"""Impact cases shared by the integration tests."""

MONTECARLO_CASE = """
[body]
kind = "cone"
length = 1.0
beta_deg = 8.0
[mass]
density = 7850.0
[[target.layer]]
preset = "clay"
thickness = 0.5
[[target.layer]]
preset = "concrete"
[impact]
velocity = 300.0
obliquity_deg = 30.0
[dispersion]
"impact.velocity" = { dist = "normal", mean = 300.0, std = 30.0 }
"impact.obliquity_deg" = { dist = "uniform", low = 0.0, high = 45.0 }
"impact.alpha_deg" = { dist = "normal", mean = 0.0, std = 2.0 }
"target.layer[0].C1" = { dist = "normal", mean = 4.2e5, std = 8.0e4 }
"""
"""A cheap Monte Carlo case: a steel cone at 300 m/s into clay over concrete, with scattered
speed, obliquity, angle of attack and clay strength (about 0.3 s a sample once compiled)."""
