"""Print what touches an object, and how hard, over a window of one simulated bench trial (diagnostics).

Run: ``python scripts/trace_contacts.py skills/hand_over.skill.json --task hand_over --trial 30 --object cup
--from 38 --to 47.6 [--every 5] [--start-distance 3] [--approach straight] [--perception oracle] [--events]
[--hands] [--grasp left]``.
The trial's layout and seed are ``benchmarks/bench_run.py``'s, so ``--trial N`` is the bench's trial N. Every
``--every`` ticks inside the window it prints the time, the object's position [m] (world) and the normal force
[N] of each body touching it (``MujocoSimBackend.contact_forces``): the robot's links, sensed or not, and the
scene's. ``--hands`` adds the object's origin in each hand base frame [mm] and its tilt [deg]; ``--events`` prints
the run's events (stage, keyframe verdicts, fallbacks) as they happen, the whole run; ``--grasp SIDE`` that
hand's tactile regulator state (commands, caps, thumb anchor) at the same ticks.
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
from praxis_cli.runtime.interface import CONTROL_DT_S, BackendOptions  # noqa: E402
from praxis_cli.runtime.log import NullRunLog  # noqa: E402
from praxis_cli.runtime.session import PERCEPTION_NAMES, SessionOptions, run_skills, start_pose  # noqa: E402
from praxis_cli.schema import load_skill  # noqa: E402
from praxis_cli.tasks import get_task, layout_sequence  # noqa: E402

HAND_BASES = {"left": "left_hand_base_link", "right": "right_hand_base_link"}


class _Events(NullRunLog):
    """A run log that prints the events, and one hand's regulator state at the traced ticks."""

    def __init__(self, events: bool, grasp: str | None, window: tuple[float, float], every: int) -> None:
        self.events, self.grasp_side, self.window, self.every = events, grasp, window, every

    def event(self, t_s: float, stage: str, text: str, data: dict | None = None) -> None:  # noqa: D102
        if self.events:
            print(f"{t_s:7.2f} [{stage}] {text}")

    def grasp(self, t_s: float, side, state) -> None:  # noqa: ANN001, D102
        if str(side) != self.grasp_side or not self.window[0] <= t_s <= self.window[1]:
            return
        if round(t_s / CONTROL_DT_S) % self.every == 0:
            s = state()
            caps = [None if u is None else int(u) for u in s["cap_units"]]
            print(f"{t_s:7.2f} {side} grasp engaged={s['engaged']} gripped={s['gripped']} f*={s['f_star_n']:.1f} "
                  f"ff={[int(u) for u in s['feedforward_units']]} cmd={s['command_units']} caps={caps} "
                  f"thumb anchor={s['thumb_anchor_units']} gives={s['thumb_gives']}")


class _Tracing:
    """The simulator backend, printing the object's contacts after each tick inside the window."""

    def __init__(self, inner, name: str, window: tuple[float, float], every: int,  # noqa: ANN001
                 hands: bool = False) -> None:
        self.inner, self.name, self.window, self.every, self.ticks, self.hands = inner, name, window, every, 0, hands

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
                print(f"{t:7.2f} {self.name} {np.round(p, 3).tolist()}{self._in_hands()} {forces}")
        return t

    def _in_hands(self) -> str:
        """The object's tilt [deg] and origin in each hand base frame [mm], or ""."""
        if not self.hands:
            return ""
        m, d = self.inner.model, self.inner.data
        i = m.body(self.name).id
        tilt = np.degrees(np.arccos(np.clip(d.xmat[i].reshape(3, 3)[2, 2], -1.0, 1.0)))
        out = f" tilt {tilt:.0f}"
        for side, body in HAND_BASES.items():
            j = m.body(body).id
            local = d.xmat[j].reshape(3, 3).T @ (d.xpos[i] - d.xpos[j])
            out += f" in {side} {np.round(1000 * local).astype(int).tolist()}"
        return out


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
    p.add_argument("--perception", default="oracle", choices=PERCEPTION_NAMES,
                   help="camera: ArUco on the rendered head camera")
    p.add_argument("--events", action="store_true", help="print the run's events")
    p.add_argument("--hands", action="store_true", help="the object in each hand base frame, and its tilt")
    p.add_argument("--grasp", choices=sorted(HAND_BASES), help="that hand's regulator state at the traced ticks")
    a = p.parse_args()
    task = get_task(a.task)
    names = [o.name for o in (*task.objects, task.fixture)]
    if a.object not in names:  # before the run, not at the window
        raise UnknownNameError("object", a.object, names)
    layout = next(itertools.islice(layout_sequence(task), a.trial, None))
    options = BackendOptions(seed=a.trial, start=start_pose(a.start_distance, a.approach, a.trial),
                             camera=a.perception == "camera")
    window = (a.t0, a.t1)
    backend = _Tracing(backends.make_backend("sim", task, layout, options), a.object, window, a.every, a.hands)
    config, skills = RunConfig(navigate=a.start_distance > 0), [load_skill(a.skill)]
    with backend:
        result = run_skills(backend, task, skills, config, SessionOptions(perception=a.perception),
                            _Events(a.events, a.grasp, window, a.every))
    print("steps:", ", ".join(f"{s.name} {'ok' if s.success else 'FAILED'}" for s in result.steps))


if __name__ == "__main__":
    try:
        main()
    except PraxisError as exc:  # bad input: one line and the error's exit code, no traceback
        print(f"error: {exc}", file=sys.stderr)
        raise SystemExit(int(exc.exit_code)) from None
