"""Print what touches an object, and how hard, over a window of one simulated bench trial (diagnostics).

Run: ``python scripts/trace_contacts.py skills/hand_over.skill.json --task hand_over --trial 30 --object cup
--from 38 --to 47.6 [--every 5] [--start-distance 3] [--approach straight]``. The trial's layout and seed are
``benchmarks/bench_run.py``'s, so ``--trial N`` is the bench's trial N. Every ``--every`` ticks inside the window
it prints the time, the object's position [m] (world) and the normal force [N] of each body touching it
(``MujocoSimBackend.contact_forces``): the robot's links, sensed or not, and the scene's.
"""

from __future__ import annotations

import argparse
import itertools
import os
import sys

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np  # noqa: E402

from praxis_cli import backends  # noqa: E402
from praxis_cli.errors import PraxisError, UnknownNameError  # noqa: E402
from praxis_cli.runtime.config import RunConfig  # noqa: E402
from praxis_cli.runtime.interface import BackendOptions  # noqa: E402
from praxis_cli.runtime.session import SessionOptions, run_skills, start_pose  # noqa: E402
from praxis_cli.schema import load_skill  # noqa: E402
from praxis_cli.tasks import get_task, layout_sequence  # noqa: E402


class _Tracing:
    """The simulator backend, printing the object's contacts after each tick inside the window."""

    def __init__(self, inner, name: str, window: tuple[float, float], every: int) -> None:  # noqa: ANN001
        self.inner, self.name, self.window, self.every, self.ticks = inner, name, window, every, 0

    def __getattr__(self, attr: str):  # noqa: ANN204 - everything else is the backend's
        return getattr(self.inner, attr)

    def __enter__(self):  # noqa: ANN204
        self.inner.__enter__()
        return self

    def __exit__(self, *exc: object) -> None:
        self.inner.__exit__(*exc)

    def tick(self) -> float:
        t = self.inner.tick()
        if self.window[0] <= t <= self.window[1]:
            self.ticks += 1
            if self.ticks % self.every == 0:
                p = self.inner.data.xpos[self.inner.model.body(self.name).id]
                forces = " ".join(f"{k}={v:.1f}" for k, v in sorted(self.inner.contact_forces(self.name).items()))
                print(f"{t:7.2f} {self.name} {np.round(p, 3).tolist()} {forces}")
        return t


def main() -> None:
    """Run the trial and print the trace."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("skill")
    p.add_argument("--task", required=True)
    p.add_argument("--trial", type=int, default=0)
    p.add_argument("--object", required=True)
    p.add_argument("--from", dest="t0", type=float, default=0.0)
    p.add_argument("--to", dest="t1", type=float, default=float("inf"))
    p.add_argument("--every", type=int, default=5)
    p.add_argument("--start-distance", type=float, default=3.0)
    p.add_argument("--approach", default="straight")
    a = p.parse_args()
    task = get_task(a.task)
    names = [o.name for o in (*task.objects, task.fixture)]
    if a.object not in names:  # before the run, not at the window
        raise UnknownNameError("object", a.object, names)
    layout = next(itertools.islice(layout_sequence(task), a.trial, None))
    options = BackendOptions(seed=a.trial, start=start_pose(a.start_distance, a.approach, a.trial))
    backend = _Tracing(backends.make_backend("sim", task, layout, options), a.object, (a.t0, a.t1), a.every)
    with backend:
        result = run_skills(backend, task, [load_skill(a.skill)], RunConfig(navigate=a.start_distance > 0),
                            SessionOptions())
    print("steps:", ", ".join(f"{s.name} {'ok' if s.success else 'FAILED'}" for s in result.steps))


if __name__ == "__main__":
    try:
        main()
    except PraxisError as exc:  # bad input: one line and the error's exit code, no traceback
        print(f"error: {exc}", file=sys.stderr)
        raise SystemExit(int(exc.exit_code)) from None
