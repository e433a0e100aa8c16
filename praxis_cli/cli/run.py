"""``praxis run``: execute skills on a backend (navigation, calibration, manipulation) and report the steps.

Exit codes (docs/CLI.md): 0 every step succeeded; 6 the task failed; 3 bad input (skill, task, option);
5 backend unavailable; 2 usage.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from praxis_cli.cli.console import print_json, stderr_console
from praxis_cli.errors import ExitCode, InvalidInputError


def run(
    skills: Annotated[list[Path], typer.Argument(help="Skill files to execute, in order.", show_default=False)],
    backend: Annotated[str, typer.Option(help="Backend: sim or fake.")] = "sim",
    task: Annotated[str, typer.Option(help="Task whose scene to run (e.g. hand_over).")] = "",
    seed: Annotated[
        int | None, typer.Option(help="Randomise the layout with this seed (default layout if absent).")
    ] = None,
    start_distance: Annotated[float, typer.Option(help="Start this far from the table [m].")] = 3.0,
    approach: Annotated[str, typer.Option(help="straight (M.) or turn (M.+T.).")] = "straight",
    perception: Annotated[str, typer.Option(help="oracle or camera.")] = "oracle",
    no_tactile: Annotated[bool, typer.Option("--no-tactile", help="Disable tactile grasp regulation.")] = False,
    no_calibration: Annotated[bool, typer.Option("--no-calibration", help="Skip posture calibration.")] = False,
    no_heading: Annotated[
        bool, typer.Option("--no-heading", help="Calibrate without first turning to face the table squarely.")
    ] = False,
    mirror: Annotated[bool, typer.Option("--mirror", help="Mirror the skills across the sagittal plane.")] = False,
    retry_from: Annotated[
        str, typer.Option(help="Recovery restarts from the failed step's first keyframe (step) or the skill's (skill).")
    ] = "step",
    log: Annotated[Path | None, typer.Option("--log", help="Write the run log (MCAP) here.")] = None,
    json_out: Annotated[bool, typer.Option("--json", help="Print the result as JSON on stdout.")] = False,
) -> None:
    """Run SKILL files on a backend and print the step-wise result table."""
    import numpy as np

    from praxis_cli import backends
    from praxis_cli.runtime.calibration import CalibrationConfig
    from praxis_cli.runtime.config import RETRY_FROM, RunConfig
    from praxis_cli.runtime.interface import BackendOptions
    from praxis_cli.runtime.result import format_table
    from praxis_cli.runtime.session import PERCEPTION_NAMES, SessionOptions, run_skills, start_pose
    from praxis_cli.schema import load_skill
    from praxis_cli.tasks import get_task, random_layout

    loaded = [load_skill(p) for p in skills]
    task_def = get_task(task or loaded[0].task)
    for path, skill in zip(skills, loaded, strict=False):
        if skill.task != task_def.name:
            raise InvalidInputError(f"{path} is a {skill.task} skill, expected one for task {task_def.name}")
    layout = task_def.default_layout() if seed is None else random_layout(task_def, np.random.default_rng(seed))
    start = start_pose(start_distance, approach, seed or 0)
    if retry_from not in RETRY_FROM:
        raise InvalidInputError(f"retry-from is {retry_from!r}, expected one of {', '.join(RETRY_FROM)}")
    config = RunConfig(calibrate=not no_calibration, tactile=not no_tactile, mirror=mirror,
                       navigate=start_distance > 0, retry_from=retry_from,
                       calibration=CalibrationConfig(align_heading=not no_heading))
    options = SessionOptions(perception=perception, log_path=log)
    if perception not in PERCEPTION_NAMES:
        raise InvalidInputError(f"perception is {perception!r}, expected one of {', '.join(PERCEPTION_NAMES)}")
    camera = perception == "camera" or log is not None
    instance = backends.make_backend(
        backend, task_def, layout, BackendOptions(seed=seed or 0, start=start, camera=camera)
    )
    with instance:
        result = run_skills(instance, task_def, loaded, config, options)
    stderr_console().print(format_table([result]))
    if result.ends_unverified:
        stderr_console().print("the last keyframe passed only after uncertain checks (an object out of view): "
                               "its success is not verified")
    if json_out:
        print_json(result.as_dict())
    if not result.success:
        raise typer.Exit(int(ExitCode.TASK_FAILED))
