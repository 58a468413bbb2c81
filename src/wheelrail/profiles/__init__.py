"""Wheel and rail profiles: reading files, built-in profiles, and the contact-surface function.

Conventions (those of CONTACT, user guide "Inputs regarding wheel and rail profiles"):

* lengths in files are in mm (SIMPACK files may say otherwise through ``units.len.f``); inside wheelrail
  everything is in metres;
* z points **downwards** (into the rail);
* profiles are **right-side** profiles with y positive towards the **field side**, so a wheel's flange lies at
  negative y; rails are conventionally stored in ascending y and wheels in descending y, but any consistent
  order is accepted and wheelrail stores the points in ascending y;
* SIMPACK's ``mirror.y``/``mirror.z`` flags (and an explicit ``mirror_y`` argument) mirror the data.
"""

from wheelrail.profiles.io import Profile, builtin_profiles, load_profile, read_profile

__all__ = ["Profile", "read_profile", "load_profile", "builtin_profiles"]
