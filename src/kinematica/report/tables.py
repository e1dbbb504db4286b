"""Result tables: CSV always, Parquet when pyarrow is installed."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from ..kinematics.results import KinematicResult


def write_table(res: KinematicResult, folder: Path, extra: dict | None = None) -> list[Path]:
    """Write ``results.csv`` (and ``results.parquet`` if pyarrow is present) into *folder*.

    *extra* columns (name -> array of shape (n,)), such as forces, are added.
    Columns are SI with the unit in the name (``crank.angle [rad]``); failed
    samples are empty cells in CSV and nulls in Parquet, with their ``status``.
    """
    cols = res.columns()
    status = cols.pop("status"), cols.pop("singularity")
    cols.update(extra or {})  # e.g. forces, before the status columns
    cols["status"], cols["singularity"] = status
    names = list(cols)
    data = np.column_stack([np.asarray(cols[n], dtype=float) for n in names])
    folder = Path(folder)
    out = [folder / "results.csv"]
    with open(out[0], "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(names)
        ints = {"status"}
        for row in data:
            w.writerow(
                [
                    ("" if not np.isfinite(v) else (str(int(v)) if n in ints else repr(float(v))))
                    for n, v in zip(names, row)
                ]
            )
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        return out
    table = pa.table({n: pa.array(np.asarray(cols[n]), from_pandas=True) for n in names})
    pq.write_table(table, folder / "results.parquet")
    out.append(folder / "results.parquet")
    return out
