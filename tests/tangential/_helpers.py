"""Shorthands of the common tangential signature used by the tests of this folder."""


def run_fastsim(
    grid,
    flexibilities,
    creepage=0.0,
    lateral_creepage=0.0,
    spin=0.0,
    mu=0.3,
    falling=None,
    speed=1.0,
    bound="parabolic",
    ellipse=None,
    engine="numba",
):
    """FASTSIM with Kalker's creepages at rolling speed ``speed`` (the tests' shorthand of the common signature)."""
    from wheelrail.tangential.fastsim import FastsimOptions, fastsim
    from wheelrail.tangential.friction import FrictionLaw
    from wheelrail.tangential.state import RollingState

    state = RollingState.from_kalker_creepage(speed, creepage, lateral_creepage, spin)
    law = FrictionLaw(mu) if falling is None else FrictionLaw(mu, *falling)
    return fastsim(grid, flexibilities, state, law, FastsimOptions(bound=bound, ellipse=ellipse, engine=engine))


def run_ecf(grid, flexibility, law, vehicle_speed, wheel_speed, entry_temperature=25.0, options=None):
    """ECF at the given speeds with wheel/rail flexibility L1 = ``flexibility``."""
    from wheelrail.kalker import Flexibilities
    from wheelrail.tangential.ecf import ecf
    from wheelrail.tangential.state import RollingState

    fl = Flexibilities(flexibility, flexibility, flexibility)
    state = RollingState(vehicle_speed, wheel_speed)
    return ecf(grid, fl, state, law, options, entry_temperature=entry_temperature)
