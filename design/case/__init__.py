"""limstab.design.case: case files, TOML -> validated, frozen dataclasses; one module per
case kind on one small schema kit:

- :mod:`~limstab.design.case.schema`: reading the TOML, the checks of tables, keys and
  numbers, and the tables the kinds share (``[medium]``, ``[body]``, ``[mass]``,
  ``[motion]``, ``[simulation]``, ``[impact]``, ``[[target.layer]]``).
- :mod:`~limstab.design.case.analysis`: analysis cases (:class:`Case`, :func:`load_case`).
- :mod:`~limstab.design.case.design`: design cases (:class:`DesignCase`,
  :func:`load_design_case`).
- :mod:`~limstab.design.case.penetration`: impact cases (:class:`PenetrationCase`,
  :func:`load_penetration_case`).

The embedded cases are package data in ``design/cases/``. The public names of the kinds and
the shared values are exported here (``from limstab.design.case import load_case``).
"""

from .analysis import (
    DEFAULT_CASE,
    OPTIONAL_TABLES,
    TABLES,
    Case,
    default_case_text,
    load_case,
    loads_case,
    parse_case,
)
from .design import (
    DESIGN_DEFAULT_CASE,
    DesignCase,
    MonteCarloSpec,
    default_design_case_text,
    load_design_case,
    parse_design_case,
)
from .penetration import (
    PENETRATE_DEFAULT_CASE,
    PenetrationCase,
    default_penetration_case_text,
    load_penetration_case,
    loads_penetration_case,
    parse_penetration_case,
)
from .schema import CRITERIA, KINDS, MassSpec, Motion, SimulationSpec, YoungSpec, projectile_body

__all__ = ["Case", "MassSpec", "Motion", "SimulationSpec", "YoungSpec", "load_case",
           "loads_case", "parse_case", "default_case_text", "DEFAULT_CASE", "TABLES",
           "OPTIONAL_TABLES", "KINDS", "CRITERIA", "projectile_body", "DesignCase",
           "MonteCarloSpec", "load_design_case", "parse_design_case", "default_design_case_text",
           "DESIGN_DEFAULT_CASE", "PenetrationCase", "load_penetration_case",
           "loads_penetration_case", "parse_penetration_case", "default_penetration_case_text",
           "PENETRATE_DEFAULT_CASE"]
