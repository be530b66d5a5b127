"""Writing NetCDF variables the way both conventions want them: missing values as the fill
value, numeric attributes in the variable's own type."""

from __future__ import annotations

import tempfile
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import netCDF4
import numpy as np

FILL = {"f8": -999.0, "f4": -999.0, "i4": -999, "i1": -127}


def add_variable(
    ds: netCDF4.Dataset,
    name: str,
    dtype: str,
    dims: tuple[str, ...],
    data: Any,
    attrs: Mapping[str, Any],
    fill: bool = True,
) -> netCDF4.Variable:
    """A variable with ``attrs``; NaN or masked entries of ``data`` are the fill value.

    ``valid_min``, ``valid_max`` and ``flag_values`` are cast to ``dtype`` (checkers compare
    their types with the variable's).
    """
    var = ds.createVariable(name, dtype, dims, fill_value=FILL[dtype] if fill else None)
    typed = np.dtype(dtype).type
    for key, value in attrs.items():
        if key in ("valid_min", "valid_max", "flag_values"):
            value = np.asarray(value, dtype=typed) if np.ndim(value) else typed(value)
        var.setncattr(key, value)
    if isinstance(data, np.ma.MaskedArray):  # masked entries: the fill value
        var[...] = data
    elif np.asarray(data).dtype.kind == "f":
        var[...] = np.ma.masked_invalid(np.asarray(data))
    else:
        var[...] = np.asarray(data)
    return var


def to_bytes(write: Callable[[netCDF4.Dataset], None], file_format: str) -> bytes:
    """The file ``write`` fills, as bytes."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "export.nc"
        with netCDF4.Dataset(path, "w", format=file_format) as ds:
            write(ds)
        return path.read_bytes()
