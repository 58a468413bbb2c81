"""The compiled kernels built ahead of time, so that a short command never loads numba.

Loading numba and its first cached kernel costs about half a second per process (numba's import, then its
registries of typing and lowering, which in turn import ``scipy.linalg``), more than a short ``wheelrail curve``
computes. ``make install`` therefore also compiles the kernels of :data:`LAYOUTS` (the ECF and FASTSIM kernels,
the complete elliptic integrals) into one extension module with numba's ahead-of-time compiler
(``numba.pycc``; the same source, the same compiler flags, the build machine's processor), which imports in a
millisecond and needs only numpy. The module's name carries a fingerprint of the sources that decide the compiled
code (:data:`SOURCES`) and of the processor (:func:`cpu_tag`): after an edit, or on another machine sharing the
directory, the module is simply not found, and the JIT kernels run until it is rebuilt
(``python -m wheelrail._build_kernels``). After a plain ``pip install`` there is no module beside the package: the
first kernel call builds it into :func:`cache_dir` (:func:`ensure_built`, said on stderr) and :func:`load` finds it
there. Without a C compiler the build is skipped and everything runs on the JIT kernels; ``WHEELRAIL_AOT=0`` in the
environment turns the module off, ``WHEELRAIL_AOT_BUILD=0`` the build on first use. The results are the JIT
kernels' to the last bit (tested).
"""

from __future__ import annotations

