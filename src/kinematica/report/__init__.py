"""Faces: plots and tables of results (imports the layers below, never the reverse)."""

from .plots import write_force_plots, write_plots
from .tables import write_table

__all__ = ["write_force_plots", "write_plots", "write_table"]
