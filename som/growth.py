"""Developmental growth: a trained small pair becomes a larger one (the paper's Section 6).

Growing a ``rows x cols`` map to ``new_rows x new_cols`` places the new units
evenly over the same sheet: new unit ``(r', c')`` sits at old grid coordinates
``(r' (rows - 1) / (new_rows - 1), c' (cols - 1) / (new_cols - 1))`` and gets
the bilinear interpolation of the four surrounding old units' weights. The
four corners therefore keep their weights exactly, every old unit whose
position falls on a new grid point too (e.g. 5x5 -> 9x9 or 13x13), and the
map's topological order carries over. The interpolation uses grid indices,
so a hexagonal map is interpolated on its index lattice.

The Hebbian links carry over the same way on both sides:
``L' = B_in L B_out^T`` with ``B`` the two interpolation matrices, so a link
between two corner units keeps its strength and each new unit inherits the
links of the old units around it, in proportion to their interpolation
weights.

The grown pair then keeps training (``partial_fit``) with fresh schedules of
``n_iterations`` iterations.
"""

from __future__ import annotations

import numpy as np

from som._validation import check_float, check_int
from som.errors import SomParameterError
from som.hebbian import HebbianAssociation
from som.map import SelfOrganizingMap


def _axis_weights(n_old: int, n_new: int) -> np.ndarray:
    """Linear interpolation matrix along one grid axis, shape (n_new, n_old)."""
    B = np.zeros((n_new, n_old))
    if n_old == 1:
        B[:, 0] = 1.0
        return B
    pos = np.zeros(n_new) if n_new == 1 else np.arange(n_new) * (n_old - 1) / (n_new - 1)
    lo = np.minimum(np.floor(pos + 1e-12).astype(int), n_old - 2)
    frac = pos - lo
    frac[np.abs(frac) < 1e-12] = 0.0
    frac[np.abs(frac - 1.0) < 1e-12] = 1.0
    rows = np.arange(n_new)
    B[rows, lo] = 1.0 - frac
    B[rows, lo + 1] += frac
    return B


def interpolation_matrix(rows: int, cols: int, new_rows: int, new_cols: int) -> np.ndarray:
    """Bilinear interpolation from a ``rows x cols`` grid to a ``new_rows x new_cols`` one.

    Parameters
    ----------
    rows, cols : int
        The old grid (units numbered row-major, as in :class:`som.SelfOrganizingMap`).
    new_rows, new_cols : int
        The new grid, at least as large on each axis.

    Returns
    -------
    ndarray, shape (new_rows * new_cols, rows * cols)
        Non-negative, rows sum to 1; ``B @ W`` interpolates weights ``W``.

    Raises
    ------
    SomParameterError
        If a size is not a positive integer or the new grid is smaller.
    """
    for name, v in (("rows", rows), ("cols", cols), ("new_rows", new_rows),
                    ("new_cols", new_cols)):
        check_int(v, name)
    if new_rows < rows or new_cols < cols:
        raise SomParameterError(
            f"cannot grow a {rows}x{cols} map to {new_rows}x{new_cols}; growth needs "
            "new_rows >= rows and new_cols >= cols"
        )
    return np.kron(_axis_weights(rows, new_rows), _axis_weights(cols, new_cols))


def grow_map(
    som_map: SelfOrganizingMap, new_rows: int, new_cols: int, *, n_iterations: int | None = None
) -> SelfOrganizingMap:
    """A fitted larger map whose weights interpolate ``som_map``'s on the grid.

    Parameters
    ----------
    som_map : SelfOrganizingMap
        Fitted.
    new_rows, new_cols : int
    n_iterations : int, optional
        Length of the grown map's schedule for further training (default:
        ``som_map.n_iterations``). Its other parameters are copied.

    Returns
    -------
    SelfOrganizingMap
        Fitted (``n_iter_ = 0``: the schedule starts afresh).
    """
    som_map.check_fitted()
    params = som_map.get_params(deep=False)
    params.update(rows=new_rows, cols=new_cols)
    if n_iterations is not None:
        params["n_iterations"] = n_iterations
    grown = SelfOrganizingMap(**params)
    B = interpolation_matrix(som_map.rows, som_map.cols, new_rows, new_cols)
    return grown.set_fitted_state(B @ som_map.weights_, n_iter=0)


def grow_association(
    model: HebbianAssociation,
    new_rows: int,
    new_cols: int,
    *,
    n_iterations: int | None = None,
    link_scale: float | None = None,
) -> HebbianAssociation:
    """Grow both maps of a fitted pair and carry the Hebbian links over.

    Parameters
    ----------
    model : HebbianAssociation
        Fitted; left unchanged.
    new_rows, new_cols : int
        Size of both grown maps.
    n_iterations : int, optional
        Schedule length of the grown maps for further training.
    link_scale : float > 0, optional
        Factor on the carried-over links. None (default) conserves their total
        mass (about ``(n_in n_out) / (n_in' n_out')``: interpolation copies each
        old link to about that many more unit pairs). 1.0 keeps the strengths, so
        the old evidence outweighs what the grown maps learn for a long time
        (measured in docs/beyond.md).

    Returns
    -------
    HebbianAssociation
        Fitted, same parameters and scalers; continue training it with
        ``partial_fit``. A Gaussian activation whose width was derived from
        the data is narrowed by ``sqrt(n_old / n_new)``, as a fit at the new
        size would have derived it.
    """
    model.check_fitted()
    a, b = model.input_map, model.output_map
    new_in = grow_map(a, new_rows, new_cols, n_iterations=n_iterations)
    new_out = grow_map(b, new_rows, new_cols, n_iterations=n_iterations)
    if link_scale is not None:
        link_scale = check_float(link_scale, "link_scale", 0.0, np.inf, high_open=True)
    params = model.get_params(deep=False)
    params.update(input_map=new_in, output_map=new_out)
    widths = model.activation_widths_.copy()
    if model.activation == "gaussian" and model.activation_width is None:
        widths *= np.sqrt(np.array([a.n_units / new_in.n_units, b.n_units / new_out.n_units]))
    B_in = interpolation_matrix(a.rows, a.cols, new_rows, new_cols)
    B_out = interpolation_matrix(b.rows, b.cols, new_rows, new_cols)
    links = B_in @ model.raw_links_ @ B_out.T
    if link_scale is None:
        total = links.sum()
        link_scale = model.raw_links_.sum() / total if total > 0 else 1.0
    return HebbianAssociation(**params).set_fitted_state(
        raw_links=link_scale * links, activation_widths=widths, x_scaler=model.x_scaler_,
        y_scaler=model.y_scaler_, n_iter=0)


def corner_units(rows: int, cols: int) -> np.ndarray:
    """Indices of the four corner units of a ``rows x cols`` grid (row-major), shape (4,)."""
    return np.array([0, cols - 1, (rows - 1) * cols, rows * cols - 1])


__all__ = ["corner_units", "grow_association", "grow_map", "interpolation_matrix"]
