"""The ``praxis`` command: a thin typer shell over library functions.

Each subcommand lives in its own module of this package, builds a validated config, calls one library
function and reports. Only :class:`~praxis_cli.errors.PraxisError` is caught; it becomes ``error: ...`` on
stderr and the error's documented exit code (docs/CLI.md). Human output goes to stderr, ``--json`` output
to stdout.
"""

from __future__ import annotations

import sys
from typing import Annotated

import typer

from praxis_cli import __version__
from praxis_cli.cli import compile as compile_cmd
from praxis_cli.cli import probe as probe_cmd
from praxis_cli.cli import run as run_cmd
from praxis_cli.cli import synth as synth_cmd
from praxis_cli.cli import validate as validate_cmd
from praxis_cli.cli.console import report_error
from praxis_cli.errors import ExitCode, PraxisError


def build_app() -> typer.Typer:
    """Build the typer application with every subcommand registered explicitly."""
    app = typer.Typer(
        name="praxis",
        no_args_is_help=True,
        pretty_exceptions_enable=False,
        add_completion=False,
        rich_markup_mode=None,  # help texts carry units in brackets ("[m]"), which rich markup would swallow
        help="One egocentric RGB-D demonstration to a verified keyframe skill for a G1 with Revo2 hands.",
    )
    app.callback()(_root)
    app.command("validate")(validate_cmd.validate)
    app.command("inspect")(validate_cmd.inspect)
    app.command("probe")(probe_cmd.probe)
    app.command("run")(run_cmd.run)
    app.command("compile")(compile_cmd.compile_cmd)
    app.command("synth")(synth_cmd.synth)
    return app


def _show_version(value: bool) -> None:
    if value:
        sys.stdout.write(f"praxis {__version__}\n")
        raise typer.Exit()


def _root(
    version: Annotated[
        bool,
        typer.Option("--version", callback=_show_version, is_eager=True, help="Print the version and exit."),
    ] = False,
) -> None:
    """One egocentric RGB-D demonstration to a verified keyframe skill for a G1 with Revo2 hands."""


def main(argv: list[str] | None = None) -> int:
    """Run ``praxis`` and return its exit code (the console-script entry point's body).

    Usage errors are reported by the argument parser (exit 2); a :class:`PraxisError` becomes one
    ``error: ...`` line and its documented exit code.
    """
    try:
        build_app()(args=argv, prog_name="praxis")
    except PraxisError as err:
        report_error(err)
        return int(err.exit_code)
    except SystemExit as ex:
        return (
            ex.code
            if isinstance(ex.code, int)
            else int(ExitCode.OK if ex.code is None else ExitCode.INTERNAL)
        )
    return int(ExitCode.OK)


def entrypoint() -> None:
    """Console-script wrapper that exits with :func:`main`'s code."""
    sys.exit(main())
