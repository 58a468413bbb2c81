"""The bad-input catalogue of docs/bad-input.md, fed to every command."""

import pytest

from wheelrail.cli import main


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("bad")
    (d / "empty.txt").write_text("")
    (d / "malformed.txt").write_text("-10 0.5\n0 0\n1 abc\n10 0.5\n")
    (d / "zigzag.txt").write_text("-10 0.5\n-5 0.1\n0 0\n-2 0.01\n5 0.1\n10 0.5\n")
    (d / "far.txt").write_text("\n".join(f"{300 + i} {0.01 * (i - 15) ** 2}" for i in range(31)))
    (d / "prog.csv").write_text("time [s],creepage [%]\n0,0\n1,abc\n")
    (d / "unknown_field.toml").write_text("[vary]\nspeeds = [1, 2]\n")
    (d / "empty_list.toml").write_text("[vary]\nspeed_kmh = []\n")
    (d / "bad.toml").write_text("[vary\nspeed_kmh = [1]\n")
    (d / "zip.toml").write_text("[zip]\nspeed_kmh = [1.0, 2.0]\nparams = ['wet']\n")
    (d / "ok.toml").write_text("[base]\nduration_s = 1.0\ntime_step_s = 0.1\n[vary]\nspeed_kmh = [300]\n")
    (d / "notasweep").mkdir()
    (d / "late_demand.csv").write_text("time [s],deceleration [m/s^2]\n2,1.0\n5,1.0\n")  # starts at 2 s
    (d / "typo_set.toml").write_text('extends = "wet"\n[coefficents]\nLe = 0.9\n')  # a table misspelt
    gap = '[[section]]\nstart_m = 0\nend_m = 300\nparams = "wet"\n[[section]]\nstart_m = 400\nparams = "dry"\n'
    (d / "gap.toml").write_text(gap)
    (d / "ctl.py").write_text("class NoPeriod:\n    def __call__(self, m):\n        return None\n")
    (d / "broken.py").write_text("class Broken(:\n")
    # issue 11: profiles that are not what they claim, CSVs whose units are open, specs that repeat or overreach
    from importlib import resources

    from wheelrail.profiles import load_profile

    prw = (resources.files("wheelrail.profiles") / "data" / "MBench_S1002_v3.prw").read_text()
    (d / "S1002.prw").write_text(prw)
    (d / "badunit.prw").write_text(prw.replace("+1.000000000000000e+03", "mm", 1))
    w = load_profile("S1002")
    rows = [f"{i} {a * 1e3:.5f} {b * 1e3:.5f}" for i, (a, b) in enumerate(zip(w.y, w.z))]
    (d / "three.txt").write_text("\n".join(rows))
    (d / "huge.txt").write_text("\n".join(f"{a * 3e4:.5f} {b * 3e4:.5f}" for a, b in zip(w.y, w.z)))
    (d / "left.txt").write_text("\n".join(f"{-a * 1e3:.5f} {b * 1e3:.5f}" for a, b in zip(w.y, w.z)))
    (d / "amb.csv").write_text("time,creepage\n0,0\n10,0.1\n")
    (d / "dup.toml").write_text("[vary]\nspeed_kmh = [300, 300.0]\n")
    (d / "bignx.toml").write_text("[vary]\nnx = [1000000]\n")
    (d / "nomu.csv").write_text("creepage [%],speed [km/h]\n1,30\n2,30\n3,30\n")
    (d / "meas.csv").write_text("creepage [%],mu [-]\n" + "".join(f"{i},0.2\n" for i in range(1, 9)))
    # the third round (docs/bad-input.md, "Nothing stale, nothing ignored, nothing unbounded")
    (d / "inches.txt").write_text("\n".join(f"{a / 0.0254:.6f} {b / 0.0254:.6f}" for a, b in zip(w.y, w.z)))
    (d / "traction.csv").write_text(
        "creepage [%],mu [-],speed [km/h]\n" + "".join(f"-{i},0.2,36\n" for i in range(1, 9))
    )
    (d / "speed0.csv").write_text("creepage [%],mu [-],speed [km/h]\n1,0.2,36\n2,0.25,0\n")
    (d / "mph.csv").write_text("creepage [%],mu [-],speed [mph]\n1,0.2,20\n2,0.25,20\n")
    (d / "warm.csv").write_text(
        "creepage [%],mu [-],temperature [°C]\n" + "".join(f"{i},0.2,{20 + i}\n" for i in range(1, 9))
    )
    (d / "zeros.csv").write_text("time [s],deceleration [m/s^2]\n0,0\n5,0\n")
    (d / "fitstr.toml").write_text("fit = 3\n")
    (d / "polach_set.toml").write_text('model = "polach"\nextends = "dry"\n')
    (d / "provtypo.toml").write_text('extends = "wet"\n[provenance]\nLee = "measured"\n')
    (d / "textcoef.toml").write_text('extends = "wet"\n[coefficients]\nLe = "0.9"\n')
    (d / "nan_track.toml").write_text('[[section]]\nstart_m = nan\nparams = "dry"\n')
    (d / "typo_track.toml").write_text('[[section]]\nstart_m = 0\nparams = "wett"\n')
    (d / "wsp_ideal.toml").write_text('kind = "stop"\n[base]\ntarget_creepage_pct = 5.0\n[vary]\nspeed_kmh = [30]\n')
    return d


