"""The commands behind ``railcorr ...``: each runs its job, writes the results file, the figures
and the report, and prints what it found. ``railcorr.cli`` parses the options and calls them;
the physics modules know nothing of consoles, progress bars or figures, and the figures nothing
of commands.

- ``run``: ``railcorr run`` (one passage), ``receptance``: ``railcorr receptance``,
  ``contact``: ``railcorr contact``, ``sweep``: ``railcorr sweep``, ``plot``: ``railcorr plot``,
  ``growth``: ``railcorr growth``.
"""

from __future__ import annotations

import shlex
import sys


def command_line() -> str:
    """The command as the user typed it (for the report's provenance)."""
    return shlex.join(["railcorr", *sys.argv[1:]])


def print_figures(console, figs, indent: str = "  ") -> None:
    """One line per figure written, and one per figure the results cannot give, with why."""
    for p in figs.paths:
        console.print(f"{indent}figure: {p}")
    for name, why in figs.skipped:
        console.print(f"{indent}not drawn, {name.replace('_', ' ')}: {why}")
