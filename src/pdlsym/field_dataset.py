"""Fields on (r, phi, t) grids as labelled xarray Datasets (dims ``r``, ``phi``, ``t``).

:meth:`pdlsym.model.StressField.to_xarray` and
:meth:`pdlsym.model.DisplacementField.to_xarray` call :func:`field_dataset`.  xarray is an
optional dependency (``pip install 'pdlsym[sweep]'``).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ._extras import load
from .netcdf import global_attributes

#: coordinate -> (units, long_name)
COORDINATES = {
    "r": ("m", "radius (distance from the root axis)"),
    "phi": ("rad", "polar angle from the direction of the root displacement"),
    "t": ("s", "time since the load started"),
}


def grid_axes(
    coords: Mapping[str, ArrayLike], shape: tuple[int, ...]
) -> dict[str, tuple[int | None, np.ndarray]]:
    """Each coordinate's axis of the result (None: constant) and its 1-D values.

    The coordinates are the arrays a field was evaluated at, broadcasting to ``shape``.  Each
    may vary along one axis at most (a grid such as ``r[:, None, None], phi[None, :, None],
    t[None, None, :]``, or scalars), and every axis longer than 1 must belong to one of them.

    Raises
    ------
    ValueError
        The points do not form such a grid (e.g. r and t varying together along one axis).
    """
    out: dict[str, tuple[int | None, np.ndarray]] = {}
    owners: dict[int, str] = {}
    for name, c in coords.items():
        full = np.broadcast_to(np.asarray(c, dtype=float), shape)
        varying = [k for k in range(len(shape)) if shape[k] > 1 and np.ptp(full, axis=k).max() > 0]
        if len(varying) > 1 or (varying and varying[0] in owners):
            raise ValueError(
                f"{name} varies along axes {varying} of the result: to_xarray needs a grid, "
                "r[:, None, None], phi[None, :, None], t[None, None, :] (or scalars)"
            )
        if varying:
            k = varying[0]
            owners[k] = name
            out[name] = (k, np.moveaxis(full, k, 0).reshape(shape[k], -1)[:, 0].copy())
        else:
            out[name] = (None, full.reshape(-1)[:1].copy())
    unowned = [k for k in range(len(shape)) if shape[k] > 1 and k not in owners]
    if unowned:
        raise ValueError(
            f"axes {unowned} of the result belong to none of r, phi, t: to_xarray needs a grid"
        )
    return out


def field_dataset(
    components: Mapping[str, tuple[np.ndarray, str, str]],
    coords: Mapping[str, ArrayLike],
    title: str,
) -> Any:
    """An xarray Dataset of ``components`` on dims (r, phi, t), with units attributes and the
    CF global attributes of :mod:`pdlsym.netcdf`.

    Parameters
    ----------
    components : mapping
        Variable name -> (array of the result's shape, units, long_name).
    coords : mapping
        ``"r"``, ``"phi"``, ``"t"`` -> the arrays the field was evaluated at (broadcasting to
        the result's shape).
    title : str
        The CF ``title``.

    Returns
    -------
    xarray.Dataset
        Dims ``("r", "phi", "t")``, length 1 for a constant coordinate.

    Raises
    ------
    ValueError
        The points do not form a grid (:func:`grid_axes`).
    """
    xr = load("xarray", "sweep", "to_xarray")
    shape = np.broadcast_shapes(*(np.shape(v) for v, _, _ in components.values()))
    axes = grid_axes(coords, shape)
    dims = tuple(COORDINATES)
    # the result's axes in order: the varying coordinates' names (length-1 axes squeezed)
    varying = sorted((k, n) for n, (k, _) in axes.items() if k is not None)
    kept = [k for k, _ in varying]
    data_vars = {}
    for name, (v, units, long_name) in components.items():
        arr = np.broadcast_to(v, shape).reshape([shape[k] for k in kept])
        da = xr.DataArray(arr, dims=[n for _, n in varying])
        da = da.expand_dims([n for n in dims if axes[n][0] is None]).transpose(*dims)
        data_vars[name] = da.assign_attrs(units=units, long_name=long_name)
    coord_vars = {
        n: (n, axes[n][1], {"units": COORDINATES[n][0], "long_name": COORDINATES[n][1]})
        for n in dims
    }
    return xr.Dataset(data_vars, coords=coord_vars, attrs=global_attributes(title))
