"""``python -m wheelrail._build_kernels``: compile the kernels ahead of time (``make install`` runs it; see
:mod:`wheelrail._aot`, which finds and runs the module). Never fails: without a compiler it says so and the JIT
kernels are used. A build tool, so it sits at the top of the layers: it imports the kernels it compiles."""

from __future__ import annotations

import importlib
import os
import shutil
from pathlib import Path

from wheelrail import _aot

_TANGENTIAL = "wheelrail.tangential._kernels"
#: what the build exports: kernel -> (its module, the scalars record's class and field types in that module, or
#: None); the argument layouts are :data:`wheelrail._aot.LAYOUTS`
EXPORTS = {
    "ecf_kernel": (_TANGENTIAL, "EcfScalars", "ECF_SCALAR_TYPES"),
    "fastsim_kernel": (_TANGENTIAL, "FastsimScalars", "FASTSIM_SCALAR_TYPES"),
    "complete_elliptic": ("wheelrail.normal._elliptic_kernel", None, None),
    "exact_march": ("wheelrail.tangential._exact_kernels", None, None),
    "exact_start": ("wheelrail.tangential._exact_kernels", None, None),
}


def _export_signature(dispatcher, dims, record_type):
    """The kernel's signature for the given argument dimensions and scalars record, its return type as the JIT
    compiler types it."""
    from numba import types

    argtypes = tuple(types.Array(types.float64, nd, "C") if nd else record_type for nd in dims)
    dispatcher.compile(argtypes)
    return dispatcher.overloads[argtypes].signature.return_type(*argtypes)


def build(directory: str | os.PathLike | None = None) -> Path:
    """Compile :data:`EXPORTS` into ``_aot_<fingerprint>`` in ``directory`` (default: the
    package's directory, where :func:`wheelrail._aot.load` looks), removing the modules of earlier sources there.
    Needs numba and a C compiler; returns the extension's path."""
    import tempfile
    import warnings

    import numba
    from numba.pycc import CC

    out = Path(directory) if directory is not None else Path(_aot.__file__).resolve().parent
    name = _aot.module_name()
    cc = CC(name)
    # compiled into a scratch folder beside the target and moved in whole (os.replace): a build cut short never
    # leaves a truncated module where the loader looks
    scratch = Path(tempfile.mkdtemp(prefix=".build-", dir=out))
    cc.output_dir = str(scratch)
    cc.target_cpu = "host"  # the JIT kernels' target: the same instructions, the same results
    cc.verbose = False
    for kname, (modname, record, field_types) in EXPORTS.items():
        dims = _aot.LAYOUTS[kname]
        mod = importlib.import_module(modname)
        rec_type = None
        if record is not None:
            rec_type = numba.typeof(getattr(mod, record)(*(t(1) for t in getattr(mod, field_types))))
        sig = _export_signature(getattr(mod, kname), dims, rec_type)
        cc.export(kname, sig)(_forward(getattr(mod, kname), len(dims)))
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            cc.compile()
        made = sorted(scratch.glob(f"{name}.*"))
        if not made:
            raise RuntimeError(f"numba.pycc wrote no {name} module into {out}")
        for f in made:
            os.replace(f, out / f.name)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    _warm_jit_cache(numba)
    built = sorted(out.glob(f"{name}.*"))
    for old in out.glob(f"{_aot.PREFIX}*"):
        if not old.name.startswith(name + "."):
            old.unlink()
    return built[0]


def _warm_jit_cache(numba) -> None:
    """Compile the threaded ECF kernel into numba's on-disk cache as well (the JIT kernels of the exported ones are
    compiled above): a long run that loads numba for its threads then finds it compiled instead of compiling it
    (tens of seconds) on first use."""
    from numba import types

    import wheelrail.tangential._kernels as K

    rec = numba.typeof(K.EcfScalars(*(t(1) for t in K.ECF_SCALAR_TYPES)))
    arrays = tuple(types.Array(types.float64, nd, "C") for nd in (2, 2, 2, 1, 1))
    K.ecf_kernel_threads.compile((*arrays, rec, types.int64))


def warm_stop_kernels() -> None:
    """Compile the closed-loop stop's kernels (:mod:`wheelrail.dynamics._kernels`, JIT with ``cache=True``) into
    numba's on-disk cache by running a short stop with each built-in controller and with an external one: the
    first ``wheelrail stop`` then loads them instead of compiling them (about 20 s). The map of the short stop is
    built in a temporary cache, which is removed."""
    import tempfile

    from wheelrail.dynamics import (
        Command,
        IdealCreepageController,
        NoController,
        StopScenario,
        StopSimulation,
        WSPController,
    )
    from wheelrail.simulation import ModelSetup

    class _Fill:
        period = 0.01

        def __call__(self, measurement):
            return Command(valves=[0] * len(measurement.wheel_speed))  # fill

    old = os.environ.get("WHEELRAIL_CACHE")
    with tempfile.TemporaryDirectory() as d:
        os.environ["WHEELRAIL_CACHE"] = d
        try:
            model = ModelSetup("polach", "dry", nx=20, ny=5)
            for controller in (NoController(), WSPController(), IdealCreepageController(), _Fill()):
                StopSimulation(scenario=StopScenario(initial_speed=5.0), controller=controller, model=model,
                               check_points=0).run()  # fmt: skip
        finally:
            if old is None:
                os.environ.pop("WHEELRAIL_CACHE", None)
            else:
                os.environ["WHEELRAIL_CACHE"] = old


def _forward(dispatcher, n):
    """A function of ``n`` arguments calling ``dispatcher`` (what ``numba.pycc`` exports)."""
    if n == 3:
        return lambda a0, a1, a2: dispatcher(a0, a1, a2)
    if n == 6:
        return lambda a0, a1, a2, a3, a4, a5: dispatcher(a0, a1, a2, a3, a4, a5)
    if n == 8:
        return lambda a0, a1, a2, a3, a4, a5, a6, a7: dispatcher(a0, a1, a2, a3, a4, a5, a6, a7)
    raise ValueError(f"no forwarding function of {n} arguments")


def main(argv=None) -> int:
    """``python -m wheelrail._build_kernels [--dir DIR]``: build the module (into the package's folder, or DIR);
    on failure say why (the JIT kernels remain). With ``--dir`` a failure exits 1 (the first-use build, which
    records it)."""
    import argparse
    import time

    ap = argparse.ArgumentParser(prog="python -m wheelrail._build_kernels")
    ap.add_argument("--dir", default=None, help="where to write the module (default: the package's folder)")
    args = ap.parse_args(argv)
    print("compiling the fast kernels ahead of time (about 2 minutes on 2 cores) ...", flush=True)
    t0 = time.perf_counter()
    try:
        path = build(args.dir)
    except Exception as exc:  # no compiler, no Python headers, ...: the package still works on the JIT kernels
        print(f"compiled-ahead kernels not built ({type(exc).__name__}: {exc}); the JIT kernels will be used")
        return 1 if args.dir else 0
    print(f"compiled-ahead kernels: {path.name} ({time.perf_counter() - t0:.0f} s)")
    t0 = time.perf_counter()
    try:
        warm_stop_kernels()
    except Exception as exc:  # the stop still works: it compiles its kernels on first use
        print(f"stop kernels not cached ({type(exc).__name__}: {exc}); the first stop compiles them")
        return 0
    print(f"stop kernels cached ({time.perf_counter() - t0:.0f} s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
