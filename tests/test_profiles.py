import numpy as np
import pytest

from wheelrail.errors import InputError, ProfileFormatError
from wheelrail.profiles import builtin_profiles, load_profile, read_profile
from wheelrail.profiles.io import envelope


@pytest.mark.parametrize("name", list(builtin_profiles()))
def test_every_builtin_parses(name):
    p = load_profile(name)
    assert p.kind in ("wheel", "rail")
    assert p.y[-1] > p.y[0]  # stored in ascending order along the profile (undercut sides may step back)
    assert len(p.y) > 300
    assert "Apache-2.0" in p.source
    y, z = p.surface()
    assert np.all(np.isfinite(z))
    assert np.allclose(np.diff(y), np.diff(y)[0])


def test_s1002_orientation_after_mirroring():
    # the S1002 file is stored mirrored (mirror.y = 1): after reading, the flange (z up to 28 mm down) lies at
    # negative y, near the flange back at -70 mm; the tread datum y = 0 has z = 0
    p = load_profile("S1002")
    assert p.y.min() == pytest.approx(-69.6126e-3, abs=1e-7)
    assert p.z.max() == pytest.approx(28.0e-3, abs=1e-5)
    assert p.y[np.argmax(p.z)] < -0.04
    assert np.interp(0.0, p.y, p.z) == pytest.approx(0.0, abs=1e-6)


def test_ban_and_prr_give_the_same_rail():
    a = load_profile("UIC60")
    b = load_profile("UIC60-ban")
    assert np.allclose(a.y, b.y, atol=1e-9)
    assert np.allclose(a.z, b.z, atol=1e-9)


def test_plain_table_roundtrip(tmp_path):
    src = load_profile("UIC60")
    f = tmp_path / "rail.csv"
    f.write_text("y_mm,z_mm\n" + "\n".join(f"{y * 1e3:.7f},{z * 1e3:.7f}" for y, z in zip(src.y, src.z)))
    p = read_profile(f, kind="rail")
    assert np.allclose(p.y, src.y, atol=1e-9)
    # descending order is accepted and stored ascending
    g = tmp_path / "rev.txt"
    g.write_text("# reversed\n" + "\n".join(f"{y * 1e3} {z * 1e3}" for y, z in zip(src.y[::-1], src.z[::-1])))
    assert np.allclose(read_profile(g, kind="rail").y, src.y)


def test_envelope_takes_the_top_of_an_undercut():
    # a polyline that steps back: at y = -8.5 mm three segments lie above each other (z = 0.375, 2.75 and
    # 4.722 mm); the top envelope keeps the highest (smallest z), the bottom one the lowest
    y = np.array([-10.0, -8.0, -9.0, 0.0, 10.0]) * 1e-3
    z = np.array([0.0, 0.5, 5.0, 0.0, 1.0]) * 1e-3
    yg, zg = envelope(y, z, 1e-4, upper=True)
    assert np.interp(-8.5e-3, yg, zg) == pytest.approx(0.375e-3, abs=1e-9)
    yg, zg = envelope(y, z, 1e-4, upper=False)
    assert np.interp(-8.5e-3, yg, zg) == pytest.approx(5e-3 - 0.5 / 9 * 5e-3, abs=1e-9)


@pytest.mark.parametrize(
    "name,text,needle",
    [
        ("empty.txt", "", "empty.txt"),
        ("bad.txt", "0 0\n1 0.1\n2 abc\n3 0.2\n", r"bad.txt:3"),  # the malformed line is named
        ("nan.txt", "0 0\n1 nan\n2 0.2\n", r"nan.txt:2"),
        ("zigzag.txt", "0 0\n10 0.01\n20 0.02\n15 0.03\n30 0.04\n", r"zigzag.txt:4.*not monotone"),
    ],
)
def test_malformed_tables_name_file_and_line(tmp_path, name, text, needle):
    f = tmp_path / name
    f.write_text(text)
    with pytest.raises(ProfileFormatError, match=needle):
        read_profile(f, kind="rail")


def test_simpack_without_points(tmp_path):
    f = tmp_path / "x.prr"
    f.write_text("header.begin\n type = 0\nheader.end\n")
    with pytest.raises(ProfileFormatError, match="point.begin"):
        read_profile(f)


def test_unknown_builtin_lists_names():
    with pytest.raises(InputError, match="S1002"):
        load_profile("S1003", kind="wheel")


def test_wrong_kind():
    with pytest.raises(InputError, match="rail profile"):
        load_profile("UIC60", kind="wheel")


def test_a_profile_file_is_read_once_per_content(tmp_path):
    from wheelrail.profiles import load_profile

    src = load_profile("UIC60")
    f = tmp_path / "rail.txt"
    f.write_text("\n".join(f"{y * 1e3:.6f} {z * 1e3:.6f}" for y, z in zip(src.y, src.z)))
    a, b = load_profile(f, kind="rail"), load_profile(f, kind="rail")
    assert a is b  # the same bytes: the profile parsed before
    f.write_text("\n".join(f"{y * 1e3:.6f} {z * 1e3 + 0.1:.6f}" for y, z in zip(src.y, src.z)))
    c = load_profile(f, kind="rail")
    assert c is not a and c.z[0] == pytest.approx(a.z[0] + 1e-4)  # a changed file is read anew


def test_the_profile_curve_is_the_natural_cubic_spline_through_the_points():
    from scipy.interpolate import CubicSpline

    from wheelrail.profiles import load_profile
    from wheelrail.profiles.io import natural_cubic_spline

    t = np.sort(np.random.default_rng(1).uniform(0, 10, 30))
    v = np.column_stack([np.sin(t), np.cos(t)])
    ts = np.linspace(t[0], t[-1], 500)
    np.testing.assert_allclose(natural_cubic_spline(t, v, ts), CubicSpline(t, v, bc_type="natural")(ts), atol=1e-12)
    # the curve passes through every point of a profile and has no kinks between them
    p = load_profile("S1002")
    y, z = p.curve()
    i = np.searchsorted(y, p.y[10:-10])
    assert np.max(np.abs(np.interp(p.y[10:-10], y, z) - p.z[10:-10])) < 1e-8
    turn = np.abs(np.diff(np.arctan2(np.diff(z), np.diff(y))))
    assert turn.max() < 1e-2  # 10 µm steps: direction changes by less than 0.6°
    assert i.size
