"""The registry of tangential models: one signature, one result type, dispatch by name."""

import inspect

import numpy as np
import pytest

from wheelrail.cli import build_parser
from wheelrail.errors import InputError
from wheelrail.normal import ellipse_contact
from wheelrail.tangential import TANGENTIAL_MODELS, RollingState, TangentialResult, resolve
from wheelrail.tangential.ecf import ECFOptions

COMMON = ["grid", "flexibilities", "state", "parameters", "options", "entry_temperature", "displacement",
          "water_temperature"]  # fmt: skip


@pytest.mark.parametrize("name", TANGENTIAL_MODELS.names())
def test_every_model_has_the_common_signature_and_result(name):
    fn = TANGENTIAL_MODELS[name].function
    assert list(inspect.signature(fn).parameters) == COMMON
    patch = ellipse_contact(6e-3, 6e-3, 50e3).main
    m = resolve(name)
    r = m.evaluate(patch.grid(40, 20), patch.flexibilities, RollingState.from_creepage(30.0, 0.002))
    assert isinstance(r, TangentialResult) and r.model == name
    assert r.normal_load == pytest.approx(patch.grid(40, 20).load)
    assert r.mu == pytest.approx(r.force_x / r.normal_load)
    assert 0 < r.mu < 0.6 and r.converged
    assert set(TANGENTIAL_MODELS[name].citations)


@pytest.mark.parametrize("name", TANGENTIAL_MODELS.names())
def test_small_creepage_slope_is_kalkers_for_every_model(name):
    # docs/model.md Eq. 3.3 / Eq. 5.5: dmu/dxi_K -> G a b c11 / N (ECF reduced by L/(L + Le), Polach by (kA+kS)/2)
    patch = ellipse_contact(6e-3, 6e-3, 50e3).main
    g = patch.grid(120, 60)
    xi = 1e-6
    r = resolve(name).evaluate(g, patch.flexibilities, RollingState.from_creepage(30.0, xi))
    state = RollingState.from_creepage(30.0, xi)
    kalker = 82.03e9 * 6e-3 * 6e-3 * patch.kalker.c11 / g.load * state.kalker_creepage
    m = resolve(name)
    if name in ("ecf", "mixed"):
        L = patch.flexibilities.L1
        le = m.parameters.value("Le") * 1e-12
        factor = L / (L + le)
    elif name == "polach":
        factor = 0.5 * (m.parameters.kA + m.parameters.kS) * state.creepage / state.kalker_creepage
    else:
        factor = 1.0
    # the exact theory is Kalker's linear theory itself, discretised on its 48 × 44 elements
    assert r.mu == pytest.approx(kalker * factor, rel=0.02 if name == "exact" else 5e-3)


def test_unknown_names_list_the_valid_ones():
    with pytest.raises(InputError, match="valid: ecf, mixed, fastsim, exact, polach"):
        resolve("fastism")


def test_options_merge_once_on_top_of_the_set():
    m = resolve("ecf", "wet-isothermal", {"max_iterations": 7})
    assert m.options.max_iterations == 7 and m.options.temperature_dependence is False
    full = resolve("ecf", "wet-isothermal", ECFOptions())  # a complete options object is used as it is
    assert full.options.temperature_dependence is True
    with pytest.raises(InputError, match="unknown ECF option"):
        resolve("ecf", "wet", {"tolerence": 1.0})
    with pytest.raises(InputError, match="no options"):
        resolve("polach", "wet", {"engine": "numpy"})


def test_parameters_from_sets_values_or_objects():
    a = resolve("polach", "dry").parameters
    b = resolve("polach", {"mu0": a.mu0, "A": a.A, "B": a.B, "kA": a.kA, "kS": a.kS}).parameters
    assert a == b
    assert resolve("fastsim", {"mu0": 0.2}).parameters.mu0 == 0.2
    with pytest.raises(InputError, match="FASTSIM"):
        resolve("fastsim", "wet")


def test_cli_choices_come_from_the_registry():
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    curve = sub.choices["curve"]
    model = next(a for a in curve._actions if a.dest == "model")
    assert model.choices == TANGENTIAL_MODELS.names()


def test_transient_displacement_is_refused_by_steady_models():
    patch = ellipse_contact(6e-3, 6e-3, 50e3).main
    g = patch.grid(10, 5)
    for name in ("fastsim", "polach"):
        with pytest.raises(InputError, match="steady"):
            resolve(name).evaluate(g, patch.flexibilities, RollingState(30.0, 29.0), displacement=np.zeros(g.shape))
