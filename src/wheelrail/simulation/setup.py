"""The contact set-up and the model set-up: how a run is modelled, apart from what is done to the wheelset.

:class:`ContactSetup` holds the profiles, the track geometry, the lateral shift, the wheel load and the
normal-contact method and solves the normal contact. :class:`ModelSetup` holds the tangential model, its
parameter set, option overrides, the grid and the wheel's thermal memory and resolves them into a ready
:class:`wheelrail.tangential.Model`. Their defaults are the reference paper's case.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from wheelrail import _validate as check
from wheelrail.constants import PAPER_WHEEL_LOAD
from wheelrail.errors import InputError
from wheelrail.geometry import TrackGeometry
from wheelrail.normal import NORMAL_METHODS, NormalContact, ellipse_contact, solve_contact
from wheelrail.normal.kik_piotrowski import EPSILON_KP
from wheelrail.profiles.io import BUILTIN_PROFILES
from wheelrail.tangential.models import TANGENTIAL_MODELS, Model, resolve

__all__ = ["ContactSetup", "ModelSetup"]


@dataclass(frozen=True)
class ContactSetup:
    """Where and how the wheel touches the rail.

    Parameters
    ----------
    wheel_load : float
        The wheel's load on the rail (14 t axle: 68.67 kN): vertical by default, normal to the contact plane with
        ``load_direction="normal"`` (the solved contact's ``load`` is then the normal force, its
        ``vertical_load`` the vertical one). [N]
    wheel, rail : str, Path or Profile
        Built-in profile names or files.
    dy : float
        Lateral wheelset shift. [m]
    roll : float
        Wheel roll relative to the rail. [rad]
    method : {"kp", "kpec", "hertz"}
        Normal-contact method (:data:`wheelrail.normal.NORMAL_METHODS`).
    track : TrackGeometry
        Gauge, cant, flange-back distance, nominal radius.
    epsilon : float
        KP virtual-penetration factor. [-]
    smooth : float, optional
        λ of a smoothing spline along the profiles' arc length (default: the interpolating spline). [m³]
    interpolation : {"spline", "linear"}
        How the profiles join their points: a cubic spline along the arc length (default, CONTACT's approach) or
        straight lines (whose kinks keep the exact p_max from converging;
        :func:`wheelrail.geometry.place_wheel_on_rail`).
    semi_axes : (float, float), optional
        An explicit Hertz ellipse (a, b) instead of profiles. [m]
    load_direction : {"vertical", "normal"}
        ``wheel_load`` is the vertical wheel load (default; the normal force is then about N / cos γ) or the force
        normal to the contact plane.
    roll_axis : {"wheelset", "datum"}
        Roll about the wheelset centre (default, CONTACT's) or about the tread datum.
    yaw : float
        Wheelset yaw angle: in the exact method's gap (the profile section shifted laterally along the rolling
        direction); Hertz, KP and KPEC neglect it and say so (``NormalContact.warnings``); the creepages of a yawed
        wheelset use it in every case. [rad]
    element_size : float
        Elements of the exact normal contact. [m]
    patch_separation : float
        CONTACT's D_SEP for the exact method: regions of interpenetration closer than this form one patch in one
        plane (:func:`wheelrail.normal.contact.solve_normal`). [m]
    patch_combination : float, optional
        CONTACT's D_COMB for the exact method: regions closer than this are combined fully, between it and D_SEP
        they are sub-patches of one patch with reduced mutual influence (default the smaller of 4 mm and D_SEP). [m]
    """

    wheel_load: float = PAPER_WHEEL_LOAD
    wheel: Any = "S1002"
    rail: Any = "UIC60"
    dy: float = 0.0
    roll: float = 0.0
    method: str = "kp"
    track: TrackGeometry = field(default_factory=TrackGeometry)
    epsilon: float = EPSILON_KP
    smooth: float | None = None
    interpolation: str = "spline"
    semi_axes: tuple[float, float] | None = None
    load_direction: str = "vertical"
    roll_axis: str = "wheelset"
    yaw: float = 0.0
    element_size: float = 2e-4
    patch_separation: float = 8e-3
    patch_combination: float | None = None

    def __post_init__(self):
        object.__setattr__(self, "wheel_load", check.positive("wheel load", self.wheel_load, "N"))
        object.__setattr__(self, "dy", check.real("dy", self.dy, "m"))
        object.__setattr__(self, "roll", check.real("roll", self.roll, "rad"))
        object.__setattr__(self, "method", NORMAL_METHODS[self.method].name)
        if not isinstance(self.track, TrackGeometry):
            raise InputError("track must be a TrackGeometry")
        check.in_range("epsilon", self.epsilon, 0.0, 1.0, "-", low_open=True)
        object.__setattr__(
            self, "load_direction", check.choice("load direction", self.load_direction, ("vertical", "normal"))
        )
        object.__setattr__(self, "roll_axis", check.choice("roll axis", self.roll_axis, ("wheelset", "datum")))
        check.choice("interpolation", self.interpolation, ("spline", "linear"))
        if self.smooth and self.interpolation != "spline":
            raise InputError("smooth is the smoothing of the profile spline: it needs interpolation='spline'")
        object.__setattr__(self, "yaw", check.in_range("yaw", self.yaw, -0.1, 0.1, "rad"))
        check.in_range("element_size", self.element_size, 1e-5, 2e-3, "m")
        check.in_range("patch_separation", self.patch_separation, 0.0, 0.1, "m", low_open=True)
        if self.patch_combination is not None:
            check.in_range("patch_combination", self.patch_combination, 0.0, self.patch_separation, "m")
        if self.smooth is not None:
            # beyond about 1e-5 m^3 the spline flattens the profiles out of shape (a tread with no crown, or no
            # contact at all), and huge values overflow the spline's solve
            check.in_range("smooth", self.smooth, 0.0, SMOOTH_LIMIT, "m^3")
        if self.semi_axes is not None:
            a, b = self.semi_axes
            # a wheel-rail contact ellipse is tenths of a millimetre to centimetres across (SEMI_AXIS_RANGE)
            lo, hi = SEMI_AXIS_RANGE
            object.__setattr__(
                self,
                "semi_axes",
                (check.in_range("semi-axis a", a, lo, hi, "m"), check.in_range("semi-axis b", b, lo, hi, "m")),
            )

    def solve(self) -> NormalContact:
        """The normal contact of this set-up. On built-in profiles the solution is kept for the next run of an equal
        set-up (:data:`CONTACT_CACHE_SIZE` of them, most recent first; a few hundred kB each): a sweep's cases often
        share their contact, and the set-up, the built-in profiles and the solution are all immutable. Profiles
        from files are read and solved each time (their content may change between runs), and so is the exact
        method (its solution holds its influence-coefficient grids, tens of times larger)."""
        if self.semi_axes is not None:
            return ellipse_contact(*self.semi_axes, self.wheel_load)
        if self.method != "exact" and _builtin(self.wheel) and _builtin(self.rail):
            nc = _solve_cached(self)
        else:
            nc = self._solve()
        return nc

    def _solve(self) -> NormalContact:
        return solve_contact(
            self.wheel_load,
            self.wheel,
            self.rail,
            dy=self.dy,
            method=self.method,
            roll=self.roll,
            track=self.track,
            epsilon=self.epsilon,
            smooth=self.smooth,
            interpolation=self.interpolation,
            load_direction=self.load_direction,
            roll_axis=self.roll_axis,
            yaw=self.yaw,
            **(
                {
                    "element_size": self.element_size,
                    "patch_separation": self.patch_separation,
                    "patch_combination": self.patch_combination,
                }
                if self.method == "exact"
                else {}
            ),  # fmt: skip
        )

    def describe(self) -> dict:
        """JSON-ready description (SI)."""
        out = {
            "wheel_load_N": self.wheel_load,
            "load_direction": self.load_direction,
            "method": self.method,
        }
        if self.semi_axes is not None:
            out["semi_axes_m"] = list(self.semi_axes)
            return out
        out.update(
            wheel=_name(self.wheel),
            rail=_name(self.rail),
            dy_m=self.dy,
            roll_rad=self.roll,
            epsilon=self.epsilon,
            smooth_m3=self.smooth,
            interpolation=self.interpolation,
            load_direction=self.load_direction,
            roll_axis=self.roll_axis,
            yaw_rad=self.yaw,
            track={k: getattr(self.track, k) for k in self.track.__dataclass_fields__},
        )
        if self.method == "exact":
            out.update(
                element_size_m=self.element_size,
                patch_separation_m=self.patch_separation,
                patch_combination_m=self.patch_combination,
            )
        return out

    def identity(self) -> dict:
        """:meth:`describe` with the content of each profile (SHA-256 of a file's bytes or of a profile's points;
        a built-in profile by its name): what a cached result of this contact depends on."""
        out = self.describe()
        if self.semi_axes is None:
            out["wheel_content"] = _content(self.wheel)
            out["rail_content"] = _content(self.rail)
        return out


#: the semi-axes a given Hertz ellipse may have: 0.1 mm to 100 mm [m] (a wheel-rail patch is millimetres across;
#: metres given where millimetres are meant fall below, millimetres given as micrometres above)
SEMI_AXIS_RANGE = (1e-4, 0.1)

#: the largest smoothing lambda of the profile spline [m^3]
SMOOTH_LIMIT = 1e-5

#: normal contacts kept by :meth:`ContactSetup.solve` (set-ups on built-in profiles)
CONTACT_CACHE_SIZE = 32
_BUILTIN_NAMES = frozenset(k.lower() for k in BUILTIN_PROFILES)


def _builtin(spec) -> bool:
    """A built-in profile's name (as :func:`wheelrail.profiles.load_profile` reads it: names before files)."""
    return isinstance(spec, str) and spec.lower() in _BUILTIN_NAMES


@functools.lru_cache(maxsize=CONTACT_CACHE_SIZE)
def _solve_cached(setup: ContactSetup) -> NormalContact:
    return setup._solve()


def _content(profile) -> str:
    """What identifies a profile's shape: a built-in's name, a file's SHA-256, a profile object's points'."""
    import hashlib

    if _builtin(profile):
        return str(profile).lower()
    if isinstance(profile, (str, Path)):
        from wheelrail._io import file_sha256

        try:
            return file_sha256(profile)
        except (OSError, InputError):
            return f"unreadable {profile}"
    y, z = (np.ascontiguousarray(getattr(profile, k), dtype=float) for k in ("y", "z"))
    return hashlib.sha256(y.tobytes() + z.tobytes() + str(getattr(profile, "kind", "")).encode()).hexdigest()


def _name(profile) -> str:
    if isinstance(profile, (str, Path)):
        return str(profile)
    return str(getattr(profile, "name", profile))


@dataclass(frozen=True)
class ModelSetup:
    """How the tangential contact is modelled.

    Parameters
    ----------
    model : {"ecf", "fastsim", "polach"}
        A name of :data:`wheelrail.tangential.TANGENTIAL_MODELS`.
    params : str, ParameterSet, dict or parameter object, optional
        Parameter set or values (default: the model's default set, ECF ``wet``).
    options : dict or options object, optional
        Overrides of the options stored with the parameter set (dict), or complete options.
    nx, ny : int
        Grid: cells per strip and strips. [-]
    thermal_memory : bool
        The wheel's slow tread temperature (docs/model.md §6.5); the rail is always fresh.
    """

    model: str = "ecf"
    params: Any = None
    options: Any = None
    nx: int = 100
    ny: int = 25
    thermal_memory: bool = False

    def __post_init__(self):
        object.__setattr__(self, "model", TANGENTIAL_MODELS[self.model].name)
        object.__setattr__(self, "nx", check.whole("nx", self.nx, 2, 5000))
        object.__setattr__(self, "ny", check.whole("ny", self.ny, 1, 2000))
        if not isinstance(self.thermal_memory, bool):
            raise InputError(f"thermal_memory={self.thermal_memory!r} must be true or false")

    def resolve(self) -> Model:
        """The ready model (parameters loaded, options merged once)."""
        return resolve(self.model, self.params, self.options)

    def with_overrides(self, **options) -> ModelSetup:
        """A copy whose option overrides are updated (the one merge rule).

        Parameters
        ----------
        **options
            Option name -> value, over those already given.

        Returns
        -------
        ModelSetup
        """
        if self.options is not None and not isinstance(self.options, dict):
            raise InputError("with_overrides needs the options as a dict of overrides")
        return replace(self, options={**(self.options or {}), **options})

    def describe(self) -> dict:
        """JSON-ready description."""
        p = self.params
        return {
            "model": self.model,
            "params": p if p is None or isinstance(p, (str, dict)) else getattr(p, "name", type(p).__name__),
            "options": self.options if isinstance(self.options, dict) or self.options is None else "custom",
            "grid": [self.nx, self.ny],
            "thermal_memory": self.thermal_memory,
        }
