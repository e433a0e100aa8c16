"""The five tasks by name: one explicit table, no registration by import side effect."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from types import MappingProxyType

from praxis_cli.errors import UnknownNameError
from praxis_cli.tasks import hand_over, manipulate_pipette, open_lid, pour_water, pull_drawer
from praxis_cli.tasks.base import Layout, TaskDefinition
from praxis_cli.tasks.demo import DemoScript


@dataclass(frozen=True)
class _Entry:
    definition: Callable[[], TaskDefinition]
    demo: Callable[..., DemoScript]


_TASKS: Mapping[str, _Entry] = MappingProxyType(
    {
        "hand_over": _Entry(hand_over.definition, hand_over.demo_script),
        "pour_water": _Entry(pour_water.definition, pour_water.demo_script),
        "pull_drawer": _Entry(pull_drawer.definition, pull_drawer.demo_script),
        "open_lid": _Entry(open_lid.definition, open_lid.demo_script),
        "manipulate_pipette": _Entry(manipulate_pipette.definition, manipulate_pipette.demo_script),
    }
)

TASK_NAMES: tuple[str, ...] = tuple(_TASKS)
"""The five task names, in the paper's order."""


def _entry(name: str) -> _Entry:
    if name not in _TASKS:
        raise UnknownNameError("task", name, TASK_NAMES)
    return _TASKS[name]


def get_task(name: str) -> TaskDefinition:
    """The definition of the named task (a new value each call; definitions are immutable).

    Raises:
        UnknownNameError: if ``name`` is not one of ``TASK_NAMES``.
    """
    return _entry(name).definition()


def demo_script(
    task: TaskDefinition | str, layout: Layout | None = None, *, speed: float = 1.0
) -> DemoScript:
    """The scripted demonstration of a task on a layout (default: the task's default layout).

    Args:
        task: a task definition or its name.
        layout: initial object poses; None for ``task.default_layout()``.
        speed: motion speed factor (> 0): 2 halves every duration.

    Raises:
        UnknownNameError: if the task name is unknown.
        InvalidInputError: if ``speed`` is not positive.
    """
    definition = get_task(task) if isinstance(task, str) else task
    return _entry(definition.name).demo(definition, layout or definition.default_layout(), speed=speed)
