"""``python -m kinematica.cli`` runs the command line."""

from . import entry

entry()
