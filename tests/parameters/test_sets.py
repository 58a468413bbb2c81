import numpy as np
import pytest

from wheelrail.errors import InputError
from wheelrail.parameters import ParameterSet, parameter_sets
from wheelrail.parameters.laws import ThirdBodyLaw


@pytest.mark.parametrize("model", ["ecf", "polach"])
def test_every_set_loads_and_names_its_source(model):
    names = parameter_sets(model)
    assert names
    for name in names:
        ps = ParameterSet(name, model)
        prov = ps.provenance
        assert prov["status"] in ("calibration", "literature", "published")
        assert prov["source"]
        if prov["status"] == "calibration":
            assert prov["calibrated_to"]
        for key in ps.coefficients:  # every value has a unit and a range, and says where it comes from
            info = ps.info(key)
            assert info["unit"] and info["source"]


def test_unknown_set_lists_valid():
    with pytest.raises(InputError, match="wet"):
        ParameterSet("damp")


def test_wet_sets_share_the_law_and_differ_in_temperature_dependence():
    wet, iso = ParameterSet("wet"), ParameterSet("wet-isothermal")
    assert iso.data["extends"] == "wet"  # one set of numbers, not a copy
    assert wet.coefficients == iso.coefficients
    assert wet.options["temperature_dependence"] is True
    assert iso.options["temperature_dependence"] is False


def test_laws_enforce_physical_bounds():
    law = ParameterSet("wet").law()
    p = np.linspace(0, 1.5e9, 20)
    for T in (-20.0, 25.0, 60.0, 400.0, 2000.0):
        t1, t2, le, lp = law.evaluate(p, np.full_like(p, T))
        assert np.all(t1 > 0) and np.all(t2 > t1) and np.all(le >= 0) and np.all(lp > 0)


def test_kernel_law_matches_numpy_law():
    from wheelrail.tangential._kernels import law_eval

    laws = [
        ParameterSet("wet").law(),
        ParameterSet("dry").law(),
        ThirdBodyLaw(
            "quadratic",
            {
                "tau_c1": [5, 0.1, -0.01, 1e-5, -1e-5, 1e-6],
                "tau_c2": [8, 0.15, -0.01, 0, 0, 0],
                "Le": [0.5, 1e-4, 1e-3, 0, 0, 0],
                "Lp": [2, 0, 0.01, 0, 0, 0],
            },
        ),
        ThirdBodyLaw(
            "exponential",
            {
                "tau_c1": [5, 0.1, 0, 0.002, 0, 0],
                "tau_c2": [8, 0.15, 0, 0.001, 0, 0],
                "Le": [0.5, 0, 0, 0, 0, 0],
                "Lp": [2, 0, 0, 0, 0, 0, 25.0],
            },
        ),
    ]
    film = {k: v for k, v in ParameterSet("wet").data["coefficients"].items() if "T_transition" not in k}
    film |= {"E_transition": 3.0, "dE_transition": 0.5}
    laws += [ThirdBodyLaw("film", film), ThirdBodyLaw("film", film | {"v_c": 85.0, "v_ref": 250.0})]
    for law in laws:
        lid, coef = law.kernel_spec()
        for p, T, E, V in [(2e8, 25.0, 0.0, 50.0), (6e8, 80.0, 2.9e3, 83.3), (1e9, 300.0, 8e3, 111.0)]:
            ref = law.evaluate(p, T, E, V)
            got = law_eval(lid, coef, p, T, E, V)
            assert np.allclose(got, ref, rtol=1e-12)


def test_film_law_switches_on_energy_and_falls_with_speed():
    """The film law is the wet branch below its removal energy and the dry branch above; its wet strength
    scales as (v_ref + v_c)/(v + v_c)."""
    c = {k: v for k, v in ParameterSet("wet").data["coefficients"].items() if "T_transition" not in k}
    c |= {"E_transition": 3.0, "dE_transition": 0.1, "v_c": 85.0, "v_ref": 300.0}
    law = ThirdBodyLaw("film", c)
    p, T = 5e8, 25.0
    wet, dry = law(p, T, 0.0, 300 / 3.6)[0], law(p, T, 10e3, 300 / 3.6)[0]
    assert wet == pytest.approx(c["a1_wet"] * 500e6, rel=1e-9)
    assert dry == pytest.approx(c["a1_dry"] * 500e6, rel=1e-9)
    slow = law(p, T, 0.0, 200 / 3.6)[0]
    assert slow / wet == pytest.approx((300 + 85) / (200 + 85), rel=1e-12)
    with pytest.raises(InputError, match="rolling speed"):
        law(p, T, 0.0)


def test_bad_law():
    with pytest.raises(InputError):
        ThirdBodyLaw("cubic", {})
    with pytest.raises(InputError):
        ThirdBodyLaw("quadratic", {"tau_c1": [1, 2]})


def test_set_files_are_checked(tmp_path):
    base = tmp_path / "mine.toml"
    base.write_text('extends = "wet"\ndescription = "x"\n[coefficients]\nLe = 0.5\n')
    ps = ParameterSet(str(base))
    assert ps.coefficients["Le"] == 0.5 and ps.coefficients["Lp"] == ParameterSet("wet").coefficients["Lp"]
    bad = tmp_path / "bad.toml"
    bad.write_text('extends = "wet"\n[coefficients]\nLe = 5000.0\n')
    with pytest.raises(InputError, match="outside its range"):
        ParameterSet(str(bad))
    unknown = tmp_path / "unknown.toml"
    unknown.write_text('extends = "wet"\n[coefficients]\ntau = 1.0\n')
    with pytest.raises(InputError, match="unknown coefficient 'tau'"):
        ParameterSet(str(unknown))
    loop = tmp_path / "loop.toml"
    loop.write_text(f'extends = "{loop}"\n')
    with pytest.raises(InputError, match="circle"):
        ParameterSet(str(loop))


def test_quadratic_sets_have_their_own_schema(tmp_path):
    f = tmp_path / "quad.toml"
    f.write_text(
        'description = "q"\nstatus = "calibration"\nsource = "test"\ncalibrated_to = "nothing"\nlaw = "quadratic"\n'
        "[coefficients]\n"
        + "\n".join(f"{q} = [1.0, 0.1, 0.0, 0.0, 0.0, 0.0]" for q in ("tau_c1", "tau_c2", "Le", "Lp"))
        + "\n"
    )
    law = ParameterSet(str(f)).law()
    assert law.kind == "quadratic"
    f.write_text(f.read_text().replace("Lp = [1.0, 0.1, 0.0, 0.0, 0.0, 0.0]", "Lp = [1.0]"))
    with pytest.raises(InputError, match="Lp"):
        ParameterSet(str(f))
