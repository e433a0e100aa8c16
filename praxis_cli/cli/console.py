"""Shared stderr console, JSON output and error reporting for the CLI commands."""

from __future__ import annotations

import json
import sys
from typing import Any

from rich.console import Console

from praxis_cli.errors import PraxisError


def stderr_console() -> Console:
    """A rich console on stderr, so stdout stays clean for ``--json``."""
    return Console(stderr=True, highlight=False, soft_wrap=True)


def print_json(document: Any) -> None:
    """Write exactly one JSON document to stdout."""
    sys.stdout.write(json.dumps(document, indent=2, sort_keys=True) + "\n")
    sys.stdout.flush()


def report_error(err: PraxisError) -> None:
    """Print ``error: <message>`` on one line of stderr, no traceback."""
    message = " ".join(str(err).split())
    sys.stderr.write(f"error: {message}\n")