CATALOGUE = [
    # (argv, needle)
    (["contact", "--load", "0"], "load"),
    (["contact", "--load=-5kN"], "load"),
    (["contact", "--load", "nan"], "load"),
    (["curve", "--load", "0"], "load"),
    (["braking", "--load=-5kN"], "load"),
    (
        ["curve", "--creepage", "0:100:10"],
        "creepage_pct (longitudinal creepage (negative: traction)) = 100 % is outside",
    ),
    (["curve", "--creepage=-100"], "= -100 % is outside (-100, 100) %"),
    (["braking", "--max-creepage", "120"], "(0, 100) %"),
    (["braking", "--limit", "0.0001", "--programme", "sine"], "eq23 programme only"),
    (["curve", "--speed=-300"], "speed"),
    (["braking", "--speed=-300"], "speed"),
    (["braking", "--deceleration", "9"], "stops the train"),
    (["contact", "--rail", "{far.txt}"], "do not "),
    (["curve", "--rail", "{far.txt}"], "do not "),
    (["braking", "--rail", "{far.txt}"], "do not "),
    (["contact", "--rail", "{empty.txt}"], "empty.txt: a profile needs at least 3 points"),
    (["contact", "--rail", "{malformed.txt}"], "malformed.txt:3"),
    (["curve", "--rail", "{malformed.txt}"], "malformed.txt:3"),
    (["contact", "--rail", "{zigzag.txt}"], "not monotone"),
    (["braking", "--rail", "{zigzag.txt}"], "not monotone"),
    (["contact", "--wheel", "S1003"], "built-in name"),
    (["curve", "--params", "damp"], "valid: dry, low-adhesion, very-low-adhesion, wet, wet-film, wet-isothermal"),
    (["curve", "--lateral", "150"], "lateral_pct (lateral creepage eta) = 150 % is outside (-100, 100) %"),
    (["curve", "--spin", "abc"], "--spin 'abc' is not understood"),
    (["curve", "--lateral", "0:1:0.5", "--spin", "0:1:0.5"], "only one of"),
    (["curve", "--yaw", "4", "--spin", "0.1"], "--yaw sets the lateral creepage"),
    (["curve", "--yaw", "4", "--semi-axes", "6,6"], "yaw_mrad would be ignored"),
    (["curve", "--speed", "50,fast"], "is not a number or a comma list"),
    (["curve", "--speed", "50,100", "--yaw", "4"], "give one --speed"),
    (["curve", "--model", "mixed", "--params", "wet"], 'takes a set with law = "mixed"'),
    (["braking", "--model", "mixed", "--params", "wet"], 'takes a set with law = "mixed"'),
    (["braking", "--params", "damp"], "valid: dry, low-adhesion, very-low-adhesion, wet, wet-film, wet-isothermal"),
    (["braking", "--programme", "zigzag"], "valid: sine, cosine, eq23"),
    (["braking", "--programme", "{prog.csv}"], "prog.csv:3"),
    (["sweep", "{unknown_field.toml}", "--out", "{out}"], "unknown field 'speeds'"),
    (["sweep", "{empty_list.toml}", "--out", "{out}"], "non-empty list"),
    (["sweep", "{bad.toml}", "--out", "{out}"], "not valid TOML"),
    (["sweep", "{zip.toml}", "--out", "{out}"], "equal lengths"),
    (["sweep", "{missing.toml}", "--out", "{out}"], "sweep spec"),
    (["sweep", "{ok.toml}", "--out", "/proc/forbidden/out", "--workers", "0"], "cannot create output directory"),
    (["curve", "--out", "/proc/forbidden/c.csv"], "does not exist"),
    (["braking", "--out", "/proc/forbidden/run"], "output directory"),
    (["paper", "--out", "/proc/forbidden/run"], "output directory"),
    (["paper", "--out", "{out}", "--cases", "fig99"], "unknown paper case"),
    (["sweep", "--status", "{notasweep}"], "not a sweep directory"),
    (["contact", "--gauge", "-5"], "gauge"),
    (["contact", "--plot", "/nonexistent/dir/x.png"], "does not exist"),
    (["contact", "--method", "analyn"], "invalid choice"),
    (["contact", "--dy", "nan"], "must be finite"),
    (["curve", "--semi-axes", "6"], "semi-axes"),
    (["curve", "--mu", "0.3"], "--model fastsim"),
    (["curve", "--model", "polach", "--max-iterations", "3"], "has no options"),
    (["braking", "--nx", "1"], "nx (cells per strip) = 1 is outside [2, 5000]"),
    (["stop", "--demand=-1"], "demanded deceleration"),
    (["stop", "--axles", "0"], "axles (axles per car) = 0"),
    (["stop", "--inertia=-120"], "inertia_kgm2 (rotational inertia of a wheelset) = -120"),
    (["stop", "--track", "{gap.toml}"], "gap between 300 m and 400 m"),
    (["stop", "--controller", "wsp", "--target-creepage", "5"], "ideal controller only"),
    (["stop", "--max-creepage", "5"], "unrecognized arguments"),
    # issue 21: the closed loop's new settings
    (["stop", "--wsp", "slip_dumb=0.1"], "did you mean slip_dump?"),
    (["stop", "--wsp", "slip_dump=abc"], "must be a number (SI units)"),
    (["stop", "--ground-speed", "--controller", "none"], "wsp controller only"),
    (["stop", "--actuator", "dead_time=-1"], "must not be negative"),
    (["stop", "--sensor-noise=-1"], "sensor_noise_mps"),
    (["stop", "--period", "0.01"], "outside [0.1, 1000] ms"),
    (["stop", "--map-tolerance", "1"], "map_tolerance"),
    (["stop", "--sand-axles", "x"], "give axle numbers from 1"),
    (["stop", "--sand-effect", "2"], "sand_effect"),
    (["wsp-test", "--controller", "{missing.py}:Mine"], "missing.py does not exist"),
    (["wsp-test", "--controller", "{ctl.py}:Nope"], "has no Nope"),
    (["wsp-test", "--controller", "{ctl.py}:NoPeriod"], "needs a period"),
    (["wsp-test", "--controller", "{broken.py}:Broken"], "failed to import: SyntaxError"),
    (["wsp-test", "--speeds", "300,fast"], "comma list"),
    (["contact", "--method", "exact", "--element", "0"], "= 0 mm is outside [0.01, 2] mm"),
    (["curve", "--bound", "pressure"], "--model fastsim"),
    (["contact", "--roll-axis", "axle"], "invalid choice"),
    # issue 11: nothing silently wrong
    (["contact", "--load", "1mN"], "case-sensitive"),
    (["contact", "--load", "1e-3"], "below what the lateral grid resolves"),
    (["contact", "--method", "hertz", "--wheel-radius", "430", "--rail-crown-radius", "300"], "did you give mm?"),
    (["contact", "--wheel-radius", "0.43", "--rail-crown-radius", "0.3", "--wheel", "worn-wheel"], "would be ignored"),
    (["contact", "--rail", "{S1002.prw}"], "is a wheel profile (by its SIMPACK header"),
    (["contact", "--wheel", "{badunit.prw}"], "units.len.f = 'mm'"),
    (["contact", "--wheel", "{three.txt}"], "3 numbers on a line"),
    (["contact", "--wheel", "{huge.txt}"], "no wheel or rail profile in mm, m or µm"),
    (["contact", "--wheel", "{left.txt}"], "mirror_y=True"),
    (["contact", "--plot", "{plot.xyz}"], "unknown format 'xyz'"),
    (["contact", "--plot", "{plot.png}", "--nx", "100000", "--ny", "100000"], "nx=100000 must be in [2, 5000]"),
    (["curve", "--out", "{notasweep}"], "it is a directory"),
    (["curve", "--creepage", "5:1:1"], "stop ≥ start and step > 0"),
    (["curve", "--creepage", "0:1e-9:1e-14"], "at most 100000"),
    (["curve", "--speed", "1e6"], "outside (0, 1000) km/h"),
    (["braking", "--dt", "0.6"], "does not divide the duration 10 s"),
    (["braking", "--programme", "{amb.csv}"], "amb.csv:1: column 'time' states no unit"),
    (["braking", "--programme", "{missing.csv}"], "not found"),
    (["braking", "--figures", "xyz", "--out", "{out}"], "formats are"),
    (["sweep", "{dup.toml}", "--out", "{out}"], "more than once"),
    (["sweep", "{bignx.toml}", "--out", "{out}"], "is outside [2, 5000]"),
    (["sweep", "{ok.toml}", "--out", "{out}", "--workers", "100000"], "workers=100000"),
    (["sweep", "{ok.toml}", "--out", "{out}", "--scheduler", "http://127.0.0.1:8787"], "scheduler address"),
    (["curve", "--model", "fastsim", "--entry-temperature", "100"], "the fastsim model has none"),
    (["curve", "--temperature", "40"], "is --entry-temperature"),
    (["stop", "--speed", "50", "--model", "polach", "--demand-file", "{late_demand.csv}"], "its times start at 2 s"),
    (["curve", "--params", "{typo_set.toml}"], "unknown key(s) 'coefficents' (did you mean 'coefficients'?)"),
    (["calibrate", "--model", "polach", "--data", "{nomu.csv}", "--speed", "36"], "no column named 'mu'"),
    (["calibrate", "--model", "polach", "--data", "{meas.csv}"], "give the speed"),
    (["calibrate", "--model", "ecf", "--data", "{meas.csv}", "--speed", "36"], "which ECF coefficients"),
    (
        ["calibrate", "--model", "polach", "--data", "{meas.csv}", "--speed", "36", "--entry-temperature", "30"],
        "has none",
    ),
    (["calibrate", "--model", "fastsim", "--data", "{meas.csv}", "--speed", "36", "--fit", "kA"], "no parameter 'kA'"),
    (["contact", "--method", "hertz", "--epsilon", "0.2"], "method 'hertz' does not use it"),
    (["contact", "--element", "0.1"], "method 'kp' does not use it"),
    (["contact", "--patch-combination", "3"], "D_COMB: method 'kp' does not use it"),
    (["contact", "--method", "exact", "--patch-combination", "9"], "must lie in [0, 8] mm"),
    (["curve", "--semi-axes", "6,4", "--wheel", "worn-wheel", "--dy", "5"], "wheel, dy_mm would be ignored"),
    (["curve", "--out", "{notasweep}/c.csv", "--speed=-300"], "outside (0, 1000) km/h"),
    # the third round of probes (docs/bad-input.md classes 1-7)
    (["curve", "--model", "fastsim", "--semi-axes", "0.006304,0.012607"], "did you give metres?"),
    (["contact", "--wheel", "{inches.txt}"], "(inches? convert them to mm)"),
    (["stop", "--model", "polach", "--params", "dry", "--temperature", "300"], "has no temperature"),
    (["calibrate", "--model", "polach", "--data", "{warm.csv}", "--speed", "36"], "has no temperature"),
    (["calibrate", "--model", "polach", "--data", "{traction.csv}"], "opposite sign to the creepage"),
    (["calibrate", "--model", "polach", "--data", "{speed0.csv}"], "speed0.csv:3: 'speed [km/h]' = 0 km/h is outside"),
    (["calibrate", "--model", "polach", "--data", "{mph.csv}"], "states unit 'mph'"),
    (["calibrate", "--model", "polach", "--data", "{meas.csv}", "--speed", "36", "--starts", "0"], "starts = 0"),
    (
        ["calibrate", "--model", "polach", "--data", "{meas.csv}", "--speed", "36", "--config", "{fitstr.toml}"],
        "fit = 3 must be a list of names",
    ),
    (
        ["calibrate", "--model", "polach", "--data", "{meas.csv}", "--speed", "36", "--name", "../x", "--out", "{out}"],
        "give a plain name",
    ),
    (["curve", "--params", "{polach_set.toml}"], "is a polach parameter set"),
    (["curve", "--params", "{textcoef.toml}"], "Le = '0.9' is text, not a number"),
    (["curve", "--params", "{provtypo.toml}"], "[provenance] names no coefficient or option"),
    (["stop", "--model", "polach", "--track", "{nan_track.toml}"], "must be finite positions"),
    (["stop", "--model", "polach", "--track", "{typo_track.toml}"], "section 1: params = 'wett'"),
    (["stop", "--model", "polach", "--demand-file", "{zeros.csv}"], "every demand is 0 m/s^2"),
    (["stop", "--nx", "5000", "--ny", "2000"], "nx x ny = 5000 x 2000"),
    (["stop", "--inertia", "1e-6"], "outside [10, 10000] kg m^2"),
    (["contact", "--method", "exact", "--element", "0.01"], "million elements"),
    (["sweep", "{wsp_ideal.toml}", "--out", "{out}"], "case 1 (speed_kmh=30.0): target_creepage_pct applies"),
    (["braking", "--dt", "1e-9"], "more than 1e+06"),
    (["export", "table", "--out", "/", "--model", "polach"], "names a folder"),
    (["braking", "--limit-mode", "scale"], "give limit_pct with it"),
    (["stop", "--model", "polach", "--sand-effect", "0.3"], "give sand_axles with it"),
    (["stop", "--model", "polach", "--sand-axles", "1"], "sand a contaminated rail"),
]


