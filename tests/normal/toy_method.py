"""A toy normal-contact method, as a user adds one: the Hertz ellipse with its semi-axes scaled by a factor at the
same load (so its pressure is the Hertz pressure over the factor squared), in one file with its registration
(tests/normal/test_toy_method.py runs it through ContactSetup, a creep curve and the CLI)."""

from dataclasses import replace

from wheelrail.normal.contact import NORMAL_METHODS, NormalContact, NormalProblem, hertz_patch

SCALE = 1.25


def wide_hertz(pb: NormalProblem) -> NormalContact:
    g, hz = pb.geometry, pb.hertz
    wide = replace(hz, a=hz.a * SCALE, b=hz.b * SCALE, p0=hz.p0 / SCALE**2)
    return NormalContact(method="wide-hertz", load=float(pb.load), approach=hz.approach,
                         patches=[hertz_patch(wide, pb.elastic, g.contact_angle, g.rolling_radius)],
                         contact_angle=g.contact_angle, rolling_radius=g.rolling_radius, elastic=pb.elastic,
                         hertz=hz, geometry=g)  # fmt: skip


def register():
    NORMAL_METHODS.register("wide-hertz", wide_hertz, "the Hertz ellipse widened by 1.25 (a test's toy)", ())
