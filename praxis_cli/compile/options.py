"""Settings of ``praxis compile``, one frozen value passed through every stage."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from pathlib import Path

from praxis_cli.compile.events import EventOptions
from praxis_cli.compile.keyframes import KeyframeOptions
from praxis_cli.compile.repair import RepairOptions
from praxis_cli.kinematics.stance import MAX_PELVIS_DROP_M
from praxis_cli.robots.revo2 import Revo2LimitSet


@dataclass(frozen=True)
class CompileOptions:
    """What ``compile_demo`` needs beyond the recording.

    Attributes:
        task: Task name (``praxis_cli.tasks.TASK_NAMES``).
        extrinsic_file: JSON camera mount edge (docs/RECORDINGS.md), replacing the recording's tf edge.
        intrinsics_file: JSON colour intrinsics replacing the camera_info.
        hand_model: MediaPipe hand landmarker model file (default: the packaged one).
        hand_track_topic: Topic of a recorded hand track to use instead of running the detector.
        object_track_topic: Topic of a recorded object track (``praxis.ObjectTrackFrame``, docs/RECORDINGS.md)
            to use instead of ArUco on the colour images.
        strict: Any dropped keyframe is an error (exit 4).
        held_hands: Complete hands hidden behind an object they hold from its track (compile/held_hands.py).
        settle_grasps: Give each closure onto an object one grasp pose (compile/settle.py).
        fill_holds: Keep a hand holding an object closed until it lets go (compile/holds.py).
        seed: Seed of every random choice (IK restarts, the hand fit).
        min_detection_rate: A hand detected in fewer of the frames is treated as absent (0..1).
        max_depth_missing: Largest fraction of detected frames with no depth at the wrist (0..1).
        max_track_jumps: Largest fraction of frames where a wrist jumps more than ``jump_m`` (a side swap).
        jump_m: Wrist displacement between consecutive frames that counts as a jump [m].
        max_motor_step: Largest motor-command change between consecutive keyframes the compile produces
            (below verification's 400, so a repaired neighbour keeps within it).
        hand_limits: Revo2 joint-limit set for retargeting and motor commands.
        max_pelvis_drop_m: Largest stance drop the verification may choose (``Robot.pelvis_drop_m``): the
            smallest pelvis drop at which the most object-anchored keyframes are reachable, as posture
            calibration lowers the robot at run time; 0 verifies at the standing height [m].
        keyframes, events, repair: Stage settings.
    """

    task: str
    extrinsic_file: Path | None = None
    intrinsics_file: Path | None = None
    hand_model: Path | None = None
    hand_track_topic: str | None = None
    object_track_topic: str | None = None
    strict: bool = False
    held_hands: bool = True
    settle_grasps: bool = True
    fill_holds: bool = True
    seed: int = 0
    min_detection_rate: float = 0.2
    max_depth_missing: float = 0.5
    max_track_jumps: float = 0.05
    jump_m: float = 0.25
    max_motor_step: int = 350
    hand_limits: Revo2LimitSet = Revo2LimitSet.DESCRIPTION
    max_pelvis_drop_m: float = MAX_PELVIS_DROP_M
    keyframes: KeyframeOptions = field(default_factory=KeyframeOptions)
    events: EventOptions = field(default_factory=EventOptions)
    repair: RepairOptions = field(default_factory=RepairOptions)

    def settings(self) -> dict[str, str | int | float | bool | None]:
        """The resolved settings for the skill's provenance (file names only: no machine paths).

        ``object_track_topic`` is listed only when set (skills compiled with ArUco keep their bytes).
        """
        flat: dict[str, str | int | float | bool | None] = {
            "task": self.task,
            "extrinsic_file": self.extrinsic_file.name if self.extrinsic_file else None,
            "intrinsics_file": self.intrinsics_file.name if self.intrinsics_file else None,
            "hand_model": self.hand_model.name if self.hand_model else None,
            "hand_track_topic": self.hand_track_topic,
            "strict": self.strict,
            "held_hands": self.held_hands,
            "settle_grasps": self.settle_grasps,
            "fill_holds": self.fill_holds,
            "seed": self.seed,
            "min_detection_rate": self.min_detection_rate,
            "max_depth_missing": self.max_depth_missing,
            "max_motor_step": self.max_motor_step,
            "hand_limits": self.hand_limits.value,
            "max_pelvis_drop_m": self.max_pelvis_drop_m,
        }
        if self.object_track_topic is not None:
            flat["object_track_topic"] = self.object_track_topic
        for prefix, group in (("keyframes", self.keyframes), ("events", self.events), ("repair", self.repair)):
            flat.update({f"{prefix}.{k}": v for k, v in asdict(group).items()})
        return dict(sorted(flat.items()))
