"""The records the compiled kernels take and return (numba-free, so that callers can build them without loading
numba): the scalars of the ECF and FASTSIM kernels, the Python type of each field, and the slots of the ECF
kernel's summary. Changing this file changes compiled code (it is one of the compiled-ahead module's sources).
"""

from __future__ import annotations

from collections import namedtuple

#: the summary the ECF kernel returns beside its maps (``stats``): largest temperature [°C] and stress magnitude [Pa],
#: the area outside the adhesion range [m²] and the most evaluations of a cell
STAT_T_MAX, STAT_TAU_MAX, STAT_SLIP_AREA, STAT_MAX_EVALS = range(4)
STATS = 4
#: the sums each strip keeps (Σ τ ΔA, Σ τ_y ΔA, Σ q ΔA, slip area), added in strip order at the end
SUMS = 4
#: scalars of the ECF kernel: flexibility L [m/Pa], dissipation kq [-], flash-temperature constant K, entry
#: temperature [°C], rolling speed V [m/s], law code, temperature dependence, plastic-branch code, own-cell
#: weight, temperature tolerance [K], evaluation cap, thermal-lag length ℓ [m], strip width [m], slip-memory
#: length d_c [m] (0: none), lateral flexibility L2 [m/Pa] and whether the bristles move in two dimensions
#: (combined creepage: ``uy`` is then the lateral displacement, the plastic branch incremental)
EcfScalars = namedtuple(
    "EcfScalars", "L kq K T_entry V law temp_dep branch own_weight tol maxit lag dy dc L2 two_d", module=__name__
)
#: the Python type of each :data:`EcfScalars` field (the compiled-ahead kernel is built for these)
ECF_SCALAR_TYPES = (float, float, float, float, float, int, bool, int, float, float, int, float, float, float, float,
                    bool)  # fmt: skip
#: scalars of the FASTSIM kernel: creepages ξ, η [-], spin φ [1/m], flexibilities L1–L3 [m/Pa], friction μ0 and
#: falling-law A [-], B [s/m], rolling speed V [m/s], falling friction on/off, strip width [m]
FastsimScalars = namedtuple("FastsimScalars", "xi eta phi L1 L2 L3 mu0 A B V falling dy", module=__name__)
#: the Python type of each :data:`FastsimScalars` field
FASTSIM_SCALAR_TYPES = (float,) * 10 + (bool, float)
