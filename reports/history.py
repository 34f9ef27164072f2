"""The simulated history as a file: CSV (one row per output time) or NPZ (numpy arrays).

Columns, SI units: ``t`` [s], ``path`` [m], ``x``, ``y``, ``z`` [m] (C in the inertial frame,
origin at the start), ``depth`` [m] along the initial velocity, ``lateral`` [m] normal to it,
``speed`` [m/s], ``alpha`` [rad], ``alpha_deg`` [deg], ``q`` (``omega L / V``). Written to a
temporary file in the target directory and renamed.
"""

from __future__ import annotations

import os

import numpy as np
from limstab.models.files import atomic_output

COLUMNS = ("t", "path", "x", "y", "z", "depth", "lateral", "speed", "alpha", "alpha_deg", "q")
FORMATS = (".csv", ".npz")


def history_columns(traj) -> dict:
    """The history as a dict of 1-D arrays, keys :data:`COLUMNS`."""
    return {"t": traj.t, "path": traj.path, "x": traj.position[:, 0], "y": traj.position[:, 1],
            "z": traj.position[:, 2], "depth": traj.depth, "lateral": traj.lateral,
            "speed": traj.speed, "alpha": traj.alpha, "alpha_deg": np.degrees(traj.alpha),
            "q": traj.q}


def write_history(traj, path: str, meta: dict | None = None) -> None:
    """Write the history to ``path`` (.csv or .npz by the extension), atomically. ``meta``
    (scalars) goes into the CSV header comment / the NPZ as 0-d arrays (a key that is also a
    column, e.g. ``depth``, is stored as ``final_depth``)."""
    ext = os.path.splitext(path)[1].lower()
    if ext not in FORMATS:
        raise ValueError(f"history file {path!r}: the extension must be one of {FORMATS}")
    cols = history_columns(traj)
    with atomic_output(path, ext) as tmp:
        if ext == ".npz":
            extra = {(k if k not in cols else f"final_{k}"): np.asarray(v)
                     for k, v in (meta or {}).items() if isinstance(v, (int, float, str, bool))}
            with open(tmp, "wb") as fh:
                np.savez(fh, **cols, **extra)
        else:
            header = "".join(f"{k} = {v}\n" for k, v in (meta or {}).items())
            header += ",".join(COLUMNS)
            data = np.column_stack([cols[c] for c in COLUMNS])
            np.savetxt(tmp, data, delimiter=",", header=header, comments="# ", fmt="%.10g")
