"""The README's commands as a new user types them: each parses as the CLI reads it, and each input file it names is
shipped with the repository or lies in a folder an earlier README command writes (``--out``)."""

import re
import shlex
from pathlib import Path

import pytest

from wheelrail.cli import build_parser

ROOT = Path(__file__).resolve().parents[1]
#: options whose value is an input file when it looks like a path (a built-in name such as "wet" is not)
INPUT_OPTIONS = ("--params", "--data", "--track", "--wheel", "--rail", "--programme-file", "--controller-file")


def _commands(name="README.md"):
    text = (ROOT / name).read_text()
    out = []
    for block in re.findall(r"```bash\n(.*?)```", text, re.S):
        for line in block.splitlines():
            words = shlex.split(line, comments=True)
            if words and words[0] == "wheelrail":
                out.append(words[1:])
    return out


def _looks_like_file(value: str) -> bool:
    return "/" in value or value.endswith((".toml", ".csv", ".txt", ".prr", ".prw", ".py"))


def test_every_readme_command_parses_and_names_files_that_exist():
    commands = _commands()
    assert len(commands) > 30
    parser = build_parser()
    written: list[Path] = []
    for words in commands:
        try:
            parser.parse_args(words)
        except SystemExit:
            pytest.fail(f"README command does not parse: wheelrail {shlex.join(words)}")
        named = [v for o, v in zip(words, words[1:]) if o in INPUT_OPTIONS and _looks_like_file(v)]
        if words[0] == "sweep" and len(words) > 1 and not words[1].startswith("-"):
            named.append(words[1])
        for value in named:
            path = Path(value)
            shipped = (ROOT / path).is_file()
            made = any(path.parts[: len(d.parts)] == d.parts for d in written)
            assert shipped or made, f"wheelrail {shlex.join(words)}: {value} is neither shipped nor written before"
        written += [Path(v) for o, v in zip(words, words[1:]) if o == "--out"]


def test_the_shipped_measurements_are_the_synthetic_ones():
    """examples/measured.csv is what the code writes, not typed in: synthetic Polach curves (examples/README.md)."""
    from wheelrail.calibration import Measurements, synthetic_measurements

    shipped = Measurements.from_csv(ROOT / "examples" / "measured.csv")
    made = synthetic_measurements()
    assert shipped.creepage == pytest.approx(made.creepage, rel=1e-7)
    assert shipped.mu == pytest.approx(made.mu, rel=1e-7)
    assert shipped.speed == pytest.approx(made.speed, rel=1e-7)


def test_every_example_file_is_listed_with_its_source():
    listed = (ROOT / "examples" / "README.md").read_text()
    for f in sorted((ROOT / "examples").iterdir()):
        if f.name != "README.md" and f.suffix in (".py", ".toml", ".csv"):
            assert f"`{f.name}`" in listed, f"examples/{f.name} is not in examples/README.md"
