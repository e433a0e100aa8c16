"""Value types of a task definition: steps, geoms, markers, joints, objects, the fixture and a layout.

Every object has its own frame ``object``: origin at the centre of its base (the face it rests on), z up,
x pointing away from the robot in the default layout. Geoms, markers and articulated parts are placed in
that frame. A marker frame follows OpenCV's ArUco convention: origin at the marker centre, z out of the
printed face, x to the right and y up as the marker is seen from the front.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Literal

from praxis_cli.errors import InvalidInputError, UnknownNameError
from praxis_cli.geometry import SE3

Arm = Literal["L", "R", "both"]
GeomShape = Literal["box", "cylinder", "sphere", "capsule"]
JointKind = Literal["slide", "hinge"]


@dataclass(frozen=True)
class StepDef:
    """One step of a task, as the paper's appendix lists it.

    Attributes:
        name: the step name, e.g. "pick cup".
        arm: which arm does it: "L", "R" or "both" (the paper's L&R).
    """

    name: str
    arm: Arm


@dataclass(frozen=True)
class GeomDef:
    """One collision-and-visual primitive of an object.

    Attributes:
        shape: MuJoCo primitive type.
        size: MuJoCo half-sizes [m]: box (hx, hy, hz), cylinder/capsule (radius, half-length), sphere (r,).
        T_object_geom: the geom's pose in the object (or part) frame.
        rgba: colour, each in [0, 1].
        collide: False for purely visual geoms.
    """

    shape: GeomShape
    size: tuple[float, ...]
    T_object_geom: SE3
    rgba: tuple[float, float, float, float] = (0.8, 0.8, 0.8, 1.0)
    collide: bool = True


@dataclass(frozen=True)
class MarkerDef:
    """An ArUco marker printed on an object.

    Attributes:
        dictionary: OpenCV predefined dictionary name, e.g. "DICT_4X4_50".
        marker_id: the marker's id in that dictionary.
        size_m: side of the black square (the length ArUco pose estimation expects) [m]; the printed
            patch adds a white quiet zone of one cell on each side.
        T_object_marker: the marker frame (OpenCV convention) in the object frame.
    """

    dictionary: str
    marker_id: int
    size_m: float
    T_object_marker: SE3


@dataclass(frozen=True)
class JointDef:
    """A 1-DoF joint between an object and one of its parts.

    Attributes:
        kind: "slide" [m] or "hinge" [rad].
        axis: (3,) joint axis in the part frame.
        range: (lower, upper) limits [m or rad].
        damping: viscous damping [N s/m or N m s/rad].
        stiffness: spring stiffness toward ``springref`` [N/m or N m/rad]; 0 for no spring.
        springref: the spring's rest position [m or rad].
    """

    kind: JointKind
    axis: tuple[float, float, float]
    range: tuple[float, float]
    damping: float
    stiffness: float = 0.0
    springref: float = 0.0


@dataclass(frozen=True)
class PartDef:
    """A moving part of an object (a drawer, a button), a child body with one joint.

    The MuJoCo body is named ``<object>_<part>`` and its joint ``<object>_<part>_joint``.

    Attributes:
        name: the part name, e.g. "drawer" or "button".
        T_object_part: the part frame (joint at zero) in the object frame.
        joint: the joint that moves the part.
        geoms: the part's geoms, posed in the part frame.
        mass_kg: the part's mass [kg].
        friction: sliding friction coefficient of its geoms.
    """

    name: str
    T_object_part: SE3
    joint: JointDef
    geoms: tuple[GeomDef, ...]
    mass_kg: float
    friction: float = 0.8


@dataclass(frozen=True)
class LiquidDef:
    """Liquid modelled as small free spheres inside a container object.

    The spheres are MuJoCo bodies ``<object>_liquid_<ii>``, not objects of the task: a kinematic
    replay carries them with their container.

    Attributes:
        count: number of spheres.
        radius_m: sphere radius [m].
        mass_kg: mass of one sphere [kg].
        inner_radius_m: free radius of the container's cavity [m], for the initial packing.
        base_height_m: height of the cavity floor in the object frame [m].
    """

    count: int
    radius_m: float
    mass_kg: float
    inner_radius_m: float
    base_height_m: float


@dataclass(frozen=True)
class ObjectDef:
    """A rigid object of a task, with its markers and optional parts and liquid.

    Attributes:
        name: object name, also the MuJoCo body name.
        description: what the real object is, e.g. "paper cup".
        geoms: the object's geoms in its frame.
        mass_kg: the object's mass without parts and liquid [kg].
        friction: sliding friction coefficient of its geoms.
        markers: its ArUco markers.
        fixed: True for objects welded where the layout puts them (cabinet, rack).
        parts: articulated child bodies.
        liquid: liquid spheres it contains, or None.
        grasps: named wrist poses ``T_object_wrist`` a demonstration uses to hold or drive it.
        rests_on: the object this one starts on or in (the lid on its box, the pipette in its rack); a
            random layout carries it with that object.
        round_about_z: True for objects whose shape is round about their z axis (a cup, a bottle): their spin
            about it means nothing to a grasp (only the marker turns).
    """

    name: str
    description: str
    geoms: tuple[GeomDef, ...]
    mass_kg: float
    friction: float
    markers: tuple[MarkerDef, ...]
    fixed: bool = False
    parts: tuple[PartDef, ...] = ()
    liquid: LiquidDef | None = None
    grasps: Mapping[str, SE3] = field(default_factory=lambda: MappingProxyType({}))
    rests_on: str | None = None
    round_about_z: bool = False

    def __post_init__(self) -> None:
        object.__setattr__(self, "grasps", MappingProxyType(dict(self.grasps)))

    def joint_names(self) -> tuple[str, ...]:
        """The MuJoCo names of the joints of this object's parts."""
        return tuple(f"{self.name}_{p.name}_joint" for p in self.parts)

    def grasp(self, name: str) -> SE3:
        """The wrist pose ``T_object_wrist`` of the named grasp.

        Raises:
            UnknownNameError: if the object has no such grasp.
        """
        if name not in self.grasps:
            raise UnknownNameError(f"grasp of {self.name}", name, self.grasps)
        return self.grasps[name]


@dataclass(frozen=True)
class Layout:
    """Initial object poses of a task in the robot frame.

    Attributes:
        poses: object name -> ``T_robot_object``.
    """

    poses: Mapping[str, SE3]

    def __post_init__(self) -> None:
        object.__setattr__(self, "poses", MappingProxyType(dict(self.poses)))

    def __getitem__(self, name: str) -> SE3:
        """``T_robot_object`` of the named object."""
        if name not in self.poses:
            raise UnknownNameError("object", name, self.poses)
        return self.poses[name]


@dataclass(frozen=True)
class TaskDefinition:
    """One of the paper's five tasks: its steps, objects, fixture and default layout.

    Attributes:
        name: identifier, e.g. "hand_over".
        title: the paper's name, e.g. "Hand Over".
        steps: the step list of the paper's appendix, in order.
        objects: the loose and articulated objects.
        fixture: the table (markers included); it never moves.
        T_robot_fixture: the fixture frame (table top centre, z up) in the robot frame.
        default_poses: object name -> default ``T_robot_object``.
    """

    name: str
    title: str
    steps: tuple[StepDef, ...]
    objects: tuple[ObjectDef, ...]
    fixture: ObjectDef
    T_robot_fixture: SE3
    default_poses: Mapping[str, SE3]

    def __post_init__(self) -> None:
        object.__setattr__(self, "default_poses", MappingProxyType(dict(self.default_poses)))
        names = {o.name for o in self.objects}
        if names != set(self.default_poses):
            raise InvalidInputError(
                f"task {self.name} default poses name {sorted(self.default_poses)}, expected {sorted(names)}"
            )

    def default_layout(self) -> Layout:
        """The objects' default initial poses."""
        return Layout(self.default_poses)

    def object(self, name: str) -> ObjectDef:
        """The named object (the fixture included).

        Raises:
            UnknownNameError: if the task has no such object.
        """
        for obj in (*self.objects, self.fixture):
            if obj.name == name:
                return obj
        raise UnknownNameError("object", name, [o.name for o in (*self.objects, self.fixture)])

    def all_markers(self) -> tuple[tuple[str, MarkerDef], ...]:
        """Every (object name, marker) of the task, the fixture's included."""
        return tuple((o.name, m) for o in (*self.objects, self.fixture) for m in o.markers)
