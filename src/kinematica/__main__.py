"""``python -m kinematica`` runs the command line."""

from .cli import entry

entry()
