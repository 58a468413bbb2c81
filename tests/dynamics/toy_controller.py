"""A toy wheel-slide protection, as a user adds one: dump an axle whose wheel runs more than ``slip`` below the
ground speed (a radar; without one, the fastest wheel), else fill; in one file with its registration
(tests/dynamics/test_toy_controller.py offers it by name to stop_from_fields and the CLI)."""

from dataclasses import dataclass

import numpy as np

from wheelrail.dynamics.brake import Valve
from wheelrail.dynamics.controllers import CONTROLLERS, Command


@dataclass
class ThresholdController:
    slip: float = 0.08
    period: float = 0.01

    def __call__(self, m) -> Command:
        ref = float(m.vehicle_speed) if m.vehicle_speed is not None else float(np.max(m.wheel_speed))
        low = m.wheel_speed < (1.0 - self.slip) * ref
        return Command(valves=np.where(low, Valve.DUMP, Valve.FILL).astype(np.int64))


def register():
    CONTROLLERS.register("threshold", ThresholdController, "dump below (1 - slip) x the ground speed (a toy)", (),
                         fields={})  # fmt: skip
