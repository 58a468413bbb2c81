"""The compiled ECF kernel against its own un-jitted source (a scalar reference that is plain Python)."""

import numpy as np
import pytest

from wheelrail.parameters import ParameterSet
from wheelrail.tangential import RollingState
from wheelrail.tangential.ecf import ecf


def test_compiled_kernel_equals_its_python_source(kp_contact):
    from wheelrail.tangential._kernels import EcfScalars, ecf_kernel

    p = kp_contact.main
    g = p.grid(12, 4)
    law = ParameterSet("wet").law()
    code, coef = law.kernel_spec()
    state = RollingState.from_creepage(83.3, 0.04)
    u = np.ascontiguousarray(((state.sliding_speed / state.rolling_speed) * g.distance_from_leading_edge)[:, ::-1])
    fl = p.flexibilities
    for two_d in (False, True):
        s = EcfScalars(fl.L1, 1.0, 2e-5, 25.0, state.rolling_speed, code, True, 2, 1.0, 1e-2, 100, 5e-4, g.dy, 0.0,
                       fl.L2, two_d)  # fmt: skip
        uy = 0.3 * u if two_d else u  # a lateral displacement of its own when the bristles move in 2-D
        args = (u, uy, g.pressure_from_leading_edge, np.ascontiguousarray(g.dx), coef, s)
        fast = ecf_kernel(*args)
        slow = ecf_kernel.py_func(*args)
        for a, b in zip(fast[:7], slow[:7]):
            assert np.allclose(a, b, rtol=1e-10, atol=1e-12)
        assert fast[7] == slow[7] and fast[8] == pytest.approx(slow[8], rel=1e-10)
        assert (np.abs(fast[1]).max() > 0) == two_d


def test_wrapper_result_is_the_kernel_output(kp_contact):
    p = kp_contact.main
    g = p.grid(30, 8)
    r = ecf(g, p.flexibilities, RollingState.from_creepage(83.3, 0.04), ParameterSet("wet").law())
    assert r.force_x == pytest.approx(float(np.sum(r.tau_x * g.area)))
    assert r.dissipated_power == pytest.approx(float(np.sum(r.heat_flux * g.area)))