@pytest.mark.parametrize("argv,needle", CATALOGUE, ids=[" ".join(a) for a, _ in CATALOGUE])
def test_bad_input(files, tmp_path, capsys, argv, needle):
    names = {p.name: str(p) for p in files.iterdir()}
    names["missing.toml"] = str(files / "missing.toml")
    names["missing.csv"] = str(files / "missing.csv")
    names["missing.py"] = str(files / "missing.py")
    names["plot.xyz"] = str(tmp_path / "c.xyz")
    names["plot.png"] = str(tmp_path / "c.png")
    names["out"] = str(tmp_path / "out")
    args = [
        a.format(**{k.replace(".", "_"): v for k, v in names.items()}) if "{" in a else a
        for a in (x.replace(".", "_") if x.startswith("{") else x for x in argv)
    ]
    try:
        code = main(args)
    except SystemExit as exc:  # argparse's own errors
        code = exc.code
    err = capsys.readouterr().err
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert code not in (0, None)
    assert len(lines) == 1, err
    assert needle in lines[0], lines[0]
    assert "Traceback" not in err and lines[0].startswith("wheelrail: error:")
    out = tmp_path / "out"
    for marker in ("summary.json", "report.md", "index.csv", "braking_summary.json"):
        assert not (out / marker).exists()


