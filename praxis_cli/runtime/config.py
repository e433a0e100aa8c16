"""The resolved configuration of one run (every stage's parameters; recorded in the run log)."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

from praxis_cli.kinematics import IKOptions
from praxis_cli.runtime.calibration import CalibrationConfig
from praxis_cli.runtime.navigation import StoppingRegion, VelocityConfig
from praxis_cli.runtime.safety import SafetyConfig
from praxis_cli.runtime.tactile import TactileConfig

RETRY_FROM = ("step", "skill")
"""The values of ``RunConfig.retry_from``."""


@dataclass(frozen=True)
class RunConfig:
    """Switches and parameters of a run.

    Attributes:
        navigate: Run stage 1 (off: the robot starts at its pre-manipulation pose).
        calibrate: Run stage 2 (``--no-calibration`` turns it off).
        tactile: Tactile grasp regulation (``--no-tactile`` turns it off).
        mirror: Mirror every skill across the sagittal plane (``--mirror``).
        max_retries: Recovery restarts per skill (paper: 3).
        retry_from: Where a restart begins: ``"step"``, the first keyframe of the failed step while every
            hand closed going into it still holds its object (else the skill's first), or ``"skill"``, always
            the skill's first keyframe as the paper does (``runtime/attempt.py``).
        max_uncertain: Extra observations on an uncertain verdict before advancing.
        max_nav_actions: Planner decisions before navigation gives up.
        nav_settle_s: Standing time after each navigation action before the next decision [s].
        speed: Demonstration speed factor (segment durations >= demo interval / speed).
        rest_s: Minimum duration of the final move to the rest posture [s].
        grasp_settle_s: Longest hold after a demonstrated closure while the fingers close to contact [s].
        reach_height: Let calibration lower the pelvis until the skill's keyframes are reachable.
        reach_margin_m: ... and this much further [m] (``reach.reach_drop``); 8 cm instead of 4 completed Hand
            Over's placements at layouts 2, 4 and 12 and failed 6, 8 and 14 instead (docs/RUNTIME.md, session 21).
        straight_approach: Enter each grasp keyframe straight along the palm normal (``runtime/approach.py``).
        wrap_shift_m: How far back along ``{side}_ee`` x a wrap grasp's approach and closure keyframes go, so the
            object sits that much farther along the Revo2 fingers than in the human hand [m]
            (``runtime/grasp_mapping.py``); 0 replays the demonstrated wrist pose.
        wrap_clearance_m: ... and how far back along its z (off the object) [m]. 0 since the palm no longer
            cuts into tall objects (``grasp_mapping.unrolled``): over 8 scripted Pour Water layouts 2 cm gave
            Avg. Len. 1.62 (the bottle slipped out, held by the fingertips), 0 gave 2.12.
        reach_slack_m: A keyframe whose IK does not converge is still taken when the closest solution found
            misses it by at most this [m] ...
        reach_slack_deg: ... and this [deg]; the arm goes as near as it can (logged).
        instruction: Language instruction handed to the planner.
        calibration, tactile_config, safety, velocity, region, ik: Stage parameters.
    """

    navigate: bool = True
    calibrate: bool = True
    tactile: bool = True
    mirror: bool = False
    max_retries: int = 3
    retry_from: str = "step"
    max_uncertain: int = 3
    max_nav_actions: int = 40
    nav_settle_s: float = 0.2
    speed: float = 1.0
    rest_s: float = 1.5
    grasp_settle_s: float = 1.0
    reach_height: bool = True
    reach_margin_m: float = 0.04
    straight_approach: bool = True
    wrap_shift_m: float = 0.04
    wrap_clearance_m: float = 0.0
    reach_slack_m: float = 0.02
    reach_slack_deg: float = 6.0
    instruction: str = "walk to the table and stop where the objects are within reach"
    calibration: CalibrationConfig = field(default_factory=CalibrationConfig)
    tactile_config: TactileConfig = field(default_factory=TactileConfig)
    safety: SafetyConfig = field(default_factory=SafetyConfig)
    velocity: VelocityConfig = field(default_factory=VelocityConfig)
    region: StoppingRegion = field(default_factory=StoppingRegion)
    ik: IKOptions = field(default_factory=lambda: IKOptions(position_tolerance_m=2e-3, rotation_tolerance_rad=2e-2,
                                                            max_iterations=80, max_restarts=3))

    def as_dict(self) -> dict[str, object]:
        """Everything as a JSON-ready dict."""
        return asdict(self)


__all__ = ["RunConfig"]
