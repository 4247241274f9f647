"""A run's records as plain arrays, and the NetCDF4 file they make — without xarray.

:class:`RunRecords` holds what a results file holds (variables with their dimensions, data and
attributes; which of them are coordinates; the file attributes) as numpy arrays. The command
line builds, saves and summarises a run from it without importing xarray (and pandas and dask
with it, ~0.5 s); Python users get the ``xarray.Dataset`` from :meth:`RunRecords.to_dataset`.

:func:`netcdf4_bytes` writes the records as a NetCDF4/HDF5 file with h5netcdf, in the layout
``xarray.Dataset.to_netcdf(engine="h5netcdf")`` gives them: an unlimited ``time`` dimension,
every variable along time chunked one channel per chunk and compressed (shuffle + zlib),
float ``_FillValue`` NaN, non-dimension coordinates named in the ``coordinates`` attribute of
the variables they label, strings variable-length. The file is built in memory (HDF5's core
driver) and returned as bytes, to be written with plain file I/O: a write refused by the system
(a full disk) is then an ``OSError``, whereas HDF5 failing inside its own writes can crash the
process (segmentation fault, h5py 3.16).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import NamedTuple

import numpy as np

#: zlib level of the results files (4: about as small as 9, several times faster).
COMPRESSION_LEVEL = 4
#: Records per HDF5 chunk along time when a whole run is written at once.
TIME_CHUNK = 16_384
#: The unlimited dimension.
TIME = "time"


class Variable(NamedTuple):
    """One variable of a results file."""

    dims: tuple[str, ...]
    data: np.ndarray
    attrs: dict


class RunRecords:
    """A run's records laid out as its results file, in plain numpy arrays.

    Parameters
    ----------
    variables : mapping of str to Variable (or a ``(dims, data, attrs)`` tuple)
        Every variable, coordinates included, in file order.
    coords : iterable of str
        The names among ``variables`` that are coordinates.
    attrs : dict
        The file attributes.
    """

    def __init__(self, variables: Mapping[str, tuple], coords, attrs: dict):
        self.variables = {name: Variable(tuple(v[0]), np.asarray(v[1]), dict(v[2]))
                          for name, v in variables.items()}
        self.coords = tuple(c for c in self.variables if c in set(coords))
        self.attrs = dict(attrs)

    def __contains__(self, name: str) -> bool:
        return name in self.variables

    def __getitem__(self, name: str) -> np.ndarray:
        return self.variables[name].data

    @property
    def sizes(self) -> dict[str, int]:
        """Dimension -> length."""
        out = {}
        for v in self.variables.values():
            out.update(zip(v.dims, v.data.shape))
        return out

    def labels(self, dim: str) -> list:
        """The coordinate values along ``dim`` as Python objects (station names, ...)."""
        return self.variables[dim].data.tolist()

    def to_dataset(self):
        """The records as an ``xarray.Dataset`` (the same one reading the file gives)."""
        import xarray as xr

        coords = {n: self.variables[n] for n in self.coords}
        data = {n: v for n, v in self.variables.items() if n not in coords}
        return xr.Dataset({n: tuple(v) for n, v in data.items()},
                          coords={n: tuple(v) for n, v in coords.items()}, attrs=self.attrs)

    @classmethod
    def from_dataset(cls, ds) -> RunRecords:
        """The variables, coordinates and attributes of an ``xarray.Dataset`` (arrays loaded).

        Raises
        ------
        TypeError
            A variable that is neither numeric nor text (e.g. dates), which this layout
            does not describe.
        """
        variables = {}
        for name, var in ds.variables.items():
            data = np.asarray(var.values)
            if data.dtype.kind not in "biufUSO":
                raise TypeError(f"{name}: dtype {data.dtype} is not written by this writer")
            variables[name] = Variable(tuple(var.dims), data, dict(var.attrs))
        return cls(variables, list(ds.coords), dict(ds.attrs))


def _file_dtype(data: np.ndarray, stored: str | None):
    import h5py

    if data.dtype.kind in "USO":
        return h5py.string_dtype()
    if data.dtype.kind == "b":
        return np.dtype("int8")
    return np.dtype(stored) if stored is not None else data.dtype


def _attr(value):
    if isinstance(value, (list, tuple)):
        return np.asarray(value)
    if isinstance(value, (bool, np.bool_)):
        return int(value)
    return value


def netcdf4_bytes(records: RunRecords, time_chunk: int = TIME_CHUNK,
                  dtypes: Mapping[str, str] | None = None) -> bytes:
    """The records as the bytes of a compressed NetCDF4 file (see the module docstring).

    Parameters
    ----------
    records : RunRecords
    time_chunk : int
        Records per HDF5 chunk along time.
    dtypes : mapping, optional
        Storage type of some variables (e.g. ``float32`` displacements); others keep theirs.
    """
    import h5netcdf
    import h5py

    dtypes = dtypes or {}
    sizes = records.sizes
    n_time = sizes.get(TIME, 0)
    non_dim = [c for c in records.coords if records.variables[c].dims != (c,)]
    # an h5py file in memory, never on disk (backing_store=False); h5netcdf adds the netCDF
    # dimension scales and metadata (track_order as h5netcdf sets it for netCDF-C)
    h5 = h5py.File(f"rubsim-records-{id(records)}.nc", "w", driver="core", backing_store=False,
                   track_order=True)
    try:
        with h5netcdf.File(h5, "w") as f:
            f.dimensions = {d: (None if d == TIME else n) for d, n in sizes.items()}
            if n_time:
                f.resize_dimension(TIME, n_time)
            for name, var in records.variables.items():
                dtype = _file_dtype(var.data, dtypes.get(name))
                options = {}
                if TIME in var.dims and var.data.size:
                    options = dict(
                        chunks=tuple(min(time_chunk, s) if d == TIME else 1
                                     for d, s in zip(var.dims, var.data.shape)),
                        compression="gzip", compression_opts=COMPRESSION_LEVEL, shuffle=True,
                    )
                if dtype.kind == "f":
                    options["fillvalue"] = np.array(np.nan, dtype)
                out = f.create_variable(name, var.dims, dtype=dtype, **options)
                data = var.data.astype(object) if dtype.kind == "O" else var.data
                if data.size:
                    out[...] = data
                attrs = dict(var.attrs)
                labelled = [c for c in non_dim if name not in records.coords
                            and set(records.variables[c].dims) <= set(var.dims)]
                if labelled:
                    attrs["coordinates"] = " ".join(labelled)
                for key, value in attrs.items():
                    out.attrs[key] = _attr(value)
            for key, value in records.attrs.items():
                f.attrs[key] = _attr(value)
        h5.flush()
        return h5.id.get_file_image()
    finally:
        h5.close()
