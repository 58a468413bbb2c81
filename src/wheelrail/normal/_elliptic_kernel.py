"""Compiled complete elliptic integrals K(m) and E(m) (numba; built ahead of time with the other kernels).

The rational-logarithmic approximations of the Cephes library (S. L. Moshier, *Methods and Programs for
Mathematical Functions*, 1989, CITATIONS.bib ``Moshier1989``: ``ellpk.c`` and ``ellpe.c``, the
code behind ``scipy.special.ellipk``/``ellipe``; coefficients as published there):
K(m) = P_K(x) − ln(x) Q_K(x) and E(m) = P_E(x) − x ln(x) Q_E(x) with x = 1 − m, relative error ≤ 2.5e-16 on
0 ≤ m < 1 (Cephes' stated accuracy); K(m) = ln 4 − ln(x)/2 below x = 2⁻⁵³, K(1) = ∞, E(1) = 1.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

#: Cephes ellpk.c: the coefficients of P_K and Q_K (highest power first)
PK = np.array([1.37982864606273237150e-4, 2.28025724005875567385e-3, 7.97404013220415179367e-3,
               9.85821379021226008714e-3, 6.87489687449949877925e-3, 6.18901033637687613229e-3,
               8.79078273952743772254e-3, 1.49380448916805252718e-2, 3.08851465246711995998e-2,
               9.65735902811690126535e-2, 1.38629436111989062502e0])  # fmt: skip
QK = np.array([2.94078955048598507511e-5, 9.14184723865917226571e-4, 5.94058303753167793257e-3,
               1.54850516649762399335e-2, 2.39089602715924892727e-2, 3.01204715227604046988e-2,
               3.73774314173823228969e-2, 4.88280347570998239232e-2, 7.03124996963957469739e-2,
               1.24999999999870820058e-1, 4.99999999999999999821e-1])  # fmt: skip
#: Cephes ellpe.c: the coefficients of P_E and Q_E (highest power first)
PE = np.array([1.53552577301013293365e-4, 2.50888492163602060990e-3, 8.68786816565889628429e-3,
               1.07350949056076193403e-2, 7.77395492516787092951e-3, 7.58395289413514708519e-3,
               1.15688436810574127319e-2, 2.18317996015557253103e-2, 5.68051945617860553470e-2,
               4.43147180560990850618e-1, 1.00000000000000000299e0])  # fmt: skip
QE = np.array([3.27954898576485872656e-5, 1.00962792679356715133e-3, 6.50609489976927491433e-3,
               1.68862163993311317300e-2, 2.61769742454493659583e-2, 3.34833904888224918614e-2,
               4.27180926518931511717e-2, 5.85936634471101055642e-2, 9.37499997197644278445e-2,
               2.49999999999888314361e-1])  # fmt: skip
LN4 = 1.3862943611198906188
MACHEP = 1.11022302462515654042e-16


@njit(cache=True, inline="always")
def _horner(c, x):
    acc = c[0]
    for i in range(1, c.shape[0]):
        acc = acc * x + c[i]
    return acc


@njit(cache=True, error_model="numpy")
def complete_elliptic(m, k, e):
    """K(m) and E(m) of a 1-D array of parameters m into ``k`` and ``e`` (NaN outside [0, 1]); returns the
    number of parameters outside [0, 1]."""
    bad = 0
    for i in range(m.shape[0]):
        x = 1.0 - m[i]
        if not (0.0 <= x <= 1.0):
            k[i] = np.nan
            e[i] = np.nan
            bad += 1
        elif x == 0.0:
            k[i] = np.inf
            e[i] = 1.0
        else:
            lx = math.log(x)
            k[i] = _horner(PK, x) - lx * _horner(QK, x) if x > MACHEP else LN4 - 0.5 * lx
            e[i] = _horner(PE, x) - lx * (x * _horner(QE, x))
    return bad
