"""Kik–Piotrowski, KPEC and the exact half-space solution side by side on S1002/UIC60 (docs/normal-contact.md).

Run: python examples/contact_exact.py [OUTDIR]
"""

import sys
from pathlib import Path

import wheelrail as wr
from wheelrail.normal.compare import compare_methods, methods_table
from wheelrail.plotting.contact import plot_contact

out = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
print(methods_table(compare_methods()))
plot_contact(wr.solve_contact(68670.0, method="exact"), out / "contact_exact.png")
