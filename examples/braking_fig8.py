"""The paper's main case (Figs. 7-10, Table 1): 300 km/h wet braking, creepage 0 -> 30 % -> 0 in 10 s.

Run: python examples/braking_fig8.py [OUTDIR]
"""

import sys
from pathlib import Path

from wheelrail.braking import BrakingScenario, BrakingSimulation
from wheelrail.braking.simulation import table_markdown
from wheelrail.plotting import braking as fig

out = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
res = BrakingSimulation(BrakingScenario.paper(speed_kmh=300, max_creepage=0.30, programme="sine")).run()
print(table_markdown(res.point_table()))
fig.save(fig.fig_adhesion(res), out, "fig08_adhesion")
fig.save(fig.fig_maps(res, "tau_map", "Fig. 9"), out, "fig09_stress_maps")
