"""Robot-frame EE poses from camera-frame hand tracks: the paper's a_r = R h_r, a_p = R h_p + t.

``T_robot_ee = T_robot_camera @ T_camera_wrist @ T_hand_ee``. ``T_robot_camera`` (R, t) comes from the
recording's tf or ``--extrinsic FILE`` (docs/RECORDINGS.md). ``T_hand_ee`` is the human-wrist-to-EE
offset: the ``{side}_ee`` frame is defined as the pose a human wrist maps to (docs/ROBOT_MODEL.md,
CONVENTIONS: both x toward the fingers, z out of the palm), so the default offset is the identity.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

T_HAND_EE_DEFAULT = np.eye(4)
"""Human wrist frame -> ``{side}_ee``: identity (the EE frame is what a human wrist maps to)."""


@dataclass(frozen=True)
class ArmTrajectory:
    """One arm's EE trajectory over the frames where its hand has a trustworthy 3D estimate.

    Attributes:
        side: ``left`` or ``right``.
        t_s: (N,) times from the first frame [s].
        frame_index: (N,) recording frame indices.
        T_robot_ee: (N, 4, 4) EE poses in the robot frame [m].
        angles_deg: (N, 11) Revo2 angles after retargeting (clipped, mimic applied) [deg].
        motors: (N, 6) motor commands 0..1000, SDK order.
    """

    side: str
    t_s: np.ndarray
    frame_index: np.ndarray
    T_robot_ee: np.ndarray
    angles_deg: np.ndarray
    motors: np.ndarray

    def __len__(self) -> int:
        return len(self.t_s)


def ee_poses(
    T_robot_camera: np.ndarray, T_camera_wrist: np.ndarray, T_hand_ee: np.ndarray = T_HAND_EE_DEFAULT
) -> np.ndarray:
    """``T_robot_ee`` (N, 4, 4) from ``T_camera_wrist`` (N, 4, 4) and the extrinsic (4, 4)."""
    return np.asarray(T_robot_camera) @ np.asarray(T_camera_wrist) @ np.asarray(T_hand_ee)


def palm_points(T_robot_ee: np.ndarray, palm_in_hand: np.ndarray) -> np.ndarray:
    """Palm centres (N, 3) in the robot frame from EE poses (N, 4, 4) and the palm offset (3,) [m]."""
    return T_robot_ee[:, :3, :3] @ palm_in_hand + T_robot_ee[:, :3, 3]
