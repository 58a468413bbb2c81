"""Steady creep curves of ECF (wet, wet-isothermal) and Polach at 300 km/h on the KP patch.

Run: python examples/creep_curves.py [OUTDIR]
"""

import sys
from pathlib import Path

import numpy as np

import wheelrail as wr
from wheelrail.plotting.curves import plot_creep_curve

out = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
xi = np.concatenate([np.arange(0.001, 0.02, 0.001), np.arange(0.02, 0.301, 0.01)])
curves = [
    wr.creep_curve("ecf", xi, 300 / 3.6, params="wet"),
    wr.creep_curve("ecf", xi, 300 / 3.6, params="wet-isothermal"),
    wr.creep_curve("polach", xi, 300 / 3.6, params="wet"),
]
for c in curves:
    i = int(np.argmax(c.mu.values))
    print(
        f"{c.attrs['model']:7s} {c.attrs['parameter_set']:15s} max mu {float(c.mu[i]):.4f} at "
        f"{float(c.creepage[i]) * 100:.1f} %"
    )
plot_creep_curve(curves, out / "creep_curves.png", title="wet rail, 300 km/h, 14 t axle")
