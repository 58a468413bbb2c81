"""Normal contact of the built-in S1002 wheel on the UIC60 rail: Hertz, KP and KPEC side by side.

Run: python examples/contact_kp.py [OUTDIR]
"""

import sys
from pathlib import Path

import wheelrail as wr
from wheelrail.plotting.contact import plot_contact

out = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
geo = wr.place_wheel_on_rail("S1002", "UIC60", dy=0.0)
for method in ("hertz", "kp", "kpec"):
    nc = wr.solve_normal(geo, 68670.0, method)
    s = nc.summary()
    print(
        f"{method:6s} area {s['area_m2'] * 1e6:6.1f} mm²  p_max {s['p_max_Pa'] / 1e6:6.1f} MPa  "
        f"a_e x b_e {s['a_e_m'] * 1e3:.2f} x {s['b_e_m'] * 1e3:.2f} mm  c11 {s['c11']:.3f}"
    )
    plot_contact(nc, out / f"contact_{method}.png")
