"""Curving: the right (outer) wheel of a yawed, shifted wheelset, and lateral-creepage force curves of FASTSIM,
Polach and ECF on its contact.

A leading wheelset in a left-hand curve runs at 80 km/h, shifted 3 mm towards the outer (right) rail and yawed by
−4 mrad: its nose points outwards, the angle of attack of a leading wheelset. It rolls freely at its nominal
radius. The creepages at the contact follow from the wheelset's motion (wheelrail.tangential.wheelset, model
Eq. 4.4); the forces are those of each model on the KP patch.

Run: python examples/curving.py [OUTDIR]
"""

import sys
from pathlib import Path

import numpy as np

import wheelrail as wr
from wheelrail.plotting.curves import plot_force_curve
from wheelrail.tangential.wheelset import WheelsetMotion, contact_creepages

out = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
speed = 80 / 3.6
contact = wr.ContactSetup(dy=3e-3, yaw=-4e-3)
nc = contact.solve()
geo = nc.geometry
motion = WheelsetMotion(speed, yaw=contact.yaw, nominal_radius=contact.track.nominal_radius)
xi, eta, phi = contact_creepages(motion, geo.rolling_radius, geo.contact_angle, abs(geo.y_contact), "right")
print(
    f"contact: angle {np.degrees(geo.contact_angle):.2f} deg, radius {geo.rolling_radius * 1e3:.1f} mm; "
    f"creepages xi {xi * 100:.3f} %, eta {eta * 100:.3f} %, phi {phi:.4f} 1/m"
)
models = [("fastsim", {"mu0": 0.3}), ("polach", "dry"), ("ecf", "dry")]
print("| model | Fx/N | Fy/N | Mz [N m] |")
print("|---|---|---|---|")
for name, params in models:
    c = wr.creep_curve(name, [xi], speed, nc, params=params, lateral_creepage=eta, spin=phi)
    n = c.attrs["grid_load"]
    print(f"| {name} | {float(c.Fx[0]) / n:.4f} | {float(c.Fy[0]) / n:.4f} | {float(c.Mz[0]):.1f} |")
etas = np.linspace(-0.01, 0.0, 21)
curves = [wr.creep_curve(name, [0.0], speed, nc, params=p, lateral_creepage=etas, spin=phi) for name, p in models]
plot_force_curve(curves, out / "curving.png", title=f"lateral creepage at spin {phi:.3f} 1/m, 80 km/h, dry")
