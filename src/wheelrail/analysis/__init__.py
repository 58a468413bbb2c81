"""Analysis of adhesion curves: local extrema, the characteristic points A–E and stable/unstable phases."""

from wheelrail.analysis.extrema import loading_points, local_extrema
from wheelrail.analysis.points import POINT_NAMES, classify_segments, find_points

__all__ = ["local_extrema", "loading_points", "find_points", "classify_segments", "POINT_NAMES"]
