"""Creepages at a wheel's contact from the wheelset's motion (the usual rigid-wheelset kinematics).

Frames (docs/glossary.md, "Combined creepage"):

* track frame: x along the track in the direction of travel, y lateral **positive to the left**, z up; the
  wheelset's yaw ψ and yaw rate ψ̇ are positive anticlockwise seen from above, its lateral velocity ẏ positive to
  the left, its angular speed ω positive when rolling forwards;
* contact frame of one wheel (the frame every tangential model of wheelrail works in, as the normal contact):
  x forward, y in the contact plane **towards the field side** of that wheel, z along the normal into the rail.
  For the right wheel this is the track frame turned by the contact angle; for the left wheel its mirror image,
  so that the two wheels of a centred wheelset see the same creepages.

With side σ = +1 (right) or −1 (left), the contact at lateral distance l from the wheelset centre, rolling radius r
and contact angle δ (positive: the normal tilted towards the track centre), the creepages of the wheel relative to
the rail, referred to the forward speed V, are

  ξ = (V + σ l ψ̇ − ω r)/V,  η = −σ (ẏ − V ψ)/(V cos δ),  φ = −(σ ψ̇ cos δ + ω sin δ)/V         (model Eq. 4.4)

(the forms of e.g. Iwnicki (ed.), *Handbook of Railway Vehicle Dynamics*, 2006, Ch. 4, with the roll rate of the
wheelset neglected). A free-rolling centred wheelset has ξ = 1 − r/r0 (r0 its nominal radius), η = 0 and the
spin −sin δ / r0 of a coned wheel.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from wheelrail import _validate as check
from wheelrail.errors import InputError
from wheelrail.tangential.state import RollingState

__all__ = ["WheelsetMotion", "contact_creepages", "contact_state"]

SIDES = {"right": 1.0, "left": -1.0}


@dataclass(frozen=True)
class WheelsetMotion:
    """The rigid-body motion of a wheelset that sets the creepages at its contacts.

    Parameters
    ----------
    forward_speed : float
        V, speed of the wheelset centre along the track. [m/s]
    yaw : float
        ψ, yaw angle against the track, positive anticlockwise seen from above. [rad]
    lateral_velocity : float
        ẏ, positive to the left. [m/s]
    yaw_rate : float
        ψ̇. [rad/s]
    angular_speed : float, optional
        ω, positive rolling forwards; default V/r0, free rolling at the nominal radius. [rad/s]
    nominal_radius : float
        r0. [m]

    Examples
    --------
    >>> m = WheelsetMotion(30.0, yaw=0.005)
    >>> xi, eta, phi = contact_creepages(m, rolling_radius=0.46, contact_angle=0.05, lateral_position=0.75)
    >>> abs(xi) < 1e-12, round(eta, 6), round(phi, 5)
    (True, 0.005006, -0.10865)
    """

    forward_speed: float
    yaw: float = 0.0
    lateral_velocity: float = 0.0
    yaw_rate: float = 0.0
    angular_speed: float | None = None
    nominal_radius: float = 0.46

    def __post_init__(self):
        check.positive("forward_speed", self.forward_speed, "m/s")
        check.in_range("yaw", self.yaw, -0.2, 0.2, "rad")
        check.real("lateral_velocity", self.lateral_velocity, "m/s")
        check.real("yaw_rate", self.yaw_rate, "rad/s")
        check.in_range("nominal_radius", self.nominal_radius, 0.1, 1.5, "m")
        if self.angular_speed is not None:
            check.positive("angular_speed", self.angular_speed, "rad/s")

    @property
    def omega(self) -> float:
        """ω, the given angular speed or free rolling V/r0. [rad/s]"""
        return self.forward_speed / self.nominal_radius if self.angular_speed is None else self.angular_speed


def contact_creepages(
    motion: WheelsetMotion, rolling_radius: float, contact_angle: float, lateral_position: float, side: str = "right"
) -> tuple[float, float, float]:
    """(ξ, η, φ) at one wheel's contact, in its contact frame (module docstring, model Eq. 4.4).

    Parameters
    ----------
    motion : WheelsetMotion
    rolling_radius : float
        r at the contact. [m]
    contact_angle : float
        δ, positive with the normal tilted towards the track centre. [rad]
    lateral_position : float
        l, distance of the contact from the wheelset centre (about half the gauge). [m]
    side : {"right", "left"}

    Returns
    -------
    (float, float, float)
        ξ [-], η [-], φ [1/m].
    """
    if side not in SIDES:
        raise InputError(f"side {side!r} must be 'right' or 'left'")
    s = SIDES[side]
    r = check.positive("rolling_radius", rolling_radius, "m")
    d = check.in_range("contact_angle", contact_angle, -1.4, 1.4, "rad")
    l_c = check.non_negative("lateral_position", lateral_position, "m")
    V, w = motion.forward_speed, motion.omega
    xi = (V + s * l_c * motion.yaw_rate - w * r) / V
    eta = -s * (motion.lateral_velocity - V * motion.yaw) / (V * math.cos(d))
    phi = -(s * motion.yaw_rate * math.cos(d) + w * math.sin(d)) / V
    return xi, eta, phi


def contact_state(
    motion: WheelsetMotion,
    rolling_radius: float,
    contact_angle: float,
    lateral_position: float,
    side: str = "right",
    extra_creepage: float = 0.0,
) -> RollingState:
    """The :class:`RollingState` of one wheel's contact: the creepages of :func:`contact_creepages` at vehicle
    speed V, with ``extra_creepage`` added to ξ (e.g. a braking creepage on top of the kinematic one).

    Parameters
    ----------
    motion : WheelsetMotion
    rolling_radius : float
        The wheel's rolling radius at the contact. [m]
    contact_angle : float
        γ. [rad]
    lateral_position : float
        The contact's distance from the wheelset's centre. [m]
    side : {"right", "left"}
    extra_creepage : float
        Added to ξ. [-]

    Returns
    -------
    RollingState
    """
    xi, eta, phi = contact_creepages(motion, rolling_radius, contact_angle, lateral_position, side)
    xi = xi + check.real("extra_creepage", extra_creepage, "-")
    if not -1.0 < xi < 1.0:
        raise InputError(f"the longitudinal creepage at the contact, {xi:.4g}, lies outside (-100, 100) %")
    return RollingState.from_creepage(motion.forward_speed, xi, eta, phi)
