"""Shared stderr console, JSON output and error reporting for the CLI commands."""

from __future__ import annotations

import json
import os
import sys
from typing import Any

from rich.console import Console

from praxis_cli.errors import PraxisError

NON_TERMINAL_WIDTH = 132
"""Columns of the console when stderr is not a terminal (a log file, CI): rich's 80 would fold the tables."""


def stderr_console() -> Console:
    """A rich console on stderr, so stdout stays clean for ``--json``; 132 columns wide when not a terminal."""
    console = Console(stderr=True, highlight=False, soft_wrap=True)
    if not console.is_terminal and "COLUMNS" not in os.environ:
        console.width = NON_TERMINAL_WIDTH
    return console


def print_json(document: Any) -> None:
    """Write exactly one JSON document to stdout."""
    sys.stdout.write(json.dumps(document, indent=2, sort_keys=True) + "\n")
    sys.stdout.flush()


def report_error(err: PraxisError) -> None:
    """Print ``error: <message>`` on one line of stderr, no traceback."""
    message = " ".join(str(err).split())
    sys.stderr.write(f"error: {message}\n")
