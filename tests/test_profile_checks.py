"""Profiles are checked, not trusted (issue 11): length units, columns, encodings, kind, side and cant come from
the file, and a built-in read by path gives what its name gives."""

import warnings
from importlib import resources

import numpy as np
import pytest

from wheelrail.errors import InputError, ProfileFormatError, WheelRailWarning
from wheelrail.normal import solve_contact
from wheelrail.profiles import load_profile, read_profile
from wheelrail.profiles.io import BUILTIN_PROFILES

LOAD = 68670.0


def _builtin_path(name):
    return resources.files("wheelrail.profiles") / "data" / BUILTIN_PROFILES[name][0]


def _table(profile, scale=1e3, sep=" ", fmt="{:.6f}"):
    return "\n".join(f"{fmt.format(a * scale)}{sep}{fmt.format(b * scale)}" for a, b in zip(profile.y, profile.z))


@pytest.fixture(scope="module")
def reference():
    return solve_contact(LOAD).p_max


@pytest.mark.parametrize("name", list(BUILTIN_PROFILES))
def test_a_builtin_by_path_is_the_builtin_by_name(name):
    by_name = load_profile(name)
    kind = by_name.kind
    by_path = read_profile(_builtin_path(name), kind=kind)
    assert np.array_equal(by_path.y, by_name.y) and np.array_equal(by_path.z, by_name.z)
    assert (by_path.canted, by_path.flange_back) == (by_name.canted, by_name.flange_back)


def test_the_bundled_files_by_path_give_the_contact_by_name(reference):
    wheel, rail = _builtin_path("S1002"), _builtin_path("UIC60")
    nc = solve_contact(LOAD, wheel=str(wheel), rail=str(rail))
    assert nc.p_max == pytest.approx(reference, rel=1e-12)
    s = nc.summary()
    assert s["cant_applied"] == 0.0 and "stored canted, says the file" in s["cant_source"]


def test_the_simpack_header_type_is_not_overwritten_by_the_spline_section():
    assert read_profile(_builtin_path("S1002")).kind == "wheel"  # header type 1, spline type 0
    assert read_profile(_builtin_path("UIC60")).kind == "rail"


def test_a_wheel_file_given_as_the_rail_is_refused_naming_the_header():
    with pytest.raises(InputError, match="is a wheel profile .*header"):
        solve_contact(LOAD, rail=str(_builtin_path("S1002")))
    with pytest.raises(InputError, match="is a rail profile"):
        solve_contact(LOAD, wheel=str(_builtin_path("UIC60")))


def test_a_rail_table_given_as_the_wheel_is_refused_by_its_shape(tmp_path):
    f = tmp_path / "rail.txt"
    f.write_text(_table(load_profile("UIC60-true")))
    with pytest.raises(InputError, match="looks like a rail"):
        read_profile(f, kind="wheel")
    g = tmp_path / "wheel.txt"
    g.write_text(_table(load_profile("S1002")))
    with pytest.raises(InputError, match="looks like a wheel"):
        read_profile(g, kind="rail")


@pytest.mark.parametrize("scale,unit", [(1.0, "m"), (1e6, "µm")])
def test_metre_and_micrometre_tables_are_converted_with_a_notice(tmp_path, reference, scale, unit):
    f = tmp_path / "w.txt"
    f.write_text(_table(load_profile("S1002"), scale=scale, fmt="{:.9g}"))
    with pytest.warns(WheelRailWarning, match=f"read as {unit}"):
        w = read_profile(f, kind="wheel", flange_back=-0.070)
    assert np.allclose(w.y, load_profile("S1002").y, atol=1e-9)
    assert solve_contact(LOAD, wheel=w).p_max == pytest.approx(reference, rel=1e-6)


def test_a_span_that_fits_no_length_unit_is_refused(tmp_path):
    f = tmp_path / "w.txt"
    f.write_text(_table(load_profile("S1002"), scale=30.0))  # 3.9 m in "mm": neither mm, m nor µm
    with pytest.raises(ProfileFormatError, match="no wheel or rail profile in mm, m or µm"):
        read_profile(f, kind="wheel")
    with pytest.raises(ProfileFormatError, match="length_unit='mm'"):
        read_profile(f, kind="wheel", length_unit="mm")


@pytest.mark.parametrize("factor", ["0", "mm", "-1000", "nan"])
def test_a_bad_simpack_unit_factor_is_one_readable_line(tmp_path, factor):
    text = _builtin_path("S1002").read_text().replace("+1.000000000000000e+03", factor, 1)
    f = tmp_path / "bad.prw"
    f.write_text(text)
    with pytest.raises(ProfileFormatError, match="units.len.f"):
        read_profile(f)


