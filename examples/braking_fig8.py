"""The paper's main case (Figs. 7-10, Table 1): 300 km/h wet braking, creepage 0 -> 30 % -> 0 in 10 s.

Run: python examples/braking_fig8.py [OUTDIR]
"""

import sys
from pathlib import Path

import wheelrail as wr
from wheelrail.simulation.braking import table_markdown

out = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
scenario = wr.BrakingScenario(initial_speed=300 / 3.6, programme=wr.SineProgramme(max_creepage=0.30))
contact = wr.ContactSetup(wheel="S1002", rail="UIC60", method="kp")
model = wr.ModelSetup(model="ecf", params="wet")
res = wr.BrakingSimulation(scenario, contact, model).run()
print(table_markdown(res.point_table()))
res.save_figures(out)
