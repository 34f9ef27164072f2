"""Shared test configuration: the Hypothesis profiles of the property-based tests.

``LIMSTAB_HYPOTHESIS`` selects one: ``ci`` (default; derandomized, so a CI run is
reproducible and bounded in time: :func:`tests.property.strategies.budget` examples per
test), ``thorough`` (ten times the examples, random: for a search before a release) or ``dev``
(random, CI's sizes). No deadline: the first example of a body family builds its CasADi graph.
"""

import os

from hypothesis import HealthCheck, settings

_COMMON = {"deadline": None, "print_blob": True,
           "suppress_health_check": [HealthCheck.too_slow, HealthCheck.data_too_large,
                                     HealthCheck.filter_too_much]}
settings.register_profile("ci", derandomize=True, database=None, **_COMMON)
settings.register_profile("thorough", **_COMMON)
settings.register_profile("dev", **_COMMON)
settings.load_profile(os.environ.get("LIMSTAB_HYPOTHESIS", "ci"))

# The analyses compile their linear system in the background by default (models.stability.
# COMPILED); a test run analyses hundreds of random bodies, so it keeps them in the virtual
# machine. tests/integration/test_cache.py switches it back on for the background route's tests.
os.environ.setdefault("LIMSTAB_BACKGROUND_COMPILE", "0")
