"""The numpydoc contract of the physics API: every parameter is documented, and every numeric one has a unit."""

import inspect
import re

import pytest

from wheelrail import geometry, kalker, materials
from wheelrail.normal import (
    ellipse_contact,
    hertz,
    hertz_from_radii,
    kik_piotrowski,
    kpec,
    solve_contact,
    solve_normal,
)
from wheelrail.simulation import creep_curve
from wheelrail.tangential import ecf, fastsim, friction, kinematics, polach
from wheelrail.thermal import flash

FUNCTIONS = [
    hertz.hertz,
    hertz.curvature_ratio,
    hertz.curvatures_from_radii,
    kik_piotrowski.kp_for_approach,
    kik_piotrowski.kp_for_load,
    kik_piotrowski.strip_kernel_integral,
    kpec.kpec_epsilon,
    kalker.kalker_coefficients,
    kalker.flexibilities,
    kalker.weighted_flexibility,
    materials.combined_elastic,
    geometry.place_wheel_on_rail,
    solve_normal,
    solve_contact,
    hertz_from_radii,
    ellipse_contact,
    fastsim.fastsim,
    polach.polach,
    polach.polach_force_coefficient,
    friction.falling_friction,
    ecf.ecf,
    flash.heat_partition,
    flash.entry_temperature,
    flash.kernel_constant,
    flash.kernel_weights,
    flash.flash_temperature,
    creep_curve,
    kinematics.transient_displacement,
]
NUMERIC = re.compile(r"\b(float|int|array_like|ndarray)\b")


def _documented(doc):
    """name -> [type, description] of the numpydoc Parameters section (inspect.getdoc has dedented it)."""
    lines = doc.splitlines()
    start = next(i for i, ln in enumerate(lines) if ln.strip() == "Parameters") + 2
    entries, current = {}, None
    for ln in lines[start:]:
        if ln and not ln.startswith(" "):
            if re.match(r"^-+$", ln) or (ln.strip() and start < len(lines) and ":" not in ln):
                break  # the next section starts
            m = re.match(r"^([\w*, ]+?)\s*:\s*(.*)$", ln)
            if not m:
                break
            current = [n.strip() for n in m.group(1).split(",")]
            for n in current:
                entries[n] = [m.group(2), ""]
        elif current and ln.strip():
            for n in current:
                entries[n][1] += " " + ln.strip()
    return entries


@pytest.mark.parametrize("fn", FUNCTIONS, ids=lambda f: f"{f.__module__}.{f.__name__}")
def test_parameters_documented_with_units(fn):
    doc = inspect.getdoc(fn)
    entries = _documented(doc)
    params = [
        p
        for p in inspect.signature(fn).parameters.values()
        if p.kind not in (p.VAR_KEYWORD, p.VAR_POSITIONAL) and p.name != "self"
    ]
    for p in params:
        assert p.name in entries, f"{fn.__name__}: parameter {p.name!r} is not documented"
        typ, desc = entries[p.name]
        if NUMERIC.search(typ):
            assert re.search(r"\[[^\]]*\]", desc), f"{fn.__name__}: {p.name!r} ({typ}) has no [unit]"
    for name in entries:
        assert name in inspect.signature(fn).parameters, f"{fn.__name__}: documents unknown parameter {name!r}"


def _public_callables():
    """Every public function, class and public method with arguments of every public module's ``__all__``."""
    import importlib
    import inspect
    import pkgutil

    import wheelrail

    for m in pkgutil.walk_packages(wheelrail.__path__, "wheelrail."):
        parts = m.name.split(".")[1:]
        if any(p.startswith("_") for p in parts) or parts[0] == "cli":
            continue
        mod = importlib.import_module(m.name)
        for name in getattr(mod, "__all__", ()):
            obj = getattr(mod, name, None)
            if obj is None or getattr(obj, "__module__", "") != m.name:
                continue
            cands = [obj] if inspect.isfunction(obj) else []
            if inspect.isclass(obj):
                cands = [obj] + [v for k, v in vars(obj).items() if inspect.isfunction(v) and not k.startswith("_")]
            for c in cands:
                try:
                    params = [p for p in inspect.signature(c).parameters if p not in ("self", "cls")]
                except (TypeError, ValueError):
                    continue
                if params:
                    yield f"{m.name}.{getattr(c, '__qualname__', name)}", c


def test_every_public_callable_documents_its_parameters():
    """Issue 26: numpydoc on every public callable with arguments — a Parameters section (a dataclass or enum may
    give its fields as Attributes; a method may inherit its base's docstring)."""
    import inspect

    missing = []
    for name, c in _public_callables():
        doc = inspect.getdoc(c) or ""
        if "Parameters\n----------" not in doc and not (inspect.isclass(c) and "Attributes\n----------" in doc):
            missing.append(name)
    assert not missing, "\n".join(missing)
