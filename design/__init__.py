"""limstab.design: the design problem and the user's entry points.

:class:`Penetrator` (a body with its mass properties in a medium: linear analysis,
simulation, ``info()``, ``draw()``), the fin-design NLP (:class:`DesignSpec`,
:func:`solve_fins`), the design case and job (:class:`DesignCase`, :func:`run_design`), the
case files (:func:`load_case`, :func:`load_design_case`) and the command line. Names are
imported on first use.

>>> from limstab.design import DesignSpec
>>> DesignSpec(mass=9.0, length=1.0, base_area=0.005).fins
(3, 4, 6)
"""

from limstab.models.util.exports import lazy_exports

HOMES = {  # public name -> the submodule that defines it
    "Penetrator": "penetrator", "Simulation": "penetrator",
    "Opti": "opti", "OptiSolution": "opti",
    "DesignSpec": "nlp", "FinDesign": "nlp", "solve_fins": "nlp", "OBJECTIVES": "nlp",
    "Objective": "nlp", "fin_objective": "nlp",
    "DesignCase": "case", "SimulationSpec": "case", "load_case": "case",
    "load_design_case": "case", "load_penetration_case": "case",
    "loads_penetration_case": "case",
    "run_montecarlo": "montecarlo", "MonteCarlo": "montecarlo",
    "read_shots": "calibrate", "Calibration": "calibrate",
    "DesignResult": "job", "run_design": "job",
    "analyze": "analysis",
    "margin_vs_mass": "studies", "margin_vs_centre": "studies", "margin_map": "studies",
}
__all__ = sorted(HOMES)
__getattr__, __dir__ = lazy_exports(__name__, HOMES, globals())
