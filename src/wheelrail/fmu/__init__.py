"""wheelrail as Functional Mock-up Units for multibody and system tools (FMI 2.0 co-simulation).

Two elements, each a plain Python class first (the API the FMU calls, and the one its tests compare with) and an FMU
built from it by :func:`export_fmu` (``wheelrail export fmu``) with pythonfmu:

* :class:`ContactElement` -- one wheel's contact: inputs vehicle speed, wheel circumferential speed, normal load,
  lateral creepage, spin and entry temperature; outputs F_x, F_y, M_z, μ, T_max and the creepage, from a chosen
  tangential model and parameter set on a chosen normal contact (re-solved for each new normal load).
* :class:`WheelsetElement` -- the braked vehicle of :class:`~wheelrail.dynamics.StopSimulation` (by default one
  braked wheelset with its share of the car's mass) with its wheel-slide protection, advanced by the communication
  step: input the demanded deceleration; outputs vehicle speed and distance, and per axle the wheel speed,
  creepage, creep force, brake torque and WSP valve.

An FMU built by pythonfmu runs its Python code in the importing tool's embedded Python: that Python needs wheelrail
(and numpy, scipy, numba) installed, the same version that built the FMU (the FMU's description names it). The
FMU's resources hold the element's set-up (``wheelrail.json``: the command's fields in user units) and copies of the
files it names (profiles, parameter set, track). docs/fmu.md.
"""

from __future__ import annotations

import json
import math
import shutil
from collections import OrderedDict
from dataclasses import replace
from pathlib import Path

from wheelrail.errors import InputError

__all__ = ["ContactElement", "WheelsetElement", "export_fmu", "FMU_KINDS", "CONTACT_OUTPUTS", "VALVE_CODES"]

#: the element kinds an FMU is built for: kind -> description
FMU_KINDS = {
    "contact": "one wheel-rail contact: (v, v_wheel, N, eta, phi, T_entry) -> (Fx, Fy, Mz, mu, T_max, creepage)",
    "wheelset": "the braked vehicle with its WSP to standstill: demand -> speed, distance; per axle wheel speed, "
    "creepage, Fx, brake torque, valve",
}

#: the contact element's outputs: name -> (unit, description)
CONTACT_OUTPUTS = {
    "Fx": ("N", "longitudinal creep force, with the sign of the creepage (positive: it retards the braked wheel)"),
    "Fy": ("N", "lateral creep force, with the sign of the lateral creepage (contact frame)"),
    "Mz": ("N m", "spin moment about the contact normal (0 where the model gives none)"),
    "mu": ("1", "adhesion coefficient Fx/N"),
    "T_max": ("degC", "largest contact temperature (the entry temperature for models without temperature)"),
    "creepage": ("1", "longitudinal creepage (v - v_wheel)/v, limited to +-0.99"),
}

#: the WSP valve states as the wheelset FMU gives them (its Integer outputs)
VALVE_CODES = {0: "fill", 1: "hold", 2: "dump"}

#: below this vehicle speed the creepage is referred to it instead (a wheelset at rest has no creepage) [m/s]
MIN_SPEED = 0.1
#: the largest |creepage| the models take with a turning wheel (a locked wheel slides at this value)
LOCKED_CREEPAGE = 0.99


