import json

import pytest

from wheelrail.cli import main


def run(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_hertz_from_radii_json(capsys):
    code, out, err = run(
        capsys,
        "contact",
        "--method",
        "hertz",
        "--wheel-radius",
        "0.43",
        "--rail-crown-radius",
        "0.30",
        "--load",
        "68.67kN",
        "--json",
    )
    assert code == 0
    s = json.loads(out)
    # spec normal-contact §2.4
    assert s["a_e_m"] == pytest.approx(6.1395e-3, abs=1e-7)
    assert s["b_e_m"] == pytest.approx(4.8302e-3, abs=1e-7)
    assert s["p_max_Pa"] == pytest.approx(1105.6e6, abs=0.1e6)
    assert s["approach_m"] == pytest.approx(82.713e-6, abs=1e-9)


def test_kp_ten_kilonewton_json(capsys, tmp_path):
    png = tmp_path / "c.png"
    code, out, err = run(
        capsys, "contact", "--method", "kp", "--load", "10kN", "--dy", "0", "--json", "--plot", str(png)
    )
    assert code == 0
    s = json.loads(out)
    assert s["n_patches"] == 1
    assert s["load_N"] == pytest.approx(1e4, rel=1e-8)
    assert png.stat().st_size > 10_000


def test_human_summary(capsys):
    code, out, _ = run(capsys, "contact", "--load", "14t-axle")
    assert code == 0
    assert "p_max" in out and "MPa" in out


@pytest.mark.parametrize(
    "argv,needle",
    [
        (["contact", "--load=-3kN"], "load"),
        (["contact", "--load", "0"], "load"),
        (["contact", "--load", "nan"], "load"),
        (["contact", "--wheel", "S1003"], "S1002"),
        (["contact", "--dy", "nan"], "dy"),
        (["contact", "--method", "analyn"], "method"),
        (["contact", "--gauge", "-5"], "gauge"),
        (["contact", "--plot", "/nonexistent/dir/x.png"], "does not exist"),
    ],
)
def test_bad_input_gives_one_line(capsys, argv, needle):
    with pytest.raises(SystemExit) if argv[1] == "--method" or argv[1:2] == ["--dy"] else _nullcontext():
        code = main(argv)
        assert code != 0
    err = capsys.readouterr().err
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1, err
    assert needle in lines[0]
    assert "Traceback" not in err


class _nullcontext:
    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False


def test_malformed_profile_file(capsys, tmp_path):
    f = tmp_path / "w.txt"
    f.write_text("0 0\nfoo bar\n")
    code = main(["contact", "--rail", str(f)])
    err = capsys.readouterr().err
    assert code == 2
    assert "w.txt:2" in err and len(err.strip().splitlines()) == 1
