"""Normal contact: Hertz, Kik–Piotrowski (KP) and ellipse-corrected KP (KPEC), chosen by name.

Use :func:`solve_contact` (profiles in) or :func:`solve_normal` (a placed geometry) with
``method="hertz" | "kp" | "kpec"``; :func:`normal_methods` lists them. The modules: ``hertz``,
``kik_piotrowski``, ``kpec`` (the methods), ``patch`` (patches and grids), ``contact`` (the result and the
solvers).
"""

from wheelrail.normal.contact import (
    NORMAL_METHODS,
    NormalContact,
    ellipse_contact,
    hertz_from_radii,
    hertz_patch,
    normal_methods,
    profile_curvature,
    solve_contact,
    solve_normal,
)
from wheelrail.normal.patch import ContactGrid, Patch

__all__ = [
    "NORMAL_METHODS",
    "solve_normal",
    "solve_contact",
    "ellipse_contact",
    "normal_methods",
    "NormalContact",
    "Patch",
    "ContactGrid",
    "hertz_patch",
    "hertz_from_radii",
    "profile_curvature",
]
