"""Simulator speed: physics steps per second and real-time factor (no rendering), render time per frame.

Run: ``python benchmarks/bench_sim.py [--task hand_over] [--seconds 5] [--frames 5]``. The physics rate
is measured with the robot standing, turning on the spot and half-closing its right hand; the scene's own
contacts (objects on the table) are included, a grasp's are not. The same loop then runs again with MuJoCo's
``mj_step`` and ``mj_forward`` timed, splitting a tick into physics and the backend's own Python (base
controller, base writes, hand slew, control vector, observation). Oracle perception (``object_poses``) is
not timed here; the executor's compute per tick is the runtime's benchmark (``bench_run.py``).
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("MUJOCO_GL", "egl")

from praxis_cli.backends import MujocoSimBackend, SimOptions, scaled_intrinsics  # noqa: E402
from praxis_cli.geometry import Side  # noqa: E402
from praxis_cli.runtime.interface import BaseCommand, Command  # noqa: E402
from praxis_cli.tasks import get_task  # noqa: E402


def _turning() -> Command:
    """Turn on the spot at 0.1 rad/s, right hand half closed: the loop every figure here is taken on."""
    return Command({}, None, {Side.RIGHT: [500] * 6}, BaseCommand(0.0, 0.0, 0.1, 0.793))


def physics_rate(task_name: str, seconds: float) -> tuple[float, float, float]:
    """(physics steps per second, real-time factor, ms per 50 Hz tick) with no rendering."""
    with MujocoSimBackend(get_task(task_name)) as sim:
        command = _turning()
        ticks = round(seconds / 0.02)
        start = time.perf_counter()
        for _ in range(ticks):
            sim.command(command)
            sim.tick()
        wall = time.perf_counter() - start
        steps = ticks * round(0.02 / sim.model.opt.timestep)
    return steps / wall, seconds / wall, 1000.0 * wall / ticks


def tick_split(task_name: str, seconds: float) -> tuple[float, float, float]:
    """(physics, backend Python, observe) ms per 50 Hz tick: the loop of :func:`physics_rate` plus ``observe``.

    ``mj_step`` and ``mj_forward`` are wrapped with a timer for the run (about 1 us per call added).
    """
    import mujoco

    spent = [0.0]
    real = {name: getattr(mujoco, name) for name in ("mj_step", "mj_forward")}

    def timed(fn):  # noqa: ANN001, ANN202
        def call(*args):  # noqa: ANN002, ANN202
            t0 = time.perf_counter()
            fn(*args)
            spent[0] += time.perf_counter() - t0
        return call

    with MujocoSimBackend(get_task(task_name)) as sim:
        command = _turning()
        ticks, ticking, observing = round(seconds / 0.02), 0.0, 0.0
        for name, fn in real.items():
            setattr(mujoco, name, timed(fn))
        try:
            for _ in range(ticks):
                sim.command(command)
                t0 = time.perf_counter()
                sim.tick()
                t1 = time.perf_counter()
                sim.observe()
                ticking, observing = ticking + t1 - t0, observing + time.perf_counter() - t1
        finally:
            for name, fn in real.items():
                setattr(mujoco, name, fn)
    per_tick = 1000.0 / ticks
    return spent[0] * per_tick, (ticking - spent[0]) * per_tick, observing * per_tick


def render_ms(task_name: str, width: int, height: int, frames: int) -> float:
    """Mean ms per RGB + depth frame at ``width`` x ``height`` (first frame, the GL setup, excluded)."""
    with MujocoSimBackend(
        get_task(task_name), options=SimOptions(intrinsics=scaled_intrinsics(width, height))
    ) as sim:
        sim.capture()
        start = time.perf_counter()
        for _ in range(frames):
            sim.capture()
        return 1000.0 * (time.perf_counter() - start) / frames


def main() -> None:
    """Print the figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", default="hand_over")
    parser.add_argument("--seconds", type=float, default=5.0)
    parser.add_argument("--frames", type=int, default=5)
    args = parser.parse_args()
    rate, rtf, tick_ms = physics_rate(args.task, args.seconds)
    print(
        f"{args.task}: physics {rate:,.0f} steps/s, real-time factor {rtf:.2f} (no rendering), "
        f"{tick_ms:.2f} ms per 50 Hz tick"
    )
    physics, python, observe = tick_split(args.task, args.seconds)
    print(f"{args.task}: per tick, physics {physics:.2f} ms, the backend's Python {python:.2f} ms "
          f"({100 * python / (physics + python):.0f}% of a tick), observe {observe:.2f} ms")
    for w, h in ((640, 480), (320, 240)):
        print(
            f"{args.task}: render RGB + depth {w}x{h}: {render_ms(args.task, w, h, args.frames):.0f} ms/frame"
        )


if __name__ == "__main__":
    main()