def _one_line(capsys, argv):
    code = main(argv)
    err = capsys.readouterr().err
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert code == 2 and len(lines) == 1 and lines[0].startswith("wheelrail: error:"), err
    return lines[0]


def test_bounded_reads_refuse_fifos_devices_and_oversized_files(tmp_path, capsys, monkeypatch):
    import os

    fifo = tmp_path / "wheel.fifo"
    os.mkfifo(fifo)  # nobody writes to it: a reader that opened it would wait for ever
    assert "not a regular file" in _one_line(capsys, ["contact", "--wheel", str(fifo)])
    line = _one_line(capsys, ["calibrate", "--model", "polach", "--data", "/dev/zero", "--speed", "36"])
    assert "not a regular file" in line
    big = tmp_path / "big.csv"
    with open(big, "wb") as fh:  # 3 MiB (sparse) against a limit of 1 MiB
        fh.truncate(3 * 1024 * 1024)
    monkeypatch.setenv("WHEELRAIL_MAX_INPUT_MB", "1")
    line = _one_line(capsys, ["calibrate", "--model", "polach", "--data", str(big), "--speed", "36"])
    assert "3.0 MiB, over the 1 MiB" in line and "WHEELRAIL_MAX_INPUT_MB" in line
    assert "is a directory" in _one_line(capsys, ["braking", "--programme", str(tmp_path) + "/"])


