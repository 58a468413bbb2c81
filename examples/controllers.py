"""Three wheel-slide-protection strategies on the paper's wet rail from 300 km/h: none, a reference WSP, an ideal
creepage controller. Prints the stopping distances and writes a comparison figure.

Run: python examples/controllers.py [OUTDIR]
"""

import json
import sys
from pathlib import Path

import wheelrail.dynamics as dyn
from wheelrail.plotting.stopping import fig_controllers
from wheelrail.simulation import ModelSetup

out = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
model = ModelSetup("ecf", "wet", nx=60, ny=15)  # the wet ECF set, tabulated once into an adhesion map
scenario = dyn.StopScenario(initial_speed=300 / 3.6, demand=dyn.BrakeDemand(1.0))
results = {}
for label, controller in (
    ("no WSP", dyn.NoController()),
    ("reference WSP", dyn.WSPController()),
    ("ideal creepage", dyn.IdealCreepageController()),
):
    r = dyn.StopSimulation(scenario=scenario, controller=controller, model=model).run()
    s = r.summary()
    results[label] = r
    print(
        f"{label:15s} {s['stopping_distance_m']:7.0f} m  {s['stopping_time_s']:6.1f} s  "
        f"utilisation {s['adhesion_utilisation']:.2f}  locked axles {s['locked_axles']}"
    )
fig_controllers(results, "300 km/h, wet rail, 1.0 m/s² demand, one 4-axle car").savefig(
    out / "controllers.png", dpi=120
)
# the numbers the figure's legend prints (docs/make_figures.py keeps them beside docs/img/controllers.png)
shown = {label: round(r.summary()["stopping_distance_m"]) for label, r in results.items()}
(out / "controllers.json").write_text(json.dumps({"stopping_distance_m": shown}, indent=2), encoding="utf-8")
