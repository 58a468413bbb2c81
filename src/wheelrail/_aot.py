"""The compiled kernels built ahead of time, so that a short command never loads numba.

Loading numba and its first cached kernel costs about half a second per process (numba's import, then its
registries of typing and lowering, which in turn import ``scipy.linalg``), more than a short ``wheelrail curve``
computes. ``make install`` therefore also compiles the kernels of :data:`KERNELS` (the ECF and FASTSIM kernels,
the complete elliptic integrals) into one extension module with numba's ahead-of-time compiler
(``numba.pycc``; the same source, the same compiler flags, the build machine's processor), which imports in a
millisecond and needs only numpy. The module's name carries a fingerprint of the sources that decide the compiled
code (:data:`SOURCES`) and of the processor (:func:`cpu_tag`): after an edit, or on another machine sharing the
directory, the module is simply not found, and the JIT kernels run until it is rebuilt
(``python -m wheelrail._build_kernels``). Without a C compiler the build is skipped and everything runs
on the JIT kernels; ``WHEELRAIL_AOT=0`` in the environment turns the module off. The results are the JIT kernels'
to the last bit (tested).
"""

from __future__ import annotations

import hashlib
import importlib
import os
from pathlib import Path

import numpy as np

_HERE = Path(__file__).resolve().parent
#: the files whose text decides the compiled code (a change to any gives another module name)
SOURCES = tuple(
    _HERE / f
    for f in (
        "tangential/_kernels.py",
        "tangential/_scalars.py",
        "tangential/_codes.py",
        "parameters/layout.py",
        "lubrication.py",
        "normal/_elliptic_kernel.py",
        "tangential/_exact_kernels.py",
    )
)
PREFIX = "_aot_"
_TANGENTIAL = "wheelrail.tangential._kernels"
#: the exported kernels: their module, the dimensions of their arguments (0: the scalars record, named with the
#: Python types of its fields in that module). Every array argument must be C-contiguous float64 of that
#: dimension, else the JIT kernel runs (the compiled module cannot check layouts)
KERNELS = {
    "ecf_kernel": (_TANGENTIAL, (2, 2, 2, 1, 1, 0), "EcfScalars", "ECF_SCALAR_TYPES"),
    "fastsim_kernel": (_TANGENTIAL, (2, 1, 1, 1, 2, 0), "FastsimScalars", "FASTSIM_SCALAR_TYPES"),
    "complete_elliptic": ("wheelrail.normal._elliptic_kernel", (1, 1, 1), None, None),
    "exact_march": ("wheelrail.tangential._exact_kernels", (2, 2, 2, 2, 2, 2, 2, 2), None, None),
    "exact_start": ("wheelrail.tangential._exact_kernels", (2, 2, 2, 1, 2, 2), None, None),
}
_UNSET = object()
_module = _UNSET
_wrapped: dict = {}


def cpu_tag() -> str:
    """What identifies this machine's processor for compiled code: the architecture and, on Linux, the first
    processor's vendor, family, model and instruction-set flags (the module is built for the build machine's
    processor, so another processor must not load it: it could lack an instruction the module uses)."""
    import platform

    tag = [platform.machine()]
    keys = ("vendor_id", "cpu family", "model", "model name", "flags", "CPU implementer", "CPU part", "Features")
    try:
        with open("/proc/cpuinfo", encoding="utf-8", errors="replace") as fh:
            first = fh.read(1 << 16).split("\n\n", 1)[0]
    except OSError:
        first = ""
    for line in first.splitlines():
        key, _, value = line.partition(":")
        if key.strip() in keys:
            tag.append(f"{key.strip()}={value.strip()}")
    if len(tag) == 1:
        tag.append(platform.processor())
    return "\n".join(tag)


def fingerprint() -> str:
    """16 hex digits of the SHA-256 of :data:`SOURCES` and :func:`cpu_tag`: the compiled module's name is
    ``_aot_<fingerprint>``."""
    h = hashlib.sha256()
    for f in SOURCES:
        h.update(f.read_bytes())
    h.update(cpu_tag().encode())
    return h.hexdigest()[:16]


def module_name() -> str:
    return PREFIX + fingerprint()


def load():
    """The compiled-ahead module for the current sources, or None (not built, stale, or ``WHEELRAIL_AOT=0``)."""
    global _module
    if _module is _UNSET:
        _module = None
        if os.environ.get("WHEELRAIL_AOT", "1") != "0":
            try:
                _module = importlib.import_module(f"{__package__}.{module_name()}")
            except ImportError:
                pass
    return _module


def kernel(name: str):
    """``name`` from the compiled-ahead module wrapped so that it returns None (run the JIT kernel instead) when
    an argument is not an array of the compiled layout; None if there is no module."""
    if name in _wrapped:
        return _wrapped[name]
    mod = load()
    call = None
    fn = getattr(mod, name, None)  # None also for a module built before ``name`` joined KERNELS
    if fn is not None:
        dims = KERNELS[name][1]

        def call(*args):
            for a, nd in zip(args, dims):
                if nd and not (
                    isinstance(a, np.ndarray) and a.ndim == nd and a.dtype == np.float64 and a.flags.c_contiguous
                ):
                    return None
            return fn(*args)

    _wrapped[name] = call
    return call


def run(name: str, args: tuple):
    """Kernel ``name`` of :data:`KERNELS` on ``args``: compiled ahead when that module is built and takes the
    arguments, else the JIT kernel (the same results)."""
    fn = kernel(name)
    out = fn(*args) if fn is not None else None
    if out is None:
        out = getattr(importlib.import_module(KERNELS[name][0]), name)(*args)
    return out
