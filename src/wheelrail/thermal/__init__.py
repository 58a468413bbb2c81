"""Flash temperature of wheel and rail surfaces: heat partition and the 1-D Duhamel kernel."""

from wheelrail.thermal.flash import (
    constant_flux_temperature,
    flash_temperature,
    heat_partition,
    kernel_constant,
    kernel_weights,
)

__all__ = ["heat_partition", "kernel_constant", "kernel_weights", "flash_temperature", "constant_flux_temperature"]
