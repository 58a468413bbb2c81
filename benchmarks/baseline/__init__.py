"""The previous version's hot paths, kept for `make bench` to measure the current ones against in the same run.

* :mod:`kernels_v0`: the ECF kernel as it was when issue 14 was filed (commit c905e49), unchanged;
  :func:`ecf_kernel` adapts it to the current kernel's signature, so the braking loop can run on it.
* :func:`run_one_per_task`: the sweep runner's previous scheduling (one Dask task per case) with the default
  worker settings.
"""

from __future__ import annotations

import numpy as np


def ecf_kernel(u, uy, p, dx, coef, s):
    """The baseline ECF kernel behind the current signature (longitudinal only; returns the current tuple)."""
    from baseline import kernels_v0 as k0

    old = k0.EcfScalars(s.L, s.kq, s.K, s.T_entry, s.V, s.law, s.temp_dep, s.branch, s.own_weight, s.tol, s.maxit,
                        s.lag, s.dy)  # fmt: skip
    tau, T, up, q, el, its, nonconv, force, power = k0.ecf_kernel(u, p, dx, coef, old)
    # the summary the current kernel returns beside its maps (the previous one left it to the caller)
    slipping = (p > 0) & ~el
    stats = np.array([T.max(), np.abs(tau).max(), float(np.sum(slipping * dx[:, None])) * s.dy, its.max()])
    return tau, np.zeros_like(tau), T, up, q, el, its, nonconv, force, 0.0, power, np.zeros_like(tau), stats


def ecf_kernel_threads(u, uy, p, dx, coef, s, chunks):
    """The baseline kernel had no threads: it runs on one whatever ``chunks`` asks."""
    return ecf_kernel(u, uy, p, dx, coef, s)


class use_baseline_kernel:
    """Context manager: the package's ECF runs on the baseline kernel inside it (one thread, as it did)."""

    def __enter__(self):
        import wheelrail._aot as aot
        import wheelrail.tangential._kernels as kernels

        self._kernels, self._aot = kernels, aot
        self._current = kernels.ecf_kernel, kernels.ecf_kernel_threads
        kernels.ecf_kernel, kernels.ecf_kernel_threads = ecf_kernel, ecf_kernel_threads
        # and no compiled-ahead module (the previous version had none): every call goes to the (patched) JIT name
        self._wrapped = dict(aot._wrapped)
        aot._wrapped["ecf_kernel"] = None
        return self

    def __exit__(self, *exc):
        self._kernels.ecf_kernel, self._kernels.ecf_kernel_threads = self._current
        self._aot._wrapped.clear()
        self._aot._wrapped.update(self._wrapped)
        return False


def run_one_per_task(spec, out, scheduler):
    """The previous sweep scheduling: every pending case its own task, all submitted at once."""
    from pathlib import Path

    from distributed import Client, as_completed

    from wheelrail.studies.runner import run_case
    from wheelrail.studies.spec import SweepSpec, case_id
    from wheelrail.studies.store import prepare

    spec = spec if isinstance(spec, SweepSpec) else SweepSpec(spec)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    prepare(out, spec)
    with Client(scheduler) as client:
        futs = [client.submit(run_case, f, str(out.resolve()), spec.kind, case_id(f, spec.kind), pure=False)
                for f in spec.cases()]  # fmt: skip
        for fut in as_completed(futs):
            fut.result()
