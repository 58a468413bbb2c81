"""Contact patches described strip by strip, and their discretisation on a grid.

A patch is a set of strips along the rolling direction x. Strip j at lateral position y_j spans
x_c − x_l ≤ x ≤ x_c + x_l and carries the semi-elliptic pressure p = p_j √(1 − ((x − x_c)/x_l)²). This describes
Hertz (x_l = a √(1 − y²/b²), p_j = p0 x_l/a) and Kik–Piotrowski patches (reference paper Eq. 3) alike.
The leading edge is at x_c + x_l (rolling in −x, bristles enter at the front).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from wheelrail import _validate as check
from wheelrail.kalker import Flexibilities, KalkerCoefficients, flexibilities, kalker_coefficients

__all__ = ["Patch", "ContactGrid"]


@dataclass(frozen=True, eq=False)
class ContactGrid:
    """A strip-adapted grid on one patch: each strip has ``nx`` cells of equal length.

    Attributes
    ----------
    y : ndarray, shape (ny,)
        Strip centres (lateral, contact plane, relative to the patch origin). [m]
    dy : float
        Strip width. [m]
    x : ndarray, shape (ny, nx)
        Cell centres in the rolling direction. [m]
    dx : ndarray, shape (ny,)
        Cell length of each strip. [m]
    x_lead : ndarray, shape (ny,)
        Leading edge of each strip. [m]
    half_length : ndarray, shape (ny,)
        Strip half-length x_l. [m]
    pressure : ndarray, shape (ny, nx)
        Cell-averaged normal pressure. [Pa]
    """

    y: np.ndarray
    dy: float
    x: np.ndarray
    dx: np.ndarray
    x_lead: np.ndarray
    half_length: np.ndarray
    pressure: np.ndarray
    patch: object = field(default=None, repr=False)

    @cached_property
    def area(self) -> np.ndarray:
        """Cell areas, shape (ny, nx). [m²]"""
        return np.broadcast_to((self.dx * self.dy)[:, None], self.x.shape)

    @cached_property
    def load(self) -> float:
        """Σ p ΔA. [N]"""
        return float(np.sum(self.pressure * self.area))

    @property
    def shape(self):
        return self.x.shape

    @cached_property
    def distance_from_leading_edge(self) -> np.ndarray:
        """x_lead − x at cell centres, shape (ny, nx). [m]"""
        return self.x_lead[:, None] - self.x

    @cached_property
    def max_distance(self) -> float:
        """The longest distance of a cell centre from its strip's leading edge (a bristle's longest stay times the
        rolling speed). [m]"""
        return float(np.max(self.distance_from_leading_edge))

    @cached_property
    def dx_contiguous(self) -> np.ndarray:
        """``dx`` as a contiguous float array (kernel layout). [m]"""
        return np.ascontiguousarray(self.dx, float)

    @cached_property
    def distance_from_leading_edge_kernel(self) -> np.ndarray:
        """:attr:`distance_from_leading_edge` with the cells of each strip ordered from the leading edge (kernel
        layout). [m]"""
        return np.ascontiguousarray(self.distance_from_leading_edge[:, ::-1])

    @cached_property
    def loaded(self) -> np.ndarray:
        """Cells with a positive pressure, shape (ny, nx). [-]"""
        return self.pressure > 0

    @cached_property
    def loaded_area(self) -> float:
        """Σ ΔA over the loaded cells. [m²]"""
        return float(np.sum(self.area * self.loaded))

    @cached_property
    def pressure_from_leading_edge(self) -> np.ndarray:
        """The pressure with the cells of each strip ordered from the leading edge (kernel layout). [Pa]"""
        return np.ascontiguousarray(self.pressure[:, ::-1])


def _semi_ellipse_primitive(x, xl):
    """∫ √(xl² − t²) dt from 0 to x (|x| ≤ xl)."""
    xr = np.clip(x, -xl, xl)
    with np.errstate(invalid="ignore", divide="ignore"):
        r = 0.5 * (
            xr * np.sqrt(np.maximum(xl**2 - xr**2, 0.0))
            + xl**2 * np.arcsin(np.where(xl > 0, xr / np.where(xl > 0, xl, 1), 0))
        )
    return r


@dataclass(frozen=True)
class Patch:
    """One contact patch (all SI).

    Attributes
    ----------
    y : ndarray
        Fine lateral sampling of the strips, relative to the geometric contact point of the whole contact
        (s in :class:`wheelrail.geometry.ContactGeometry`). [m]
    half_length : ndarray
        Strip half-lengths x_l(y) ≥ 0. [m]
    x_centre : ndarray
        Strip centres x_c(y). [m]
    p_strip : ndarray
        Peak pressure of each strip. [Pa]
    origin : float
        Lateral position of the patch's own point of first contact (kernel origin). [m]
    approach : float
        Approach δ of the patch. [m]
    method : str
    contact_angle, rolling_radius : float
        Of the contact this patch belongs to. [rad], [m]
    """

    y: np.ndarray
    half_length: np.ndarray
    x_centre: np.ndarray
    p_strip: np.ndarray
    origin: float
    approach: float
    method: str
    contact_angle: float = 0.0
    rolling_radius: float = math.inf
    poisson_ratio: float = 0.28
    shear_modulus: float = 82.03e9
    ellipse: tuple | None = None  # exact (a, b) when the patch is a Hertz ellipse
    extra: dict = field(default_factory=dict, compare=False)

    # ---- integral quantities (from the fine sampling) ---------------------------------------------------
    @property
    def _dyf(self) -> float:
        return float(self.y[1] - self.y[0]) if len(self.y) > 1 else 0.0

    @property
    def load(self) -> float:
        """Normal force ∫ (π/2) p_j x_l dy. [N]"""
        if self.ellipse is not None:
            a, b = self.ellipse
            return float(2 * math.pi / 3 * a * b * self.p_max)
        return float(0.5 * math.pi * np.sum(self.p_strip * self.half_length) * self._dyf)

    @property
    def area(self) -> float:
        """Contact area A_c = ∫ 2 x_l dy. [m²]"""
        if self.ellipse is not None:
            return math.pi * self.ellipse[0] * self.ellipse[1]
        return float(2 * np.sum(self.half_length) * self._dyf)

    @property
    def p_max(self) -> float:
        """Maximum pressure. [Pa]"""
        return float(np.max(self.p_strip))

    @property
    def y_limits(self) -> tuple[float, float]:
        """Lateral extent (y_l, y_r) of the patch. [m]"""
        if self.ellipse is not None:
            return (self.origin - self.ellipse[1], self.origin + self.ellipse[1])
        inside = np.flatnonzero(self.half_length > 0)
        h = self._dyf
        return (float(self.y[inside[0]] - 0.5 * h), float(self.y[inside[-1]] + 0.5 * h))

    @property
    def length(self) -> float:
        """Patch length L = max (2 x_l) in the rolling direction. [m]"""
        if self.ellipse is not None:
            return 2 * self.ellipse[0]
        return float(np.max(self.x_centre + self.half_length) - np.min(self.x_centre - self.half_length))

    @property
    def width(self) -> float:
        """Patch width W = y_r − y_l (bounding box). [m]"""
        lo, hi = self.y_limits
        return hi - lo

    @property
    def equivalent_ellipse(self) -> tuple[float, float]:
        """KP equivalent ellipse (a_e, b_e): same area and a_e/b_e = L/W (reference paper Eq. 20). [m]

        a_e = √(A_c/π)·√(L/W), b_e = √(A_c/π)·√(W/L) (CONTACT ``equiv_ellipse``). For a Hertz patch this is
        the Hertz ellipse.
        """
        if self.ellipse is not None:
            return self.ellipse
        c = math.sqrt(self.area / math.pi)
        r = math.sqrt(self.length / self.width)
        return c * r, c / r

    @cached_property
    def kalker(self) -> KalkerCoefficients:
        """Kalker coefficients of the equivalent ellipse (computed once per patch: the patch is immutable)."""
        a, b = self.equivalent_ellipse
        return kalker_coefficients(a, b, self.poisson_ratio)

    @cached_property
    def flexibilities(self) -> Flexibilities:
        """FASTSIM flexibilities L1, L2, L3 of the equivalent ellipse (reference paper Eq. 21), computed once per
        patch. [m/Pa]"""
        a, b = self.equivalent_ellipse
        return flexibilities(a, b, self.shear_modulus, self.poisson_ratio)

    # ---- discretisation ---------------------------------------------------------------------------------
    def grid(self, nx: int = 100, ny: int = 25) -> ContactGrid:
        """Discretise the patch: ``ny`` strips of equal width, ``nx`` cells of equal length per strip.

        Parameters
        ----------
        nx : int
            Cells per strip in the rolling direction (2–5000, as :class:`~wheelrail.simulation.ModelSetup`). [-]
        ny : int
            Number of strips (1–2000). [-]

        Returns
        -------
        ContactGrid
            Pressure is the exact cell average of the semi-elliptic strip pressure along x, sampled at the strip
            centre laterally.
        """
        nx, ny = check.whole("nx", nx, 2, 5000), check.whole("ny", ny, 1, 2000)
        lo, hi = self.y_limits
        dy = (hi - lo) / ny
        yc = lo + dy * (np.arange(ny) + 0.5)
        if self.ellipse is not None:
            a, b = self.ellipse
            eta = (yc - self.origin) / b
            xl = a * np.sqrt(np.clip(1 - eta**2, 0, None))
            xc = np.zeros(ny)
            amp = self.p_max * xl / a
        else:
            xl = np.interp(yc, self.y, self.half_length)
            xc = np.interp(yc, self.y, self.x_centre)
            amp = np.interp(yc, self.y, self.p_strip)
        dx = 2 * xl / nx
        k = np.arange(nx + 1)
        edges = (xc - xl)[:, None] + dx[:, None] * k[None, :]
        prim = _semi_ellipse_primitive(edges - xc[:, None], xl[:, None])
        with np.errstate(invalid="ignore", divide="ignore"):
            mean = np.where(
                xl[:, None] > 0, np.diff(prim, axis=1) / (dx[:, None] * np.where(xl > 0, xl, 1)[:, None]), 0.0
            )
        pressure = amp[:, None] * mean
        x = 0.5 * (edges[:, 1:] + edges[:, :-1])
        return ContactGrid(y=yc, dy=dy, x=x, dx=dx, x_lead=xc + xl, half_length=xl, pressure=pressure, patch=self)
