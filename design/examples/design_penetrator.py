"""Design the fins of a penetrator for stiff clay, compare, simulate and write the report.

Run: ``python -m limstab.design.examples.design_penetrator [report.pdf]`` (about two minutes). The
same as ``limstab design`` with the case built in Python instead of read from a file.
"""

import math
import sys

from limstab.design.case import DesignCase, SimulationSpec
from limstab.design.job import run_design
from limstab.design.nlp import DesignSpec
from limstab.models.medium import preset
from limstab.models.optimum import drag_optimum_angle
from limstab.reports.design_report import write_design_report

clay = preset("clay")                                    # A1 = 2700 kg/m^3, C1 = 0.42 MPa
V = 600.0                                                # design speed [m/s]
beta = drag_optimum_angle(V, clay)                       # nose and fin planes [rad]
spec = DesignSpec(mass=9.0, length=1.0, base_area=0.005, fins=(3, 4),
                  objective="margin", gamma_max=math.radians(85.0))
case = DesignCase(medium=clay, velocity=V, beta=beta, beta_source="optimum (drag)",
                  criterion="drag", spec=spec, simulation=SimulationSpec(),
                  source="design/examples/design_penetrator.py")
result = run_design(case, progress=print)
best = result.rows["finned"]
print(f"{best['fins']} fins, x_f = {best['fin_vertex']:.4f} m, gamma = "
      f"{best['fin_gamma_deg']:.2f} deg: Delta = {best['margin']:+.4f}")
write_design_report(result, sys.argv[1] if len(sys.argv) > 1 else "penetrator_report.pdf")
