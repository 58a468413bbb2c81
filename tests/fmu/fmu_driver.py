"""Drive an FMU with fmpy in a process of its own, as a simulation tool would, and print what it gave as JSON.

``python fmu_driver.py FMU PLAN.json``: PLAN has ``step`` [s], ``outputs`` (names), and either ``inputs`` (one dict
of input values per step) or ``demand`` (a list of [time, value] switches, held) with ``until`` an output that ends
the run when true (and ``max_time``). Run apart from pytest: an FMU that embeds Python, loaded into the Python that
runs it, must not share that process's replaced ``sys.stdout`` (pytest's capture), and the process leaves without
its interpreter's finalisation (``os._exit``), as a tool unloading the FMU would.
"""

import json
import os
import sys
import tempfile

import fmpy
from fmpy.fmi2 import FMU2Slave


def main(path, plan_file):
    with open(plan_file, encoding="utf-8") as fh:
        plan = json.load(fh)
    desc = fmpy.read_model_description(path)
    refs = {v.name: v.valueReference for v in desc.modelVariables}
    types = {v.name: v.type for v in desc.modelVariables}
    unzip = fmpy.extract(path, unzipdir=tempfile.mkdtemp(prefix="fmu_driver_"))
    fmu = FMU2Slave(guid=desc.guid, unzipDirectory=unzip, modelIdentifier=desc.coSimulation.modelIdentifier,
                    instanceName="driver")  # fmt: skip
    getters = {"Real": fmu.getReal, "Integer": fmu.getInteger, "Boolean": fmu.getBoolean}

    def put(values):
        if values:
            fmu.setReal([refs[k] for k in values], [float(v) for v in values.values()])

    def take():
        return {k: getters[types[k]]([refs[k]])[0] for k in plan["outputs"]}

    def demand(t):
        value = plan["demand"][0][1]
        for t_switch, v in plan["demand"]:
            if t_switch <= t + 1e-9:
                value = v
        return value

    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    h, t, rows = plan["step"], 0.0, []
    steps = plan.get("inputs")
    put(steps[0] if steps else {"demand": demand(0.0)})
    fmu.exitInitializationMode()
    if steps:
        for values in steps:
            put(values)
            fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            t += h
            rows.append(take())
    else:
        while t < plan.get("max_time", 300.0):
            put({"demand": demand(t)})
            fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            t += h
            rows.append({"t": t, **take()})
            if rows[-1][plan["until"]]:
                break
    fmu.terminate()
    sys.stdout.write(json.dumps(rows))
    sys.stdout.flush()
    os._exit(0)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
