"""A netCDF-3 writer on numpy alone, for the commands that write a run and exit (docs: README "Speed").

xarray writes wheelrail's netCDF files through scipy in the classic 64-bit-offset format (CDF-2); importing xarray
(and, with it, dask and distributed) costs a short command more than its computation. This module writes the same
format from plain arrays, following the format's published specification (Unidata, "The NetCDF Classic Format
Specification", NetCDF Users Guide, Appendix "File Format Specification"): header (dimensions, global attributes,
variables with their attributes, types, sizes and offsets), then each variable's data, big-endian, padded to four
bytes. Only fixed-size variables (no record dimension) are written. It encodes what xarray encodes for such files:
strings as characters along a ``string<n>`` dimension with ``_Encoding = "utf-8"``, booleans as bytes with
``dtype = "bool"``, 64-bit integers as 32-bit (refused if they do not fit), floats with ``_FillValue = NaN``.
xarray and scipy read the files back (tests/test_netcdf.py).
"""

from __future__ import annotations

import struct

import numpy as np

__all__ = ["write_netcdf", "Variable"]

_ABSENT = b"\x00" * 8
_DIMENSION, _VARIABLE, _ATTRIBUTE = 0x0A, 0x0B, 0x0C
#: numpy kind/size -> (nc_type, big-endian dtype)
_BYTE, _CHAR, _SHORT, _INT, _FLOAT, _DOUBLE = 1, 2, 3, 4, 5, 6
_DTYPES = {_BYTE: ">i1", _CHAR: "S1", _SHORT: ">i2", _INT: ">i4", _FLOAT: ">f4", _DOUBLE: ">f8"}


def Variable(dims, values, attrs=None):
    """A variable to write: its dimension names, values and attributes."""
    return ((dims,) if isinstance(dims, str) else tuple(dims), values, dict(attrs or {}))


def _pad(b: bytes) -> bytes:
    return b + b"\x00" * (-len(b) % 4)


def _int(n: int) -> bytes:
    return struct.pack(">i", n)


def _name(s: str) -> bytes:
    b = s.encode("utf-8")
    return _int(len(b)) + _pad(b)


def _attr_value(v) -> tuple[int, bytes, int]:
    """(nc_type, padded bytes, number of elements) of an attribute value."""
    if isinstance(v, str):
        b = v.encode("utf-8")
        return _CHAR, _pad(b), len(b)
    a = np.atleast_1d(np.asarray(v))
    if a.dtype.kind == "b":
        a = a.astype(np.int8)
    if a.dtype.kind in "iu":
        if a.size and (a.min() < -(2**31) or a.max() >= 2**31):
            raise ValueError("an integer attribute does not fit a netCDF-3 int")
        return _INT, a.astype(">i4").tobytes(), a.size
    if a.dtype.kind == "f":
        return _DOUBLE, a.astype(">f8").tobytes(), a.size
    raise TypeError(f"netCDF-3 attribute of type {a.dtype} is not supported")


def _attrs(attrs: dict) -> bytes:
    if not attrs:
        return _ABSENT
    out = [_int(_ATTRIBUTE), _int(len(attrs))]
    for k, v in attrs.items():
        t, b, n = _attr_value(v)
        out += [_name(k), _int(t), _int(n), b]
    return b"".join(out)


def _encode(name: str, dims: tuple, values, attrs: dict, dim_sizes: dict):
    """(dims, nc_type, big-endian bytes, attrs) of a variable as xarray would encode it for netCDF-3."""
    a = np.asarray(values)
    attrs = dict(attrs)
    if a.dtype.kind in "UO":  # strings: UTF-8 bytes along a character dimension
        enc = [str(x).encode("utf-8") for x in a.ravel()]
        width = max([len(e) for e in enc] + [1])
        chars = np.array(enc, dtype=f"S{width}").reshape(a.shape)
        dim = f"string{width}"
        dim_sizes.setdefault(dim, width)
        attrs.setdefault("_Encoding", "utf-8")
        return dims + (dim,), _CHAR, chars.tobytes(), attrs
    if a.dtype.kind == "b":
        attrs["dtype"] = "bool"
        return dims, _BYTE, a.astype(">i1").tobytes(), attrs
    if a.dtype.kind in "iu":
        if a.size and (a.min() < -(2**31) or a.max() >= 2**31):
            raise ValueError(f"variable {name}: integers beyond the netCDF-3 int range")
        return dims, _INT, a.astype(">i4").tobytes(), attrs
    if a.dtype.kind == "f":
        attrs = {"_FillValue": np.nan, **attrs}
        if a.dtype.itemsize <= 4:
            return dims, _FLOAT, a.astype(">f4").tobytes(), {**attrs, "_FillValue": np.float32(np.nan)}
        return dims, _DOUBLE, a.astype(">f8").tobytes(), attrs
    raise TypeError(f"variable {name}: netCDF-3 cannot hold {a.dtype}")


def write_netcdf(path, variables: dict, attrs: dict | None = None) -> None:
    """Write ``variables`` (name -> :func:`Variable`; a coordinate is the variable named as its dimension) and the
    global ``attrs`` as a netCDF-3 64-bit-offset file (what xarray's ``to_netcdf(engine="scipy")`` writes)."""
    variables = {k: ((d,) if isinstance(d, str) else tuple(d), v, a) for k, (d, v, a) in variables.items()}
    dim_sizes: dict = {}
    for name, (dims, values, _) in variables.items():
        shape = np.shape(values)
        if len(shape) != len(dims):
            raise ValueError(f"variable {name}: {len(dims)} dimensions named for an array of shape {shape}")
        for d, n in zip(dims, shape):
            if dim_sizes.setdefault(d, n) != n:
                raise ValueError(f"dimension {d}: sizes {dim_sizes[d]} and {n} (variable {name})")
    encoded = {k: _encode(k, *v, dim_sizes) for k, v in variables.items()}
    dim_ids = {d: i for i, d in enumerate(dim_sizes)}
    head = [b"CDF\x02", _int(0)]
    if dim_sizes:
        head += [_int(_DIMENSION), _int(len(dim_sizes))]
        head += [_name(d) + _int(n) for d, n in dim_sizes.items()]
    else:
        head.append(_ABSENT)
    head.append(_attrs(attrs or {}))
    # the variable list holds each variable's offset: its size is known before the offsets are
    entries = []
    for name, (dims, t, data, vattrs) in encoded.items():
        fixed = _name(name) + _int(len(dims)) + b"".join(_int(dim_ids[d]) for d in dims) + _attrs(vattrs) + _int(t)
        entries.append((fixed, data))
    var_head = [_int(_VARIABLE), _int(len(entries))] if entries else [_ABSENT]
    size = sum(len(h) for h in head) + sum(len(h) for h in var_head)
    size += sum(len(fixed) + 4 + 8 for fixed, _ in entries)  # vsize (4 bytes) and begin (8 bytes, CDF-2)
    offset = size
    body = []
    for fixed, data in entries:
        padded = _pad(data)
        vsize = min(len(padded), 2**32 - 4)
        var_head.append(fixed + _int(vsize) + struct.pack(">q", offset))
        body.append(padded)
        offset += len(padded)
    with open(path, "wb") as fh:
        fh.write(b"".join(head))
        fh.write(b"".join(var_head))
        for b in body:
            fh.write(b)
