"""Calibrate Polach's model to measured-like creep curves whose truth is known (docs/calibration.md).

Usage: python examples/calibration.py [OUTDIR]

Writes OUTDIR/synthetic.csv (two curves, 36 and 100 km/h, scatter 0.003 in mu), fits all five Polach parameters on
the ellipse of Polach's locomotive example, prints each fitted value beside the truth with its 95 % interval, and
draws OUTDIR/calibration.png. The same fit from the command line:

    wheelrail calibrate --model polach --data OUTDIR/synthetic.csv --semi-axes 6.304,12.607 --load 106.7kN
"""

import sys
from pathlib import Path

from wheelrail.calibration import SYNTHETIC_TRUTH, calibrate, synthetic_measurements, write_measurements
from wheelrail.plotting.calibration import plot_calibration
from wheelrail.simulation import ContactSetup

out = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
out.mkdir(parents=True, exist_ok=True)
data = synthetic_measurements()
write_measurements(data, out / "synthetic.csv")
contact = ContactSetup(semi_axes=(6.304e-3, 12.607e-3), wheel_load=106.7e3)
result = calibrate("polach", out / "synthetic.csv", contact, starts=3)
ci = result.summary()["ci95"]
print(f"polach fitted to {result.n_points} points: RMS {result.rms:.4f}, bias {result.bias:+.1e}")
print("| parameter | truth | fitted | 95 % interval | truth inside |")
print("|---|---|---|---|---|")
for k, v in result.parameters.items():
    lo, hi = v - ci[k], v + ci[k]
    inside = "yes" if lo <= SYNTHETIC_TRUTH[k] <= hi else "no"
    print(f"| {k} | {SYNTHETIC_TRUTH[k]:g} | {v:.4g} | {lo:.4g} .. {hi:.4g} | {inside} |")
for note in result.warnings:
    print("warning:", note)
for c in result.per_curve:
    print(f"curve at {c['speed_kmh']:.0f} km/h: {c['n_points']} points, RMS {c['rms']:.4f}, bias {c['bias']:+.1e}")
plot_calibration(result, out / "calibration.png")
