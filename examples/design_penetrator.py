"""Design the fins of a penetrator for stiff clay, compare, simulate and write the report.

Run: ``python examples/design_penetrator.py [report.pdf]`` (about a minute). The
same as ``limstab design`` with the case built in Python instead of read from a file.
"""

import math
import sys

from limstab.design import DesignCase, DesignSpec, run_design
from limstab.models import preset
from limstab.reports.design_report import write_design_report

clay = preset("clay")                                    # A1 = 2700 kg/m^3, C1 = 0.42 MPa
spec = DesignSpec(mass=9.0, length=1.0, base_area=0.005, fins=(3, 4),
                  objective="margin", gamma_max=math.radians(85.0))
case = DesignCase.create(clay, velocity=600.0, spec=spec, criterion="drag",
                         source="examples/design_penetrator.py")
result = run_design(case, progress=print)                # NLPs, comparison, studies, motions
best = result.rows["finned"]
print(f"{best['fins']} fins, x_f = {best['fin_vertex']:.4f} m, gamma = "
      f"{best['fin_gamma_deg']:.2f} deg: Delta = {best['margin']:+.4f}")
write_design_report(result, sys.argv[1] if len(sys.argv) > 1 else "penetrator_report.pdf")