class ContactElement:
    """One wheel's contact as a function of the wheel's and the vehicle's motion.

    Parameters
    ----------
    model : ModelSetup
        Tangential model, parameter set and grid.
    contact : ContactSetup
        Profiles, geometry and normal-contact method; its ``wheel_load`` is replaced by the load input, the normal
        problem re-solved for each new load (the last ``load_cache`` solutions are kept).
    load_cache : int
        Normal-contact solutions kept, by load. [-]

    Examples
    --------
    >>> from wheelrail.simulation import ContactSetup, ModelSetup
    >>> el = ContactElement(ModelSetup("polach", "dry", nx=20, ny=6), ContactSetup())
    >>> out = el(vehicle_speed=30.0, wheel_speed=29.7, wheel_load=68670.0)
    >>> round(out["creepage"], 6), out["Fx"] > 0
    (0.01, True)
    """

    def __init__(self, model, contact, load_cache: int = 32):
        from wheelrail.simulation import ContactSetup, ModelSetup

        if not isinstance(model, ModelSetup) or not isinstance(contact, ContactSetup):
            raise InputError("ContactElement needs a ModelSetup and a ContactSetup")
        self.setup = model
        self.model = model.resolve()
        self.contact = contact
        self._patches: OrderedDict = OrderedDict()
        self._keep = int(load_cache)

    def _contact_at(self, load: float):
        got = self._patches.get(load)
        if got is None:
            nc = replace(self.contact, wheel_load=load).solve()
            got = [(p.grid(self.setup.nx, self.setup.ny), p.flexibilities) for p in nc.patches]
            self._patches[load] = got
            while len(self._patches) > self._keep:
                self._patches.popitem(last=False)
        else:
            self._patches.move_to_end(load)
        return got

    def __call__(self, vehicle_speed: float, wheel_speed: float, wheel_load: float, lateral_creepage: float = 0.0,
                 spin: float = 0.0, entry_temperature: float = 25.0) -> dict:  # fmt: skip
        """The outputs (:data:`CONTACT_OUTPUTS`, SI and °C) at vehicle speed and wheel circumferential speed [m/s],
        normal load [N], lateral creepage [-], spin [1/m] and entry temperature [°C]. A load ≤ 0 (the wheel lifted)
        gives no force; the creepage is (v − v_w)/max(v, 0.1 m/s), limited to ±0.99."""
        from wheelrail.tangential.result import combine
        from wheelrail.tangential.state import RollingState

        vals = (vehicle_speed, wheel_speed, wheel_load, lateral_creepage, spin, entry_temperature)
        if not all(math.isfinite(float(x)) for x in vals):
            raise InputError(f"contact element inputs must be finite, got {vals}")
        v = max(abs(float(vehicle_speed)), MIN_SPEED)
        xi = (abs(float(vehicle_speed)) - float(wheel_speed)) / v
        xi = min(max(xi, -LOCKED_CREEPAGE), LOCKED_CREEPAGE)
        T = float(entry_temperature)
        out = {"Fx": 0.0, "Fy": 0.0, "Mz": 0.0, "mu": 0.0, "T_max": T, "creepage": xi}
        if wheel_load <= 0:
            return out
        state = RollingState.from_creepage(v, xi, float(lateral_creepage), float(spin))
        tot = combine(self.model.evaluate(g, f, state, entry_temperature=T)
                      for g, f in self._contact_at(float(wheel_load)))  # fmt: skip
        out["Fx"], out["Fy"], out["mu"] = tot.force_x, tot.force_y, tot.mu
        out["Mz"] = tot.moment_z if math.isfinite(tot.moment_z) else 0.0
        out["T_max"] = tot.temperature_max if math.isfinite(tot.temperature_max) else T
        return out


class WheelsetElement:
    """The closed-loop stop (:class:`~wheelrail.dynamics.StopSimulation`) as a stepped element: the demand an
    input set before each step, the vehicle and its axles the outputs after it.

    Parameters
    ----------
    sim : StopSimulation
        The vehicle, contact, model, controller and scenario (its own demand applies until :meth:`step` is given
        another).

    Notes
    -----
    The step is a whole number of controller periods (a step that is not is rounded to the nearest, at least
    one); after the stop (speed at the stop speed) every step returns the state at rest.
    """

    def __init__(self, sim):
        from wheelrail.dynamics import StopSimulation

        if not isinstance(sim, StopSimulation):
            raise InputError("WheelsetElement needs a StopSimulation")
        self.sim = sim
        self.stepper = sim.stepper()

    @property
    def n_axles(self) -> int:
        return self.sim.vehicle.n_axles

    def step(self, step_size: float, demand: float | None = None) -> dict:
        """Advance the stop.

        Parameters
        ----------
        step_size : float
            Time to advance (whole control periods, at least one). [s]
        demand : float, optional
            The demanded deceleration from now on (None: as before). [m/s²]

        Returns
        -------
        dict
            :meth:`outputs`.
        """
        st = self.stepper
        if demand is not None:
            st.set_demand(demand)
        periods = max(1, int(round(float(step_size) / self.sim.period)))
        if st.running:
            st.advance(periods)
        return self.outputs()

    def outputs(self) -> dict:
        """``time`` [s], ``speed`` [m/s], ``distance`` [m], ``stopped``, and per axle (lists, front first)
        ``wheel_speed`` [m/s], ``creepage`` [1], ``Fx`` [N], ``brake_torque`` [N m], ``valve`` (:data:`VALVE_CODES`).
        Once stopped, the distance is the stopping distance of :meth:`StopResult.summary` (to rest from the stop
        speed) and the speeds and forces are zero."""
        import wheelrail.dynamics._records as rec

        st = self.stepper
        row, _ = st.last()
        stopped = not st.running
        if stopped and getattr(self, "_summary", None) is None:
            self._summary = st.result().summary()  # the distance to rest, as StopResult states it
        out = {
            "time": st.time,
            "speed": 0.0 if stopped else st.speed,
            "distance": self._summary["stopping_distance_m"] if stopped else st.position,
            "stopped": stopped,
            "wheel_speed": [0.0 if stopped else float(x) for x in row[:, rec.S_WHEEL]],
            "creepage": [0.0 if stopped else float(x) for x in row[:, rec.S_XI]],
            "Fx": [0.0 if stopped else float(x) for x in row[:, rec.S_FX]],
            "brake_torque": [float(x) for x in row[:, rec.S_TORQUE]],
            "valve": [int(x) for x in row[:, rec.S_VALVE]],
        }
        return out

    def result(self):
        """The stop's :class:`~wheelrail.dynamics.StopResult` once it has ended."""
        return self.stepper.result()