# ---- the third round of probes (shared sample of docs/bad-input.md's classes 1-4) ------------------------------
def _chain(tmp_path):
    """A parameter file extending one in a sub-folder by a relative path, and a track file naming the first."""
    sub = tmp_path / "sets" / "inner"
    sub.mkdir(parents=True)
    (sub / "base.toml").write_text('extends = "wet"\ndescription = "b"\n[coefficients]\nLe = 0.9\n')
    (tmp_path / "sets" / "top.toml").write_text('extends = "inner/base.toml"\n[coefficients]\nLp = 4.0\n')
    (tmp_path / "track.toml").write_text('[[section]]\nstart_m = 0\nparams = "sets/top.toml"\n')
    return tmp_path / "sets" / "top.toml", sub / "base.toml", tmp_path / "track.toml"


def test_relative_paths_are_resolved_from_the_naming_file(tmp_path, monkeypatch):
    """Class 4: `extends`, a track section's params and a spec's file fields are found beside the file that names
    them, whatever the working directory."""
    from wheelrail.dynamics.track import TrackConditions
    from wheelrail.parameters import ParameterSet
    from wheelrail.studies import SweepSpec

    top, base, track = _chain(tmp_path)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    ps = ParameterSet(str(top))
    assert ps.coefficients["Le"] == 0.9 and ps.coefficients["Lp"] == 4.0  # both files read
    (sec,) = TrackConditions.from_toml(track).sections
    assert sec.params == str(tmp_path / "sets" / "top.toml")
    (tmp_path / "spec.toml").write_text('kind = "stop"\n[base]\ntrack = "track.toml"\nnx = 10\nny = 4\n'
                                        '[vary]\nspeed_kmh = [30]\n')  # fmt: skip
    spec = SweepSpec.load(tmp_path / "spec.toml")
    assert spec.base["track"] == str(tmp_path / "track.toml")


