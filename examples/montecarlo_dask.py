"""A Monte Carlo of scattered impacts on a Dask ``LocalCluster``: a steel cone at 300 m/s
through 0.5 m of clay onto concrete, with the speed, the obliquity, the angle of attack and
the clay's strength scattered; the samples run on two worker processes of a local cluster
(give a real cluster's ``tcp://host:port`` the same way). The rows do not depend on where
they ran: sample i always draws the same inputs from the seed.

Run: ``python examples/montecarlo_dask.py [samples] [out.csv]`` (default 8 samples; a few
seconds a sample once compiled, plus the workers' first compile).
"""

import sys

import limstab as ls
from distributed import LocalCluster

CASE = """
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

if __name__ == "__main__":  # the workers are processes: they import this script
    samples = int(sys.argv[1]) if len(sys.argv) > 1 else 8
    out = sys.argv[2] if len(sys.argv) > 2 else None
    case = ls.loads_penetration_case(CASE)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None, silence_logs=50) as cluster:
        mc = ls.run_montecarlo(case, samples, seed=1, out=out,
                               scheduler=cluster.scheduler_address)
    s = mc.summary()
    print(f"{s['samples']} samples, {s['failed']} failed, seed {s['seed']}")
    for outcome, p in s["probabilities"].items():
        if p["count"]:
            print(f"  P({outcome}) = {p['p']:.2f}  (95 % interval {p['low']:.2f}..{p['high']:.2f})")
    if s["depth"] is not None:
        print(f"  depth of C [m]: median {s['depth']['q50']:.3f} "
              f"(5 %: {s['depth']['q05']:.3f}, 95 %: {s['depth']['q95']:.3f})")
