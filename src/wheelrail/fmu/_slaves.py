"""The FMI 2.0 co-simulation slaves of :mod:`wheelrail.fmu` (pythonfmu): thin skins over
:class:`~wheelrail.fmu.ContactElement` and :class:`~wheelrail.fmu.WheelsetElement`, set up from the
``wheelrail.json`` in the FMU's resources when the importing tool leaves initialisation."""

from __future__ import annotations

import json
from pathlib import Path

from pythonfmu import Boolean, Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real

from wheelrail.fmu import CONTACT_OUTPUTS, element_from_config

_INPUT, _OUTPUT, _PARAM = Fmi2Causality.input, Fmi2Causality.output, Fmi2Causality.parameter


def _config(resources) -> tuple[dict, Path]:
    folder = Path(resources) / "wheelrail_resources"
    return json.loads((folder / "wheelrail.json").read_text(encoding="utf-8")), folder


class _Base(Fmi2Slave):
    author = "wheelrail"
    license = "MIT"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        config, self._folder = _config(self.resources)
        self._config = config
        self.version = config.get("wheelrail_version")
        self.element = None

    def _build(self):
        if self.element is None:
            self.element = element_from_config(self._config, self._folder)

    def _fail(self, exc) -> bool:
        self.log(f"wheelrail: {type(exc).__name__}: {exc}")
        return False


class ContactSlave(_Base):
    """Inputs vehicle_speed, wheel_speed [m/s], wheel_load [N], lateral_creepage [1], spin [1/m],
    entry_temperature [degC]; outputs Fx, Fy [N], Mz [N m], mu, T_max [degC], creepage."""

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.description = "wheelrail contact element: " + str(self._config["fields"].get("model", "ecf"))
        self.vehicle_speed, self.wheel_speed = 30.0, 30.0
        self.wheel_load = float(self._config.get("wheel_load_N", 68670.0))
        self.lateral_creepage = self.spin = 0.0
        self.entry_temperature = 25.0
        for name, unit, desc in (("vehicle_speed", "m/s", "vehicle speed"),
                                 ("wheel_speed", "m/s", "circumferential wheel speed omega r"),
                                 ("wheel_load", "N", "wheel load on the rail (vertical or normal: load_direction)"),
                                 ("lateral_creepage", "1", "lateral creepage eta"),
                                 ("spin", "1/m", "spin creepage phi"),
                                 ("entry_temperature", "degC", "temperature of the surfaces entering")):  # fmt: skip
            self.register_variable(Real(name, causality=_INPUT, variability=Fmi2Variability.continuous,
                                        description=f"{desc} [{unit}]"))  # fmt: skip
        self.outputs = {k: 0.0 for k in CONTACT_OUTPUTS}
        for name, (unit, desc) in CONTACT_OUTPUTS.items():
            self.register_variable(Real(name, causality=_OUTPUT, description=f"{desc} [{unit}]",
                                        getter=lambda n=name: self.outputs[n]))  # fmt: skip

    def _evaluate(self):
        self.outputs = self.element(self.vehicle_speed, self.wheel_speed, self.wheel_load, self.lateral_creepage,
                                    self.spin, self.entry_temperature)  # fmt: skip

    def exit_initialization_mode(self):
        self._build()
        self._evaluate()

    def do_step(self, current_time, step_size):
        try:
            self._build()
            self._evaluate()
        except Exception as exc:  # the tool gets an error status with the reason in its log
            return self._fail(exc)
        return True


class WheelsetSlave(_Base):
    """Input demand [m/s^2]; outputs speed [m/s], distance [m], stopped, and per axle k (1 = front)
    wheel_speed_k [m/s], creepage_k, Fx_k [N], brake_torque_k [N m], valve_k (0 fill, 1 hold, 2 dump)."""

    n_axles = 1

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.description = "wheelrail braked wheelset(s) with wheel-slide protection"
        self.demand = float(self._config["fields"].get("demand_mps2", 1.0))
        self.register_variable(Real("demand", causality=_INPUT, variability=Fmi2Variability.continuous,
                                    description="demanded deceleration [m/s^2]"))  # fmt: skip
        n = int(self.n_axles)
        self.out = {"speed": 0.0, "distance": 0.0, "stopped": False, "wheel_speed": [0.0] * n,
                    "creepage": [0.0] * n, "Fx": [0.0] * n, "brake_torque": [0.0] * n, "valve": [0] * n}  # fmt: skip
        self.register_variable(Real("speed", causality=_OUTPUT, description="vehicle speed [m/s]",
                                    getter=lambda: self.out["speed"]))  # fmt: skip
        self.register_variable(Real("distance", causality=_OUTPUT, description="distance run [m]",
                                    getter=lambda: self.out["distance"]))  # fmt: skip
        self.register_variable(Boolean("stopped", causality=_OUTPUT, variability=Fmi2Variability.discrete,
                                       description="the vehicle has stopped",
                                       getter=lambda: self.out["stopped"]))  # fmt: skip
        for k in range(n):
            for name, unit in (("wheel_speed", "m/s"), ("creepage", "1"), ("Fx", "N"), ("brake_torque", "N m")):
                self.register_variable(Real(f"{name}_{k + 1}", causality=_OUTPUT,
                                            description=f"{name} of axle {k + 1} [{unit}]",
                                            getter=lambda nm=name, i=k: self.out[nm][i]))  # fmt: skip
            self.register_variable(Integer(f"valve_{k + 1}", causality=_OUTPUT, variability=Fmi2Variability.discrete,
                                           description=f"WSP valve of axle {k + 1}: 0 fill, 1 hold, 2 dump",
                                           getter=lambda i=k: self.out["valve"][i]))  # fmt: skip

    def exit_initialization_mode(self):
        self._build()
        self.out = self.element.outputs()

    def do_step(self, current_time, step_size):
        try:
            self._build()
            self.out = self.element.step(step_size, self.demand)
        except Exception as exc:
            return self._fail(exc)
        return True
