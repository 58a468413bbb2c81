"""Flash temperature of wheel and rail surfaces (heat partition, the 1-D Duhamel kernel, the entry temperature)
and the wheel's slow tread temperature."""

from wheelrail.thermal.flash import (
    HEAT_PARTITIONS,
    constant_flux_temperature,
    entry_temperature,
    flash_temperature,
    heat_partition,
    kernel_constant,
    kernel_weights,
)
from wheelrail.thermal.wheel_memory import WheelThermalMemory

__all__ = [
    "HEAT_PARTITIONS",
    "heat_partition",
    "entry_temperature",
    "kernel_constant",
    "kernel_weights",
    "flash_temperature",
    "constant_flux_temperature",
    "WheelThermalMemory",
]
