"""Table wiping with force control and recovery from disturbances (issue 6; the skill-transfer paper's
first experiment).

Importing this package registers its task-language actions and conditions (:mod:`skilldsl.wiping.actions`).
"""

from skilldsl.wiping.actions import register
from skilldsl.wiping.disturbance import Disturbance, DisturbanceInjector, parse_disturbance
from skilldsl.wiping.plan import WipePlan

register()

__all__ = ["Disturbance", "DisturbanceInjector", "WipePlan", "parse_disturbance", "register"]