#: fields that name files: copied into the FMU's resources, the field rewritten to the copy
_FILE_FIELDS = ("params", "wheel", "rail", "track")


def element_from_config(config: dict, resources: str | Path | None = None):
    """The element a config (``wheelrail.json``) describes, its file fields resolved in ``resources``."""
    from wheelrail.inputs import contact_from_fields, model_from_fields, stop_from_fields

    fields = dict(config["fields"])
    for name in config.get("files", {}):
        fields[name] = str(Path(resources or ".") / config["files"][name])
    if config["kind"] == "contact":
        return ContactElement(model_from_fields(fields), contact_from_fields(fields))
    from wheelrail.dynamics import StopSimulation

    return WheelsetElement(StopSimulation(**stop_from_fields(fields)))


def export_fmu(kind: str, fields: dict, out, record: dict | None = None, progress=None) -> Path:
    """Build the FMU of an element (:data:`FMU_KINDS`) from the command's fields (user units, as
    :mod:`wheelrail.inputs` reads them) and write it to ``out`` (``.fmu``).

    The element is built once here (its maps too, for the wheelset), so that a bad set-up is refused now, not in
    the importing tool. Needs pythonfmu (``pip install wheelrail[fmu]``).

    Parameters
    ----------
    kind : {"contact", "wheelset"}
        The element (:data:`FMU_KINDS`).
    fields : dict
        The command's fields in user units.
    out : str or Path
        The ``.fmu`` to write.
    record : dict, optional
        The provenance record (default: a new one).
    progress : callable, optional
        As :func:`~wheelrail.dynamics.build_map` takes it.

    Returns
    -------
    Path
        The FMU written.
    """
    import tempfile

    from wheelrail import __version__
    from wheelrail.provenance import record as new_record

    if kind not in FMU_KINDS:
        raise InputError(f"FMU kind {kind!r}: valid {', '.join(FMU_KINDS)}")
    try:
        from pythonfmu.builder import FmuBuilder
    except ImportError:
        raise InputError("building an FMU needs pythonfmu: pip install 'wheelrail[fmu]'") from None
    out = Path(out)
    if out.suffix != ".fmu":
        raise InputError(f"the FMU's file name must end in .fmu, got {out.name}")
    if kind == "wheelset" and fields.get("demand_file"):
        raise InputError("the wheelset FMU takes the demand as its input: leave out the demand file")
    files = {}
    for name in _FILE_FIELDS:
        v = fields.get(name)
        if isinstance(v, str) and v and Path(v).is_file():
            files[name] = f"{name}{Path(v).suffix}"
    config = {
        "kind": kind,
        "wheelrail_version": __version__,
        "fields": {k: v for k, v in fields.items() if k not in files},
        "files": files,
        "provenance": record or new_record(title=f"wheelrail {kind} FMU"),
    }
    element = element_from_config({**config, "files": {}, "fields": fields})
    if kind == "wheelset":
        element.sim.maps(progress=progress)  # built (and cached) now: refused here if it cannot be
    with tempfile.TemporaryDirectory(prefix="wheelrail_fmu_") as tmp:
        tmp = Path(tmp)
        res = tmp / "wheelrail_resources"
        res.mkdir()
        for name, target in files.items():
            shutil.copyfile(fields[name], res / target)
        (res / "wheelrail.json").write_text(json.dumps(config, indent=2, default=str), encoding="utf-8")
        ident = {"contact": "WheelrailContact", "wheelset": "WheelrailWheelset"}[kind]
        n_axles = element.n_axles if kind == "wheelset" else 0
        # a module name of its own per build: pythonfmu imports the script by name, and a name imported before
        # would give the module of the earlier build
        module = f"{ident.lower()}_{Path(tmp).name.rsplit('_', 1)[-1].lower()}"
        script = tmp / f"{module}.py"
        script.write_text(
            f'"""wheelrail {kind} element (built by wheelrail {__version__}; wheelrail.fmu)."""\n\n'
            f"from wheelrail.fmu._slaves import {kind.capitalize()}Slave\n\n\n"
            f"class {ident}({kind.capitalize()}Slave):\n"
            f"    n_axles = {n_axles}\n",
            encoding="utf-8",
        )
        out.parent.mkdir(parents=True, exist_ok=True)
        import sys

        try:
            built = FmuBuilder.build_FMU(script, dest=tmp, project_files=[res])
        finally:
            sys.modules.pop(module, None)
        shutil.move(str(built), out)
    return out