def test_editing_a_file_a_file_names_changes_what_depends_on_it(tmp_path):
    """Class 1: a sweep case's identity, the provenance's inputs and the adhesion map's key follow the files a file
    names (an extends chain, a track's sets, a profile's bytes), not their names."""
    from wheelrail.dynamics.adhesion_map import MapAxes, _key
    from wheelrail.profiles import load_profile
    from wheelrail.provenance import input_files
    from wheelrail.simulation import ContactSetup, ModelSetup
    from wheelrail.studies.spec import case_id

    top, base, track = _chain(tmp_path)
    assert input_files(["--track", str(track)]) == [str(track), str(top), str(base)]
    before = {k: case_id({k: str(v)}, "stop") for k, v in (("params", top), ("track", track))}
    base.write_text(base.read_text().replace("0.9", "0.95"))
    after = {k: case_id({k: str(v)}, "stop") for k, v in (("params", top), ("track", track))}
    assert all(before[k] != after[k] for k in before)
    # a profile file edited in place: the map of a contact on it is another map
    w = load_profile("S1002")
    prof = tmp_path / "wheel.txt"
    prof.write_text("\n".join(f"{y * 1e3:.6f} {z * 1e3:.6f}" for y, z in zip(w.y, w.z)))
    axes = MapAxes().resolved(25.0, 30.0)
    model = ModelSetup("polach", "dry")
    k1 = _key(model, ContactSetup(wheel=str(prof)), axes)
    prof.write_text("\n".join(f"{y * 1e3:.6f} {z * 1e3 + 0.01 * y * 1e3:.6f}" for y, z in zip(w.y, w.z)))
    assert _key(model, ContactSetup(wheel=str(prof)), axes) != k1
    # and the exact contact's element size is part of it (probe S13)
    e1, e2 = (ContactSetup(method="exact", element_size=e) for e in (2e-4, 1e-4))
    assert _key(model, e1, axes) != _key(model, e2, axes)


def test_a_damaged_cache_entry_is_rebuilt_with_a_notice(tmp_path, monkeypatch, capsys):
    """Class 1: a map file cut short is not a traceback: one notice, the map built again, the stop the same."""
    import json

    monkeypatch.setenv("WHEELRAIL_CACHE", str(tmp_path / "cache"))
    argv = ["stop", "--model", "polach", "--params", "dry", "--speed", "20", "--nx", "20", "--ny", "5", "--json"]
    assert main(argv) == 0
    first = json.loads(capsys.readouterr().out)
    (npz,) = (tmp_path / "cache" / "maps").glob("*.npz")
    npz.write_bytes(npz.read_bytes()[:300])
    assert main(argv) == 0
    io = capsys.readouterr()
    assert "could not be used" in io.err and "built again" in io.err
    again = json.loads(io.out)
    assert again["stopping_distance_m"] == first["stopping_distance_m"]
    assert again["maps"][0]["cached"] is False and again["maps"][0]["rebuilt_because"]


