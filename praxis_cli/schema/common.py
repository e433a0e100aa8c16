"""Building blocks of the skill schema: poses, camera, objects (pydantic, validated at the file boundary)."""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import AfterValidator, BaseModel, ConfigDict, Field

from praxis_cli.geometry import SE3


def _finite(values: list[float]) -> list[float]:
    if not all(math.isfinite(v) for v in values):
        raise ValueError(f"contains a non-finite value {values}, expected finite numbers")
    return values


def _unit(values: list[float]) -> list[float]:
    norm = math.sqrt(sum(v * v for v in values))
    if abs(norm - 1.0) > 1e-6:
        raise ValueError(f"quaternion norm is {norm:.6f}, expected 1 (normalised, w first)")
    return values


FiniteFloat = Annotated[float, Field(allow_inf_nan=False)]
Vec3 = Annotated[list[float], Field(min_length=3, max_length=3), AfterValidator(_finite)]
QuatWxyz = Annotated[
    list[float], Field(min_length=4, max_length=4), AfterValidator(_finite), AfterValidator(_unit)
]
Name = Annotated[str, Field(min_length=1, max_length=128, pattern=r"^[A-Za-z0-9_.\- ]+$")]


class Strict(BaseModel):
    """Base of every schema model: unknown fields are errors, instances are immutable."""

    model_config = ConfigDict(extra="forbid", frozen=True, json_schema_serialization_defaults_required=True)


class Pose(Strict):
    """A rigid transform ``T_parent_child``: the child frame's origin and orientation in the parent frame."""

    position_m: Vec3 = Field(description="Child origin in the parent frame [m].")
    quat_wxyz: QuatWxyz = Field(description="Child orientation, Hamilton quaternion (w, x, y, z), unit norm.")

    def to_se3(self) -> SE3:
        """The pose as an :class:`~praxis_cli.geometry.SE3`."""
        return SE3.from_quat_wxyz_xyz(self.quat_wxyz, self.position_m)

    @staticmethod
    def from_se3(T: SE3) -> Pose:
        """A schema pose from an :class:`~praxis_cli.geometry.SE3` (quaternion with w >= 0)."""
        quat, xyz = T.as_quat_wxyz_xyz()
        return Pose(position_m=[float(v) for v in xyz], quat_wxyz=[float(v) for v in quat])


class Intrinsics(Strict):
    """Pinhole intrinsics of the colour camera, in pixels."""

    width: int = Field(gt=0, description="Image width [px].")
    height: int = Field(gt=0, description="Image height [px].")
    fx: FiniteFloat = Field(gt=0, description="Focal length along u [px].")
    fy: FiniteFloat = Field(gt=0, description="Focal length along v [px].")
    cx: FiniteFloat = Field(description="Principal point u [px].")
    cy: FiniteFloat = Field(description="Principal point v [px].")
    distortion_model: str = Field(default="plumb_bob", description="ROS distortion model name.")
    distortion: list[FiniteFloat] = Field(default_factory=list, description="Distortion coefficients D.")


class Camera(Strict):
    """The head camera the demonstration was recorded with."""

    frame_id: str = Field(description="Optical frame id in the recording (x right, y down, z forward).")
    intrinsics: Intrinsics
    T_robot_camera: Pose = Field(description="Camera optical frame in the robot (pelvis) frame.")


ArucoDictionary = Literal[
    "DICT_4X4_50",
    "DICT_4X4_100",
    "DICT_4X4_250",
    "DICT_5X5_50",
    "DICT_5X5_100",
    "DICT_6X6_50",
    "DICT_6X6_250",
    "DICT_ARUCO_ORIGINAL",
    "DICT_APRILTAG_36h11",
]


class Marker(Strict):
    """A square fiducial marker fixed on an object."""

    dictionary: ArucoDictionary = Field(description="OpenCV ArUco dictionary name.")
    marker_id: int = Field(ge=0, description="Marker id within the dictionary.")
    size_m: FiniteFloat = Field(gt=0, description="Side length of the black square [m].")
    T_object_marker: Pose = Field(
        description="Marker frame (OpenCV: z out of the marker) in the object frame."
    )


class ArucoPerception(Strict):
    """The object is perceived through ArUco markers (PnP on their corners)."""

    kind: Literal["aruco"] = "aruco"
    markers: list[Marker] = Field(min_length=1)


class ExternalPerception(Strict):
    """The object is perceived by a named pose-estimator plugin (e.g. a model-based tracker)."""

    kind: Literal["external"] = "external"
    estimator: Name = Field(description="Plugin name of the pose estimator.")
    model_ref: str = Field(default="", description="Estimator-specific reference (mesh or prompt).")


class SkillObject(Strict):
    """A task object and how praxis perceives it."""

    name: Name
    perception: Annotated[ArucoPerception | ExternalPerception, Field(discriminator="kind")]


class Step(Strict):
    """One step of the task template, and the arm (L, R or both) that performs it."""

    name: Name
    arm: Literal["L", "R", "both"]
