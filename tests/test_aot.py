"""The kernels compiled ahead of time (wheelrail._aot): the JIT kernels' results, found only for the current
sources, skipped for arguments of another layout, and what they are for: a short command never loads numba."""

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from wheelrail import _aot
from wheelrail.parameters import ParameterSet
from wheelrail.tangential import RollingState
from wheelrail.tangential.ecf import ECFOptions, ecf
from wheelrail.tangential.fastsim import fastsim

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def kp_contact():
    from wheelrail.normal import solve_contact

    return solve_contact(68670.0)


def _jit_elliptic():
    from wheelrail.normal._elliptic_kernel import complete_elliptic

    return complete_elliptic


#: the module of the current sources beside the package (make install builds it; one a first use built into the
#: user's cache folder does not count: the child processes below look in their own cache folders)
HERE_BUILT = any(Path(_aot.__file__).resolve().parent.glob(f"{_aot.module_name()}.*")) and _aot.load() is not None
built = pytest.mark.skipif(not HERE_BUILT, reason="compiled-ahead module not built (make install builds it)")


def test_makefile_rebuilds_on_the_same_sources():
    """``make`` rebuilds the module when a file of _aot.SOURCES changes: the two lists must be the same."""
    text = (ROOT / "Makefile").read_text().replace("\\\n", " ")
    listed = re.search(r"KERNEL_SOURCES := \$\(addprefix src/wheelrail/,([^)]*)\)", text).group(1).split()
    assert sorted(listed) == sorted(str(f.relative_to(ROOT / "src" / "wheelrail")) for f in _aot.SOURCES)


def test_another_processor_is_another_module(monkeypatch):
    """The module is built for the build machine's processor: another one (a shared directory, a copied image)
    does not find it and runs the JIT kernels."""
    name = _aot.module_name()
    assert "\n" in _aot.cpu_tag()  # the architecture and at least one more line of identity
    monkeypatch.setattr(_aot, "cpu_tag", lambda: "x86_64\nflags=sse2")
    assert _aot.module_name() != name


def test_a_changed_source_is_another_module(monkeypatch):
    name = _aot.module_name()
    assert re.fullmatch(r"_aot_[0-9a-f]{16}", name)
    monkeypatch.setattr(_aot, "fingerprint", lambda: "0" * 16)
    monkeypatch.setattr(_aot, "_module", _aot._UNSET)
    monkeypatch.setattr(_aot, "_wrapped", {})
    assert _aot.load() is None and _aot.kernel("ecf_kernel") is None  # stale or absent: the JIT kernels run


def _captured(monkeypatch, name, call):
    """Run ``call()`` and return the arguments it gave kernel ``name``."""
    seen = []
    real = _aot.run

    def spy(kname, args, jit):
        if kname == name:
            seen.append(args)
        return real(kname, args, jit)

    monkeypatch.setattr(_aot, "run", spy)
    call()
    monkeypatch.setattr(_aot, "run", real)
    assert seen, f"{name} was not called"
    return seen[-1]


CASES = [
    ("wet", 0.006, 0.0, 0.0, {}),
    ("wet", 0.04, 0.0, 0.0, {}),
    ("wet", 0.30, 0.0, 0.0, {}),
    ("wet", 0.04, 0.01, 0.2, {}),
    ("wet-film", 0.04, 0.0, 0.0, {}),
    ("dry", 0.04, 0.0, 0.0, {"slip_memory_length": 2e-4, "thermal_lag_time": 0.0}),
    ("wet", 0.04, 0.0, 0.0, {"plastic_branch": "paper"}),
]


@built
@pytest.mark.parametrize("law, xi, eta, spin, opts", CASES)
def test_compiled_ahead_ecf_kernel_is_the_jit_kernel(monkeypatch, kp_contact, law, xi, eta, spin, opts):
    import wheelrail.tangential._kernels as jit

    p = kp_contact.main
    g = p.grid(50, 14)
    st = RollingState.from_creepage(83.3, xi, eta, spin)
    args = _captured(
        monkeypatch,
        "ecf_kernel",
        lambda: ecf(g, p.flexibilities, st, ParameterSet(law).law(), ECFOptions(threads=1, **opts)),
    )
    ahead, now = _aot.kernel("ecf_kernel")(*args), jit.ecf_kernel(*args)
    assert len(ahead) == len(now)
    for a, b in zip(ahead, now):
        assert np.array_equal(a, b)  # the same source, flags and processor: the same bits
    assert np.abs(now[0]).max() > 0