def test_every_column_unit_is_converted_or_refused(tmp_path):
    """Class 2: the measurement reader converts each stated unit (one reader for every CSV), refuses units it does
    not know with the allowed ones, and values out of bounds with the file and line."""
    import numpy as np

    from wheelrail.calibration import Measurements
    from wheelrail.errors import InputError

    a = tmp_path / "a.csv"
    a.write_text("creepage [%],mu [-],speed [km/h],load [kN]\n1,0.2,36,100\n2,0.25,72,50\n")
    b = tmp_path / "b.csv"
    b.write_text("creepage [-]\tmu\tspeed [m/s]\tload [N]\n0.01\t0.2\t10\t100000\n0.02\t0.25\t20\t50000\n")
    ma, mb = Measurements.from_csv(a), Measurements.from_csv(b)
    for k in ("creepage", "mu", "speed", "load"):
        np.testing.assert_allclose(getattr(ma, k), getattr(mb, k), rtol=1e-12)
    c = tmp_path / "c.csv"
    c.write_text("creepage [%],mu [-],speed [mph]\n1,0.2,20\n")
    with pytest.raises(InputError, match=r"c.csv:1: column 'speed \[mph\]' states unit 'mph'; write it as .*km/h"):
        Measurements.from_csv(c)
    d = tmp_path / "d.csv"
    d.write_text("creepage [%],mu [-],speed [km/h]\n1,0.2,36\n2,0.25,0\n")
    with pytest.raises(InputError, match=r"d.csv:3: 'speed \[km/h\]' = 0 km/h is outside \(0, 1080\) km/h"):
        Measurements.from_csv(d)
    import hashlib

    bom = tmp_path / "bom.csv"
    bom.write_bytes(b"\xef\xbb\xbf" + a.read_bytes())
    assert Measurements.from_csv(bom).sha256 == hashlib.sha256(bom.read_bytes()).hexdigest()  # probe S19


