"""Point praxis at a user-supplied URDF or MJCF (for example the official full-mesh G1) and check it.

Only names are checked here (no physics library is imported): the model must contain the 29 G1 joints and
the links praxis attaches its frames to. Frames praxis can derive (``{side}_ee`` from the wrist link,
``d435_optical_frame`` from ``d435_link``) need not be present; kinematics adds them when missing.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

from praxis_cli.errors import InvalidInputError, UnknownNameError
from praxis_cli.robots.g1 import G1_JOINT_NAMES

REQUIRED_LINKS: tuple[str, ...] = (
    "pelvis",
    "torso_link",
    "d435_link",
    "left_wrist_yaw_link",
    "right_wrist_yaw_link",
)


@dataclass(frozen=True)
class RobotFile:
    """A robot description file and the names found in it.

    Attributes:
        path: The URDF (``.urdf``) or MJCF (``.xml``/``.mjcf``) file.
        kind: ``urdf`` or ``mjcf``.
        joints: Joint names in the file.
        frames: Link/body and site names in the file.
    """

    path: Path
    kind: str
    joints: frozenset[str]
    frames: frozenset[str]


def _names(root: ET.Element, tags: tuple[str, ...]) -> frozenset[str]:
    return frozenset(e.get("name", "") for tag in tags for e in root.iter(tag)) - {""}


def read_robot_file(path: Path) -> RobotFile:
    """Parse the joint and frame names of a URDF or MJCF file.

    Raises:
        InvalidInputError: The file is missing, unreadable, or neither URDF nor MJCF.
    """
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as exc:
        raise InvalidInputError(
            f"cannot read robot model {path}: {exc}; expected a URDF or MJCF file"
        ) from None
    if root.tag == "robot":
        return RobotFile(path, "urdf", _names(root, ("joint",)), _names(root, ("link",)))
    if root.tag == "mujoco":
        return RobotFile(path, "mjcf", _names(root, ("joint", "freejoint")), _names(root, ("body", "site")))
    raise InvalidInputError(f"robot model {path} has root element <{root.tag}>, expected <robot> or <mujoco>")


def load_robot_file(path: Path | str) -> RobotFile:
    """Read a user robot model and check it has every joint and link praxis needs.

    Raises:
        InvalidInputError: The file cannot be parsed.
        UnknownNameError: Required joints or links are missing (all of them are listed).
    """
    robot = read_robot_file(Path(path))
    missing_joints = [j for j in G1_JOINT_NAMES if j not in robot.joints]
    if missing_joints:
        raise UnknownNameError(
            f"required joint(s) missing from {robot.path.name}:", ", ".join(missing_joints), robot.joints
        )
    missing_links = [f for f in REQUIRED_LINKS if f not in robot.frames]
    if missing_links:
        raise UnknownNameError(
            f"required link(s) missing from {robot.path.name}:", ", ".join(missing_links), robot.frames
        )
    return robot
