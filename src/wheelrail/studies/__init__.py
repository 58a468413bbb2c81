"""Parameter studies: many braking runs on Dask, with a resumable, crash-safe result store.

A spec (:class:`SweepSpec`) names a base case and the fields to vary (user units of :mod:`wheelrail.inputs`);
:func:`sweep` runs the cases (``spec``, ``runner``) and stores each as it finishes (``store``): ``cases/<id>.nc``
and then ``cases/<id>.json``, so a run killed at any moment never leaves a partial file that looks finished;
re-running skips finished cases. Results are bit-for-bit deterministic for the same spec.
"""

from wheelrail.studies.runner import run_case, sweep
from wheelrail.studies.spec import SWEEP_FIELDS, SweepSpec, case_id
from wheelrail.studies.store import METRICS, open_sweep, sweep_status

__all__ = ["SweepSpec", "SWEEP_FIELDS", "case_id", "sweep", "run_case", "open_sweep", "sweep_status", "METRICS"]