@pytest.mark.parametrize("odd", ["with space", 'quote\'d "x"', "back\\slash", "ümlaut-ß-東"])
def test_unusual_file_names_round_trip(tmp_path, monkeypatch, capsys, odd):
    """Class 4: a data file, an output folder and a set name with spaces, quotes, backslashes and non-ASCII
    characters go through calibrate, the written set is read back by curve, and it gives the fit's μ."""
    import hashlib
    import json
    import shutil
    from pathlib import Path

    monkeypatch.chdir(tmp_path)
    data = tmp_path / f"{odd}.csv"
    shutil.copyfile(Path(__file__).parents[1] / "examples" / "measured.csv", data)
    out = tmp_path / f"out {odd}"
    argv = ["calibrate", "--model", "polach", "--data", str(data), "--fit", "mu0,kA", "--starts", "1", "--nx", "30",
            "--ny", "8", "--out", str(out), "--name", odd, "--json"]  # fmt: skip
    assert main(argv) == 0
    fit = json.loads(capsys.readouterr().out)
    written = out / f"{odd}.toml"
    assert written.is_file() and (out / f"{odd}_fit.csv").is_file()
    assert fit["data_sha256"] == hashlib.sha256(data.read_bytes()).hexdigest()
    curve = ["curve", "--model", "polach", "--params", str(written), "--creepage", "2", "--speed", "36"]
    assert main([*curve, "--semi-axes", "6.304,12.607", "--load", "106.7kN", "--nx", "30", "--ny", "8", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["parameter_set"] == str(written)


def test_what_wheelrail_writes_it_reads_back(tmp_path, capsys):
    """Class 4: a calibrated set gives, read back through --params, the μ the fit printed; a stop's netCDF holds
    the distance its summary states; a sweep's spec.json loads as the spec it came from."""
    import json

    import numpy as np
    import xarray as xr

    from wheelrail.calibration import Measurements, calibrate
    from wheelrail.simulation import ContactSetup, ModelSetup, creep_curve
    from wheelrail.studies import SweepSpec

    contact = ContactSetup(semi_axes=(6.304e-3, 12.607e-3), wheel_load=106.7e3)
    xi = np.linspace(0.002, 0.1, 10)
    mu = creep_curve(ModelSetup("polach", "dry", nx=30, ny=8), xi, 10.0, contact).mu.values
    r = calibrate("polach", Measurements.from_arrays(xi, mu + 0.01, speed=10.0), contact, starts=1, nx=30, ny=8)
    path = tmp_path / "fitted.toml"
    path.write_text(r.to_toml("fitted"))
    back = creep_curve(ModelSetup("polach", str(path), nx=30, ny=8), xi, 10.0, contact).mu.values
    np.testing.assert_allclose(back, r.fit_mu, rtol=1e-9)
    assert main(["stop", "--model", "polach", "--params", "dry", "--speed", "20", "--nx", "20", "--ny", "5",
                 "--out", str(tmp_path / "s"), "--json"]) == 0  # fmt: skip
    s = json.loads(capsys.readouterr().out)
    ds = xr.load_dataset(tmp_path / "s" / "stop.nc")
    assert float(ds["position"][-1]) == pytest.approx(s["stopping_distance_m"], rel=1e-3)  # the last record
    assert json.loads(ds.attrs["summary"])["stopping_distance_m"] == s["stopping_distance_m"]
    spec = SweepSpec({"kind": "stop", "base": {"nx": 10, "ny": 4}, "vary": {"speed_kmh": [20.0, 30.0]}})
    again = SweepSpec(json.loads(json.dumps(spec.to_dict())))
    assert again.cases() == spec.cases()


def test_stop_sweeps_are_bit_for_bit_reproducible(tmp_path):
    """Probe S18: the stop datasets a sweep stores hold no runtimes, so two runs give identical files."""
    from wheelrail.studies import sweep

    spec = {"kind": "stop", "base": {"nx": 10, "ny": 4, "model": "polach", "params": "dry"},
            "vary": {"speed_kmh": [20.0]}}  # fmt: skip
    for out in ("a", "b"):
        sweep(spec, tmp_path / out, workers=0)
    (fa,) = (tmp_path / "a" / "cases").glob("*.nc")
    assert fa.read_bytes() == (tmp_path / "b" / "cases" / fa.name).read_bytes()


def test_an_output_that_is_a_fifo_is_written_into_not_replaced(tmp_path):
    """Class 5: writing onto a device or FIFO must not rename a file over it (run as root, that replaced
    /dev/zero): a FIFO with a reader gets the bytes and stays a FIFO; one without a reader is an error, no hang."""
    import os
    import stat
    import threading

    from wheelrail._io import write_atomic
    from wheelrail.errors import InputError

    fifo = tmp_path / "out.fifo"
    os.mkfifo(fifo)
    with pytest.raises(InputError, match="nobody reads the FIFO"):
        write_atomic(fifo, "x")
    got = []

    def read():
        with open(fifo, "rb") as fh:
            got.append(fh.read())

    reader = threading.Thread(target=read)
    reader.start()
    import time

    for _ in range(200):  # until the reader has opened its end
        try:
            write_atomic(fifo, "time [s]\n1\n")
            break
        except InputError:
            time.sleep(0.01)
    reader.join(5)
    assert got == [b"time [s]\n1\n"] and stat.S_ISFIFO(os.stat(fifo).st_mode)


def test_a_simulation_kept_in_memory_follows_an_edited_parameter_file(tmp_path, monkeypatch):
    """Class 1, in one process (a notebook): the maps a StopSimulation keeps are keyed on the content of its
    parameter file, so an edit between two runs builds new maps instead of reusing the old ones."""
    from wheelrail.dynamics import StopScenario, StopSimulation
    from wheelrail.simulation import ModelSetup

    monkeypatch.setenv("WHEELRAIL_CACHE", str(tmp_path / "cache"))
    f = tmp_path / "mine.toml"
    f.write_text('model = "polach"\nextends = "dry"\n[coefficients]\nmu0 = 0.30\n')
    sim = StopSimulation(scenario=StopScenario(initial_speed=8.0), model=ModelSetup("polach", str(f), nx=20, ny=5))
    first = sim.maps()
    assert sim.maps() is first  # kept while nothing changed
    f.write_text('model = "polach"\nextends = "dry"\n[coefficients]\nmu0 = 0.20\n')
    again = sim.maps()
    assert again is not first and again[0].key != first[0].key
    assert again[0].mu.max() < first[0].mu.max()