import hashlib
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
#: the exported kernels and the dimensions of their arguments (0: the scalars record). Every array argument must
#: be C-contiguous float64 of that dimension, else the JIT kernel runs (the compiled module cannot check layouts).
#: Which module holds each kernel, and its record type, is the build's business (wheelrail._build_kernels.EXPORTS):
#: this loader imports no module above it
LAYOUTS = {
    "ecf_kernel": (2, 2, 2, 1, 1, 0),
    "fastsim_kernel": (2, 1, 1, 1, 2, 0),
    "complete_elliptic": (1, 1, 1),
    "exact_march": (2, 2, 2, 2, 2, 2, 2, 2),
    "exact_start": (2, 2, 2, 1, 2, 2),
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


def cache_dir() -> Path:
    """Where a module built on first use goes (an installed package's folder may not be writable):
    wheelrail's cache folder ``kernels`` (:func:`wheelrail._io.cache_folder`)."""
    from wheelrail._io import cache_folder

    return cache_folder("kernels")


def damaged(path: Path) -> str | None:
    """Why the extension module file ``path`` must not be loaded (None: it looks whole). An ELF file shorter than
    its own section-header table ends (a copy or a build cut short) is refused before the dynamic loader maps it:
    the loader faults on a short ELF with SIGBUS instead of raising ``ImportError``. Other formats pass."""
    import struct

    try:
        size = path.stat().st_size
        with open(path, "rb") as fh:
            head = fh.read(64)
    except OSError as exc:
        return f"cannot be read ({exc.strerror or exc})"
    if head[:4] != b"\x7fELF":
        return None if size else "is empty"
    if len(head) < 64 or head[4] != 2:  # 64-bit ELF only (the 32-bit header is laid out otherwise)
        return None if head[4:5] == b"\x01" else "has a truncated ELF header"
    order = "<" if head[5] == 1 else ">"
    (shoff,) = struct.unpack_from(order + "Q", head, 0x28)
    shentsize, shnum = struct.unpack_from(order + "HH", head, 0x3A)
    end = shoff + shentsize * shnum
    if size < end:
        return f"is truncated ({size} of {end} bytes)"
    return None


_told: set = set()


def _from_file(name: str, folder: Path):
    """The extension module ``name`` from ``folder``, or None (none there, or a damaged file: said once on stderr
    and, in the cache folder, removed so that it is built again)."""
    import importlib.machinery
    import importlib.util
    import sys

    for suffix in importlib.machinery.EXTENSION_SUFFIXES:
        path = folder / f"{name}{suffix}"
        if path.is_file():
            why = damaged(path)
            if why is not None:
                if path not in _told:
                    _told.add(path)
                    again = "it is built again" if folder == cache_dir() else "the cache folder's is used or built"
                    sys.stderr.write(f"wheelrail: the compiled kernels {path} {why}; {again}\n")
                if folder == cache_dir():
                    try:
                        path.unlink()
                    except OSError:
                        pass
                return None
            spec = importlib.util.spec_from_file_location(f"{__package__}.{name}", path)
            mod = importlib.util.module_from_spec(spec)
            spec.loader.exec_module(mod)
            return mod
    return None


def _find():
    """The module of the current sources from the package's folder or :func:`cache_dir`, or None."""
    name = module_name()
    for folder in (_HERE, cache_dir()):
        try:
            mod = _from_file(name, folder)
        except (ImportError, OSError):
            mod = None
        if mod is not None:
            return mod
    return None


def load():
    """The compiled-ahead module for the current sources, or None (not built, stale, or ``WHEELRAIL_AOT=0``):
    from the package's folder (``make install``) or from :func:`cache_dir`; when neither has it, built there
    once (:func:`ensure_built`, unless ``WHEELRAIL_AOT_BUILD=0``)."""
    global _module
    if _module is _UNSET:
        _module = None
        if os.environ.get("WHEELRAIL_AOT", "1") != "0":
            _module = _find()
            if _module is None:
                ensure_built()
    return _module


_build_tried = False


def ensure_built(stream=None) -> bool:
    """Build the module into :func:`cache_dir` the first time a kernel is wanted and none is found, saying so on
    stderr (one line when it starts, one when it is ready, with its time); True if a module is loaded then.

    Not with ``WHEELRAIL_AOT=0`` or ``WHEELRAIL_AOT_BUILD=0``; once per process; a failed build leaves
    ``<module>.failed`` with its reason in the cache folder, and the JIT kernels run until that file is removed.
    Two processes starting together build once (a file lock)."""
    global _module, _build_tried
    if _build_tried or os.environ.get("WHEELRAIL_AOT", "1") == "0" or os.environ.get("WHEELRAIL_AOT_BUILD") == "0":
        return False
    _build_tried = True
    import subprocess
    import sys
    import time

    stream = stream or sys.stderr
    folder, name = cache_dir(), module_name()
    failed = folder / f"{name}.failed"
    if failed.exists():
        return False
    try:
        folder.mkdir(parents=True, exist_ok=True)
        from filelock import FileLock

        lock = FileLock(str(folder / ".build.lock"))
        lock.acquire(timeout=900)
    except Exception:  # no writable cache, or another build holds it for too long: the JIT kernels run
        return False
    try:
        _module = _find()
        if _module is not None:  # another process built it meanwhile
            return True
        stream.write(f"wheelrail: compiling the fast kernels for this machine, once (about 2 minutes; kept in "
                     f"{folder}) ...\n")  # fmt: skip
        stream.flush()
        t0 = time.perf_counter()
        env = {**os.environ, "WHEELRAIL_AOT_BUILD": "0"}  # (the builder's own kernel calls must not build again)
        run = subprocess.run([sys.executable, "-m", f"{__package__}._build_kernels", "--dir", str(folder)],
                             capture_output=True, text=True, env=env)  # fmt: skip
        _wrapped.clear()
        _module = _find() if run.returncode == 0 else None
        if _module is not None:
            stream.write(f"wheelrail: fast kernels ready ({time.perf_counter() - t0:.0f} s)\n")
            stream.flush()
            return True
        lines = (run.stdout + run.stderr).strip().splitlines()
        why = lines[-1] if lines else f"exit status {run.returncode}"
        failed.write_text(why + "\n", encoding="utf-8")
        stream.write(f"wheelrail: the fast kernels could not be built ({why}); the JIT kernels run (a slower start; "
                     f"remove {failed} to try again)\n")  # fmt: skip
        stream.flush()
        return False
    finally:
        lock.release()


def kernel(name: str):
    """``name`` from the compiled-ahead module wrapped so that it returns None (run the JIT kernel instead) when
    an argument is not an array of the compiled layout; None if there is no module."""
    if name in _wrapped:
        return _wrapped[name]
    mod = load()
    call = None
    fn = getattr(mod, name, None)  # None also for a module built before ``name`` joined LAYOUTS
    if fn is not None:
        dims = LAYOUTS[name]

        def call(*args):
            for a, nd in zip(args, dims):
                if nd and not (
                    isinstance(a, np.ndarray) and a.ndim == nd and a.dtype == np.float64 and a.flags.c_contiguous
                ):
                    return None
            return fn(*args)

    _wrapped[name] = call
    return call


def run(name: str, args: tuple, jit):
    """Kernel ``name`` of :data:`LAYOUTS` on ``args``: compiled ahead when that module is built and takes the
    arguments, else ``jit()`` (the caller's JIT kernel, imported only then; the same results)."""
    fn = kernel(name)
    out = fn(*args) if fn is not None else None
    if out is None:
        out = jit()(*args)
    return out