def test_more_than_two_columns_are_refused_unless_chosen(tmp_path):
    w = load_profile("S1002")
    f = tmp_path / "three.txt"
    f.write_text("\n".join(f"{i} {a * 1e3:.6f} {b * 1e3:.6f}" for i, (a, b) in enumerate(zip(w.y, w.z))))
    with pytest.raises(ProfileFormatError, match="3 numbers on a line"):
        read_profile(f, kind="wheel")
    got = read_profile(f, kind="wheel", columns=(1, 2))
    assert np.allclose(got.y, w.y, atol=1e-9) and np.allclose(got.z, w.z, atol=1e-9)


def test_decimal_commas_are_read_with_a_notice(tmp_path):
    w = load_profile("S1002")
    f = tmp_path / "comma.csv"
    f.write_text(_table(w, sep=";").replace(".", ","))
    with pytest.warns(WheelRailWarning, match="decimal commas"):
        got = read_profile(f, kind="wheel")
    assert np.allclose(got.y, w.y, atol=1e-9)
    g = tmp_path / "ambiguous.csv"  # commas as decimal marks and as separators: four numbers, refused
    g.write_text(_table(w, sep=",").replace(".", ","))
    with pytest.raises(ProfileFormatError, match="4 numbers on a line"):
        read_profile(g, kind="wheel")


@pytest.mark.parametrize("encoding", ["utf-8-sig", "utf-16"])
def test_byte_order_marks_are_skipped(tmp_path, encoding):
    w = load_profile("S1002")
    f = tmp_path / "bom.txt"
    f.write_text("y [mm] z [mm]\n" + _table(w), encoding=encoding)
    got = read_profile(f, kind="wheel")
    assert np.allclose(got.y, w.y, atol=1e-9)


def test_a_left_side_wheel_table_is_refused_and_read_when_mirrored(tmp_path):
    w = load_profile("S1002")
    f = tmp_path / "left.txt"
    f.write_text("\n".join(f"{-a * 1e3:.6f} {b * 1e3:.6f}" for a, b in zip(w.y, w.z)))
    with pytest.raises(InputError, match="mirror_y=True"):
        read_profile(f, kind="wheel")
    assert np.allclose(read_profile(f, kind="wheel", mirror_y=True).y, w.y, atol=1e-9)
    g = tmp_path / "left-flagged.txt"
    g.write_text("# mirror.y = 1\n" + f.read_text())
    assert np.allclose(read_profile(g, kind="wheel").y, w.y, atol=1e-9)


@pytest.mark.parametrize(
    "comment,canted",
    [
        ("# UIC60, already canted 1:40", True),
        ("# UIC60, not canted", False),
        ("# UIC60", False),
        ("# canted = 1", True),
    ],
)
def test_whether_a_rail_is_stored_canted_comes_from_the_file(tmp_path, comment, canted):
    f = tmp_path / "rail.txt"
    f.write_text(comment + "\n" + _table(load_profile("UIC60-true")))
    r = read_profile(f, kind="rail")
    assert r.canted is canted
    s = solve_contact(LOAD, rail=r).summary()
    assert s["cant_applied"] == (0.0 if canted else pytest.approx(1 / 40))


def test_a_caller_may_still_say_canted_and_cant_overrides_the_file(tmp_path):
    f = tmp_path / "rail.txt"
    f.write_text(_table(load_profile("UIC60-true")))
    assert read_profile(f, kind="rail", canted=True).canted
    from wheelrail.geometry import TrackGeometry

    s = solve_contact(LOAD, rail=str(_builtin_path("UIC60")), track=TrackGeometry(cant=1 / 20)).summary()
    assert s["cant_applied"] == pytest.approx(1 / 20) and s["cant_source"] == "as given"


def test_no_warning_for_an_ordinary_file(tmp_path):
    f = tmp_path / "w.txt"
    f.write_text(_table(load_profile("S1002")))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        read_profile(f, kind="wheel")


def test_a_mirrored_canted_rail_gets_a_notice(tmp_path):
    r = load_profile("UIC60")
    f = tmp_path / "left.txt"
    f.write_text("# already canted\n" + "\n".join(f"{-a * 1e3:.6f} {b * 1e3:.6f}" for a, b in zip(r.y, r.z)))
    with pytest.warns(WheelRailWarning, match="gauge side of the head's middle"):
        read_profile(f, kind="rail")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        read_profile(f, kind="rail", mirror_y=True)


def test_the_cli_reads_chosen_columns(tmp_path, capsys):
    import json

    from wheelrail.cli import main

    w = load_profile("S1002")
    f = tmp_path / "three.txt"
    f.write_text("\n".join(f"{i} {a * 1e3:.6f} {b * 1e3:.6f}" for i, (a, b) in enumerate(zip(w.y, w.z))))
    assert main(["contact", "--wheel", str(f), "--wheel-columns", "1,2", "--flange-back-pos", "-70", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["p_max_Pa"] == pytest.approx(solve_contact(LOAD).p_max, rel=1e-4)  # 1 nm
