"""The 50 Hz control loop every stage runs on: observe, perceive, limit, command, tick, log, time.

:class:`ControlLoop` is owned by the executor and handed to each stage. It keeps the last command (so a
stage can hold still), routes every arm and hand command through the safety limiter, and measures the
runtime's own compute per tick: the wall time of a tick minus the time spent inside the backend (physics,
rendering, ground truth).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from praxis_cli.geometry import Side
from praxis_cli.perception.objects.base import ObjectEstimate, ObjectPoseEstimator
from praxis_cli.robots import arm_joint_names
from praxis_cli.runtime.interface import CONTROL_DT_S, Backend, BaseCommand, CameraFrame, Command, Observation
from praxis_cli.runtime.log import NullRunLog, RunLog
from praxis_cli.runtime.safety import CommandLimiter


class TimedBackend:
    """A backend proxy that adds the wall time spent in its calls to ``backend_s``."""

    def __init__(self, backend: Backend) -> None:
        self.inner = backend
        self.backend_s = 0.0

    def _call(self, fn, *args):  # noqa: ANN001, ANN202 - thin timing wrapper
        t0 = time.perf_counter()
        try:
            return fn(*args)
        finally:
            self.backend_s += time.perf_counter() - t0

    def observe(self) -> Observation:
        """Timed ``observe``."""
        return self._call(self.inner.observe)

    def capture(self) -> CameraFrame:
        """Timed ``capture``."""
        return self._call(self.inner.capture)

    def command(self, command: Command) -> Command:
        """Timed ``command``."""
        return self._call(self.inner.command, command)

    def tick(self) -> float:
        """Timed ``tick``."""
        return self._call(self.inner.tick)

    def object_poses(self):  # noqa: ANN201 - GroundTruth passthrough
        """Timed ground truth."""
        return self._call(self.inner.object_poses)


def arm_q(obs: Observation, side: Side) -> np.ndarray:
    """Measured arm joints (7,) [rad] of ``side``."""
    return np.array([obs.q[n] for n in arm_joint_names(str(side))])


@dataclass
class LoopState:
    """What the loop remembers between ticks."""

    arm: dict[Side, np.ndarray] = field(default_factory=dict)
    hands: dict[Side, np.ndarray] = field(default_factory=dict)
    height_m: float = 0.0
    obs: Observation | None = None
    estimate: ObjectEstimate = field(default_factory=lambda: ObjectEstimate(float("-inf")))
    ticks: int = 0
    compute_s: list[float] = field(default_factory=list)


class ControlLoop:
    """The shared control loop (see the module docstring)."""

    def __init__(self, backend: TimedBackend, perception: ObjectPoseEstimator, limiter: CommandLimiter,
                 log: RunLog | None = None) -> None:
        self.backend, self.perception, self.limiter = backend, perception, limiter
        self.log = log or NullRunLog()
        self.state = LoopState()
        self._tick_start = time.perf_counter()
        self._backend_at_start = 0.0
        self._camera_logged_s = float("-inf")

    @property
    def obs(self) -> Observation:
        """The latest observation."""
        assert self.state.obs is not None, "start() first"
        return self.state.obs

    @property
    def t_s(self) -> float:
        """Backend time of the latest observation [s]."""
        return self.obs.t_s

    def start(self) -> Observation:
        """Observe, take the measured posture as the held command, perceive once."""
        obs = self.backend.observe()
        st = self.state
        st.obs, st.height_m = obs, obs.base.height_m
        st.arm = {s: arm_q(obs, s) for s in Side}
        st.hands = {s: np.asarray(obs.hand_motors[s], float) for s in Side if s in obs.hand_motors}
        self.limiter.reset(st.arm, st.hands)
        st.estimate = self.perception.estimate(obs.t_s)
        self._mark()
        return obs

    def _mark(self) -> None:
        self._tick_start = time.perf_counter()
        self._backend_at_start = self.backend.backend_s

    def step(self, arm: dict[Side, np.ndarray] | None = None, hands: dict[Side, np.ndarray] | None = None,
             base: BaseCommand | None = None) -> Observation:
        """Send one command (held values for what is None), advance one tick, observe and perceive."""
        st = self.state
        for side, q in (arm or {}).items():
            st.arm[side] = self.limiter.arm(side, q, CONTROL_DT_S)
        for side, m in (hands or {}).items():
            st.hands[side] = self.limiter.hand(side, m, CONTROL_DT_S).astype(float)
        base = base or BaseCommand(0.0, 0.0, 0.0, st.height_m)
        st.height_m = base.height_m
        command = Command(
            arm_q={s: q.copy() for s, q in st.arm.items()}, waist_q=None,
            hand_motors={s: np.rint(m).astype(int) for s, m in st.hands.items()}, base=base,
        )
        sent = self.backend.command(command)
        self._finish_tick()
        self.backend.tick()
        st.obs = self.backend.observe()
        st.estimate = self.perception.estimate(st.obs.t_s)
        self.log.tick(st.obs, sent, st.estimate)
        self._log_camera()
        return st.obs

    def _log_camera(self) -> None:
        """A head-camera frame into the log every ``log.camera_period_s`` (rendering counts as backend time)."""
        period = getattr(self.log, "camera_period_s", 0.0)
        if period > 0.0 and self.t_s - self._camera_logged_s >= period - 1e-9:
            self._camera_logged_s = self.t_s
            self.log.camera(self.backend.capture())

    def _finish_tick(self) -> None:
        st = self.state
        wall = time.perf_counter() - self._tick_start
        st.compute_s.append(max(0.0, wall - (self.backend.backend_s - self._backend_at_start)))
        st.ticks += 1
        self._mark()

    def hold(self, ticks: int) -> None:
        """Hold the last command (base still) for ``ticks`` ticks."""
        for _ in range(ticks):
            self.step()

    def fresh_estimate(self, timeout_s: float = 1.0) -> ObjectEstimate:
        """Hold still until the estimator returns a new observation (or ``timeout_s`` passes)."""
        for _ in range(max(1, int(round(timeout_s / CONTROL_DT_S)))):
            self.step()
            if self.state.estimate.fresh:
                break
        return self.state.estimate

    def compute_ms(self) -> tuple[float, float]:
        """Median and 99th percentile of the per-tick compute [ms]."""
        if not self.state.compute_s:
            return 0.0, 0.0
        values = np.array(self.state.compute_s) * 1000.0
        return float(np.median(values)), float(np.percentile(values, 99))


__all__ = ["ControlLoop", "LoopState", "TimedBackend", "arm_q"]