@built
def test_compiled_ahead_fastsim_kernel_is_the_jit_kernel(monkeypatch, kp_contact):
    import wheelrail.tangential._kernels as jit

    p = kp_contact.main
    args = _captured(
        monkeypatch,
        "fastsim_kernel",
        lambda: fastsim(p.grid(40, 12), p.flexibilities, RollingState.from_creepage(30.0, 0.002, 0.001, 0.3)),
    )
    for a, b in zip(_aot.kernel("fastsim_kernel")(*args), jit.fastsim_kernel(*args)):
        assert np.array_equal(a, b)


@built
def test_another_layout_runs_the_jit_kernel():
    """The compiled module cannot check array layouts: the wrapper declines a strided array (None), and
    :func:`_aot.run` then gives the JIT kernel's answer."""
    m = np.linspace(0.0, 0.99, 40)
    k, e = np.empty(40), np.empty(40)
    assert _aot.kernel("complete_elliptic")(m, k, e) == 0
    strided = np.repeat(m, 2)[::2]  # the same values, every other element of a longer array
    assert not strided.flags.c_contiguous
    assert _aot.kernel("complete_elliptic")(strided, np.empty(40), np.empty(40)) is None
    k2, e2 = np.empty(40), np.empty(40)
    _aot.run("complete_elliptic", (strided, k2, e2), _jit_elliptic)
    assert np.array_equal(k2, k) and np.array_equal(e2, e)


_PROBE = """
import sys
from wheelrail.cli import main
code = main({args!r})
print("LOADED", [m for m in ("numba", "scipy.special", "scipy.linalg") if m in sys.modules])
"""


def _loaded(args):
    out = subprocess.run([sys.executable, "-c", _PROBE.format(args=args)], capture_output=True, text=True, check=True)
    return out.stdout.rsplit("LOADED", 1)[1].strip()


@built
def test_short_commands_load_neither_numba_nor_scipy():
    """What the module is for: ``wheelrail curve`` and a short ``wheelrail braking`` start without numba's
    half-second load or scipy.special's fifth of a second."""
    assert _loaded(["curve", "--creepage", "1,2"]) == "[]"
    assert _loaded(["braking", "--speed", "100", "--duration", "0.2", "--dt", "0.1", "--nx", "20", "--ny", "5"]) == "[]"


def test_a_long_run_loads_numba_for_its_threads():
    """prefer_threads: below THREADS_MIN_WORK cells the compiled-ahead kernel stays; above it numba is loaded
    so that the default threads share the strips (on a machine of more than one core)."""
    import os

    probe = (
        "import sys; from wheelrail.tangential.ecf import THREADS_MIN_WORK as W, prefer_threads as p; "
        "a = p(W / 10); b = 'numba' in sys.modules; c = p(W); print(a, b, c, 'numba' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True).stdout.split()
    if not HERE_BUILT:
        assert out[0] == "True"  # no compiled-ahead kernel: numba's threads are the default anyway
    else:
        assert out[:2] == ["False", "False"]
        multi = (os.cpu_count() or 1) > 1
        assert out[2:] == [str(multi), str(multi)]


@built
def test_a_sweep_task_runs_one_thread_without_loading_numba(tmp_path):
    """A sweep worker's task (runner.run_cases) asks for one thread: a short case runs on the compiled-ahead kernel
    and a long job does not load numba for threads (the workers share the cores); another thread keeps its
    default."""
    probe = (
        "import sys, threading; from wheelrail.studies.runner import run_cases; "
        "from wheelrail.tangential.ecf import THREADS_MIN_WORK as W, prefer_threads, kernel_threads; "
        "f = {'duration_s': 0.2, 'time_step_s': 0.1, 'nx': 20, 'ny': 5, 'speed_kmh': 100.0}; "
        f"r = run_cases([(f, 'probe')], {str(tmp_path)!r}); "
        "print(r[0]['status'], 'numba' in sys.modules, prefer_threads(10 * W), kernel_threads(), "
        "'numba' in sys.modules); "
        "t = threading.Thread(target=lambda: print(prefer_threads(10 * W))); t.start(); t.join()"
    )
    (tmp_path / "cases").mkdir()
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True).stdout.split()
    assert out[:5] == ["done", "False", "False", "1", "False"]
    import os

    assert out[5] == str((os.cpu_count() or 1) > 1)  # the other thread: a long job loads numba for its threads


