"""Run results: the step-wise table of the paper (stage 1, stage 2, each manipulation step) and Avg. Len."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass, field


@dataclass(frozen=True)
class StepResult:
    """One row of the step table.

    Attributes:
        name: "navigation", "calibration" or the manipulation step's name.
        stage: 1, 2 or 3.
        success: Whether it succeeded (False also when never reached).
        reached: Whether it was attempted.
        duration_s: Time spent in it [s] (last attempt).
        detail: One line on why it ended.
    """

    name: str
    stage: int
    success: bool
    reached: bool = True
    duration_s: float = 0.0
    detail: str = ""


@dataclass(frozen=True)
class RunResult:
    """The outcome of one run.

    Attributes:
        task: Task name.
        steps: Rows in order: navigation, calibration, then each manipulation step.
        retries: Recovery restarts used.
        sim_time_s: Backend time the run took [s].
        wall_time_s: Wall-clock time [s].
        compute_ms: Per-tick compute of the runtime (median, p99) excluding backend calls [ms].
        aborted: Why the run stopped early, or "".
        events: (t_s, stage, text) stage events.
        ends_unverified: The last skill's last keyframe passed only because its checks stayed uncertain (an
            object out of the camera's view): its success is the runner's assumption, not the verifier's finding.
    """

    task: str
    steps: tuple[StepResult, ...]
    retries: int = 0
    sim_time_s: float = 0.0
    wall_time_s: float = 0.0
    compute_ms: tuple[float, float] = (0.0, 0.0)
    aborted: str = ""
    events: tuple[tuple[float, str, str], ...] = field(default_factory=tuple)
    ends_unverified: bool = False

    @property
    def success(self) -> bool:
        """Every step (stages 1-3) succeeded."""
        return bool(self.steps) and all(s.success for s in self.steps)

    @property
    def completed_manipulation_steps(self) -> int:
        """Manipulation steps completed in order before the first failure (the paper's Avg. Len. counts these)."""
        count = 0
        for s in self.steps:
            if s.stage != 3:
                if not s.success:
                    return 0
                continue
            if not s.success:
                break
            count += 1
        return count

    def as_dict(self) -> dict[str, object]:
        """A JSON-ready summary."""
        return {
            "task": self.task,
            "success": self.success,
            "completed_steps": self.completed_manipulation_steps,
            "retries": self.retries,
            "sim_time_s": round(self.sim_time_s, 3),
            "wall_time_s": round(self.wall_time_s, 3),
            "real_time_factor": round(self.sim_time_s / self.wall_time_s, 3) if self.wall_time_s > 0 else None,
            "tick_compute_ms": {"median": round(self.compute_ms[0], 4), "p99": round(self.compute_ms[1], 4)},
            "aborted": self.aborted,
            "ends_unverified": self.ends_unverified,
            "steps": [asdict(s) for s in self.steps],
        }


def step_table(results: Sequence[RunResult]) -> list[tuple[str, int, int]]:
    """(step name, successes, trials) per row over several runs (rows of the first run)."""
    if not results:
        return []
    rows = []
    for i, step in enumerate(results[0].steps):
        wins = sum(1 for r in results if i < len(r.steps) and r.steps[i].success)
        rows.append((step.name, wins, len(results)))
    return rows


def average_length(results: Sequence[RunResult]) -> float:
    """The paper's Avg. Len.: mean number of manipulation steps completed in order."""
    return sum(r.completed_manipulation_steps for r in results) / len(results) if results else 0.0


def format_table(results: Sequence[RunResult]) -> str:
    """The step table as text, like the paper's (successes/trials per row, then Avg. Len.)."""
    rows = step_table(results)
    width = max([len(name) for name, _, _ in rows] + [len("Avg. Len.")])
    stage_names = {"navigation": "Stage 1: Nav.", "calibration": "Stage 2: Calib."}
    lines = [f"{'step':<{width + 16}} success"]
    for name, wins, trials in rows:
        label = stage_names.get(name, f"Stage 3: {name}")
        lines.append(f"{label:<{width + 16}} {wins}/{trials}")
    lines.append(f"{'Avg. Len.':<{width + 16}} {average_length(results):.2f}")
    return "\n".join(lines)


__all__ = ["RunResult", "StepResult", "average_length", "format_table", "step_table"]
