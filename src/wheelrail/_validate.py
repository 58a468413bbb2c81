"""One set of input checks for every public door of the package.

Each public function checks its inputs once, with these helpers, and inner functions and kernels trust them. They
accept any real scalar (``int``, ``float``, numpy integer and floating scalars, 0-d arrays) and refuse ``bool``,
``None``, strings, complex numbers and arrays with a message that names the quantity and its unit.
"""

from __future__ import annotations

import math
import numbers

import numpy as np

from wheelrail.errors import InputError

__all__ = ["real", "positive", "non_negative", "in_range", "whole", "choice", "temperature", "fraction"]


def _unit(unit: str) -> str:
    return f" [{unit}]" if unit else ""


def is_real(value) -> bool:
    """``value`` is a real scalar (Python or numpy int/float, a 0-d array), not a bool."""
    if isinstance(value, np.ndarray) and value.ndim == 0:
        value = value[()]
    return isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))


def real(name: str, value, unit: str = "", *, finite: bool = True) -> float:
    """``value`` as a float; refuses non-real and (by default) non-finite values."""
    if type(value) is float and (not finite or math.isfinite(value)):  # the common case, checked first
        return value
    if isinstance(value, np.ndarray) and value.ndim == 0:
        value = value[()]
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise InputError(f"{name}={value!r} must be a real number{_unit(unit)}")
    v = float(value)
    if finite and not math.isfinite(v):
        raise InputError(f"{name}={value!r} must be finite{_unit(unit)}")
    return v


def positive(name: str, value, unit: str = "") -> float:
    """A finite value > 0."""
    v = real(name, value, unit)
    if not v > 0:
        raise InputError(f"{name}={value!r} must be positive{_unit(unit)}")
    return v


def non_negative(name: str, value, unit: str = "") -> float:
    """A finite value ≥ 0."""
    v = real(name, value, unit)
    if not v >= 0:
        raise InputError(f"{name}={value!r} must not be negative{_unit(unit)}")
    return v


def in_range(
    name: str, value, low: float, high: float, unit: str = "", *, low_open: bool = False, high_open: bool = False
) -> float:
    """A finite value in [low, high] (or open at either end)."""
    v = real(name, value, unit)
    ok_lo = v > low if low_open else v >= low
    ok_hi = v < high if high_open else v <= high
    if not (ok_lo and ok_hi):
        lb, rb = "(" if low_open else "[", ")" if high_open else "]"
        raise InputError(f"{name}={v:.12g} must lie in {lb}{low:g}, {high:g}{rb}{_unit(unit)}")
    return v


def fraction(name: str, value, *, low_open: bool = True, high_open: bool = True) -> float:
    """A creepage-like fraction in (0, 1) (open by default), reported in %."""
    v = real(name, value, "-")
    ok = (v > 0 if low_open else v >= 0) and (v < 1 if high_open else v <= 1)
    if not ok:
        lb, rb = "(" if low_open else "[", ")" if high_open else "]"
        raise InputError(f"{name}={value!r} must lie in {lb}0, 100{rb} % (as a fraction: {lb}0, 1{rb})")
    return v


def whole(name: str, value, low: int = 0, high: int | None = None) -> int:
    """A whole number in [low, high]."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise InputError(f"{name}={value!r} must be a whole number")
    v = int(value)
    if v < low or (high is not None and v > high):
        rng = f"≥ {low}" if high is None else f"in [{low}, {high}]"
        raise InputError(f"{name}={v} must be {rng}")
    return v


def temperature(name: str, value) -> float:
    """A finite temperature above absolute zero. [°C]"""
    v = real(name, value, "°C")
    if v < -273.15:
        raise InputError(f"{name}={value!r} °C is below absolute zero")
    return v


def choice(name: str, value, valid) -> str:
    """A name out of ``valid`` (case-insensitive); the error lists the valid names."""
    valid = list(valid)
    key = str(value).lower() if isinstance(value, str) else None
    if key not in valid:
        raise InputError(f"unknown {name} {value!r}; valid: {', '.join(valid)}")
    return key