def _first_use(monkeypatch, tmp_path, builder):
    """ensure_built as a fresh install meets it: no module beside the package, an empty cache, building allowed;
    ``builder(folder)`` stands in for the compiler run (returns its exit status)."""
    monkeypatch.setattr(_aot, "_HERE", tmp_path / "package")  # no module beside the package
    monkeypatch.setenv("WHEELRAIL_CACHE", str(tmp_path))
    monkeypatch.delenv("WHEELRAIL_AOT_BUILD", raising=False)
    monkeypatch.setattr(_aot, "_module", _aot._UNSET)
    monkeypatch.setattr(_aot, "_wrapped", {})
    monkeypatch.setattr(_aot, "_build_tried", False)
    calls = []

    def fake_run(cmd, **kw):
        calls.append(cmd)
        folder = Path(cmd[cmd.index("--dir") + 1])
        return subprocess.CompletedProcess(cmd, builder(folder), "", "no C compiler found")

    monkeypatch.setattr(subprocess, "run", fake_run)
    return calls


@built
def test_the_first_use_builds_into_the_cache_says_so_and_loads_it(monkeypatch, tmp_path):
    import io
    import shutil

    here = Path(_aot.__file__).resolve().parent
    module = next(here.glob(f"{_aot.module_name()}.*"))

    def builder(folder):  # the real module, as the compiler would have written it
        shutil.copyfile(module, folder / module.name)
        return 0

    calls = _first_use(monkeypatch, tmp_path, builder)
    assert _aot._find() is None  # nothing beside the package, nothing in the cache yet
    err = io.StringIO()
    assert _aot.ensure_built(err)
    lines = err.getvalue().splitlines()
    assert lines[0].startswith("wheelrail: compiling the fast kernels") and str(tmp_path / "kernels") in lines[0]
    assert lines[1].startswith("wheelrail: fast kernels ready (")
    assert len(calls) == 1 and calls[0][-2:] == ["--dir", str(tmp_path / "kernels")]
    assert _aot.load().__file__ == str(tmp_path / "kernels" / module.name)  # loaded from the cache
    m = np.linspace(0.0, 0.9, 8)
    assert _aot.kernel("complete_elliptic")(m, np.empty(8), np.empty(8)) == 0


def test_a_failed_first_use_build_says_why_once_and_the_jit_kernels_run(monkeypatch, tmp_path):
    import io

    calls = _first_use(monkeypatch, tmp_path, lambda folder: 1)
    err = io.StringIO()
    assert not _aot.ensure_built(err)
    assert "could not be built (no C compiler found)" in err.getvalue()
    marker = tmp_path / "kernels" / f"{_aot.module_name()}.failed"
    assert marker.read_text().strip() == "no C compiler found"
    monkeypatch.setattr(_aot, "_build_tried", False)  # the next process: the marker stops a retry
    assert not _aot.ensure_built(io.StringIO()) and len(calls) == 1
    m = np.linspace(0.0, 0.9, 8)
    k, e = np.empty(8), np.empty(8)
    _aot.run("complete_elliptic", (m, k, e), _jit_elliptic)  # the JIT kernel answers
    assert np.all(np.isfinite(k)) and k[0] == pytest.approx(np.pi / 2)


@built
@pytest.mark.parametrize("keep", [1000, 5000, 100_000])
def test_a_truncated_module_is_refused_before_loading_and_built_again(monkeypatch, tmp_path, keep):
    """A module cut short (a copy or build interrupted) made the dynamic loader fault (SIGBUS, no message): it is
    found damaged from its ELF header, said once, removed from the cache and built again (bad-input class 1)."""
    import io
    import shutil

    here = Path(_aot.__file__).resolve().parent
    module = next(here.glob(f"{_aot.module_name()}.*"))
    assert _aot.damaged(module) is None
    built_again = []

    def builder(folder):
        built_again.append(folder)
        shutil.copyfile(module, folder / module.name)
        return 0

    _first_use(monkeypatch, tmp_path, builder)
    cached = tmp_path / "kernels" / module.name
    cached.parent.mkdir(parents=True)
    cached.write_bytes(module.read_bytes()[:keep])
    assert "is truncated" in _aot.damaged(cached)
    err = io.StringIO()
    monkeypatch.setattr("sys.stderr", err)
    assert _aot._find() is None and not cached.exists()  # refused without loading, removed
    assert err.getvalue().count("is truncated") == 1
    assert _aot.load() is not None and built_again  # built again on first use
    assert _aot.damaged(cached) is None
