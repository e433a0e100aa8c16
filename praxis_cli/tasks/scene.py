"""Build a task's MuJoCo scene with MjSpec: floor, light, fixture, objects, parts, liquid, ArUco markers.

Body names are object names; loose objects have a free joint (``<object>_free``), parts are child bodies
``<object>_<part>`` with their joint ``<object>_<part>_joint``, liquid spheres are free bodies
``<object>_liquid_<ii>``. Marker patches are thin visual boxes ``<object>_marker_<id>`` whose +z face
carries the marker texture (texture ``aruco_<dict>_<id>``, generated in memory). ``mujoco`` is imported
lazily, so importing the task definitions does not need it.
"""

from __future__ import annotations

import logging

import numpy as np

from praxis_cli.errors import InvalidInputError
from praxis_cli.geometry import SE3
from praxis_cli.tasks.base import GeomDef, LiquidDef, MarkerDef, ObjectDef, PartDef, TaskDefinition
from praxis_cli.tasks.markers import marker_image, patch_side_m

log = logging.getLogger(__name__)

ROBOT_PELVIS_IN_WORLD = SE3.from_translation((0.0, 0.0, 0.793))
"""The robot frame (G1 pelvis) in the MuJoCo world, in every demo and at the start of every simulation."""

MARKER_THICKNESS_M = 0.001
_MARKER_MASS_KG = 1e-4


def build_scene(task: TaskDefinition, layout, *, with_robot: bool = False):  # noqa: ANN001, ANN201
    """A fresh ``mujoco.MjSpec`` of the task's scene with the objects where ``layout`` puts them.

    Args:
        task: the task definition.
        layout: ``Layout`` with every object's ``T_robot_object`` (and optionally the fixture's pose,
            under the fixture's name; otherwise ``task.T_robot_fixture``).
        with_robot: also attach praxis's G1 + Revo2 model (pelvis at ``ROBOT_PELVIS_IN_WORLD``).

    Returns:
        The uncompiled ``mujoco.MjSpec``; call ``.compile()`` for a model.

    Raises:
        InvalidInputError: if the layout misses an object of the task.
    """
    import mujoco

    missing = sorted({o.name for o in task.objects} - set(layout.poses))
    if missing:
        raise InvalidInputError(f"layout has no pose for {missing}, expected every object of {task.name}")
    spec = mujoco.MjSpec()
    spec.modelname = task.name
    spec.option.timestep = 0.002
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    _add_environment(spec)
    T_robot_fixture = layout.poses.get(task.fixture.name, task.T_robot_fixture)
    _add_object(spec, task.fixture, ROBOT_PELVIS_IN_WORLD @ T_robot_fixture)
    for obj in task.objects:
        _add_object(spec, obj, ROBOT_PELVIS_IN_WORLD @ layout[obj.name])
    if with_robot:
        _attach_robot(spec)
    return spec


def _add_environment(spec) -> None:  # noqa: ANN001
    """Floor with a checker texture, a head light and a fill light."""
    import mujoco

    spec.add_texture(
        name="floor_checker",
        type=mujoco.mjtTexture.mjTEXTURE_2D,
        builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER,
        width=256,
        height=256,
        rgb1=[0.55, 0.55, 0.58],
        rgb2=[0.45, 0.45, 0.48],
    )
    mat = spec.add_material(name="floor", texrepeat=[8, 8])
    mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "floor_checker"
    spec.worldbody.add_geom(
        name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[4.0, 4.0, 0.05], material="floor"
    )
    spec.worldbody.add_light(name="top", pos=[0.4, 0.0, 2.5], dir=[0.0, 0.0, -1.0], diffuse=[0.6, 0.6, 0.6])
    spec.worldbody.add_light(
        name="fill", pos=[-0.5, 0.5, 2.0], dir=[0.5, -0.3, -1.0], diffuse=[0.3, 0.3, 0.3]
    )


def _add_object(spec, obj: ObjectDef, T_world_object: SE3) -> None:  # noqa: ANN001
    """One object body at its world pose, with its geoms, markers, parts and liquid."""
    q, t = T_world_object.as_quat_wxyz_xyz()
    body = spec.worldbody.add_body(name=obj.name, pos=t, quat=q)
    if not obj.fixed:
        body.add_freejoint(name=f"{obj.name}_free")
    _add_geoms(body, obj.name, obj.geoms, obj.mass_kg, obj.friction)
    for m in obj.markers:
        _add_marker(spec, body, obj.name, m)
    for part in obj.parts:
        _add_part(body, obj.name, part)
    if obj.liquid is not None:
        _add_liquid(spec, obj.name, obj.liquid, T_world_object)


def _volume(g: GeomDef) -> float:
    """Volume [m^3] of a primitive from its MuJoCo half-sizes."""
    s = g.size
    if g.shape == "box":
        return 8.0 * s[0] * s[1] * s[2]
    if g.shape == "sphere":
        return 4.0 / 3.0 * np.pi * s[0] ** 3
    if g.shape == "cylinder":
        return np.pi * s[0] ** 2 * 2.0 * s[1]
    return np.pi * s[0] ** 2 * (2.0 * s[1] + 4.0 / 3.0 * s[0])


def _add_geoms(body, owner: str, geoms: tuple[GeomDef, ...], mass_kg: float, friction: float) -> None:  # noqa: ANN001
    """Geoms named ``<owner>_g<k>``, the mass shared in proportion to volume (visual geoms massless)."""
    import mujoco

    kinds = {
        "box": mujoco.mjtGeom.mjGEOM_BOX,
        "cylinder": mujoco.mjtGeom.mjGEOM_CYLINDER,
        "sphere": mujoco.mjtGeom.mjGEOM_SPHERE,
        "capsule": mujoco.mjtGeom.mjGEOM_CAPSULE,
    }
    total = sum(_volume(g) for g in geoms if g.collide)
    for k, g in enumerate(geoms):
        q, t = g.T_object_geom.as_quat_wxyz_xyz()
        geom = body.add_geom(
            name=f"{owner}_g{k}",
            type=kinds[g.shape],
            size=[*g.size, 0, 0][:3],
            pos=t,
            quat=q,
            rgba=list(g.rgba),
            friction=[friction, 0.005, 0.0001],
        )
        geom.mass = mass_kg * _volume(g) / total if g.collide else 0.0
        if not g.collide:
            geom.contype, geom.conaffinity = 0, 0


def _add_marker(spec, body, owner: str, m: MarkerDef) -> None:  # noqa: ANN001
    """A thin visual box whose +z face (at the marker origin) shows the marker with its quiet zone."""
    import mujoco

    tex_name = f"aruco_{m.dictionary}_{m.marker_id}"
    if spec.texture(tex_name) is None:
        img = np.ascontiguousarray(marker_image(m.dictionary, m.marker_id))
        tex = spec.add_texture(
            name=tex_name,
            type=mujoco.mjtTexture.mjTEXTURE_2D,
            width=img.shape[1],
            height=img.shape[0],
            nchannel=3,
        )
        tex.data = img.tobytes()
        mat = spec.add_material(name=tex_name, specular=0.0, shininess=0.0)
        mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = tex_name
    half = patch_side_m(m.dictionary, m.size_m) / 2.0
    T_object_geom = m.T_object_marker @ SE3.from_translation((0.0, 0.0, -MARKER_THICKNESS_M / 2.0))
    q, t = T_object_geom.as_quat_wxyz_xyz()
    geom = body.add_geom(
        name=f"{owner}_marker_{m.marker_id}",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[half, half, MARKER_THICKNESS_M / 2.0],
        pos=t,
        quat=q,
        material=tex_name,
    )
    geom.contype, geom.conaffinity, geom.mass = 0, 0, _MARKER_MASS_KG


def _add_part(parent, owner: str, part: PartDef) -> None:  # noqa: ANN001
    """A child body with its 1-DoF joint (limited, damped, optionally sprung) and geoms."""
    import mujoco

    q, t = part.T_object_part.as_quat_wxyz_xyz()
    body = parent.add_body(name=f"{owner}_{part.name}", pos=t, quat=q)
    j = part.joint
    kind = mujoco.mjtJoint.mjJNT_SLIDE if j.kind == "slide" else mujoco.mjtJoint.mjJNT_HINGE
    joint = body.add_joint(
        name=f"{owner}_{part.name}_joint",
        type=kind,
        axis=list(j.axis),
        range=list(j.range),
        damping=j.damping,
        stiffness=[j.stiffness, 0.0, 0.0],
        springref=j.springref,
        armature=0.001,
    )
    joint.limited = mujoco.mjtLimited.mjLIMITED_TRUE
    _add_geoms(body, f"{owner}_{part.name}", part.geoms, part.mass_kg, part.friction)


def liquid_positions(liquid: LiquidDef) -> np.ndarray:
    """Initial sphere centres (count, 3) [m] in the container's frame: rings stacked from the floor up."""
    r, gap = liquid.radius_m, 1.05 * 2.0 * liquid.radius_m
    ring_r = max(liquid.inner_radius_m - r * 1.1, 0.0)
    per_layer = max(int(2.0 * np.pi * ring_r / gap), 1) + 1
    points = []
    for i in range(liquid.count):
        layer, k = divmod(i, per_layer)
        if k == per_layer - 1:
            xy = (0.0, 0.0)
        else:
            a = 2.0 * np.pi * k / (per_layer - 1) + 0.5 * layer
            xy = (ring_r * np.cos(a), ring_r * np.sin(a))
        points.append((*xy, liquid.base_height_m + r * 1.05 + layer * gap))
    return np.array(points)


def _add_liquid(spec, owner: str, liquid: LiquidDef, T_world_object: SE3) -> None:  # noqa: ANN001
    """Free spheres ``<owner>_liquid_<ii>`` packed inside the container."""
    import mujoco

    for i, p in enumerate(T_world_object @ liquid_positions(liquid)):
        body = spec.worldbody.add_body(name=f"{owner}_liquid_{i:02d}", pos=p)
        body.add_freejoint()
        geom = body.add_geom(
            type=mujoco.mjtGeom.mjGEOM_SPHERE,
            size=[liquid.radius_m, 0, 0],
            rgba=[0.3, 0.55, 0.95, 0.8],
            friction=[0.05, 0.001, 0.0001],
        )
        geom.mass = liquid.mass_kg


def _attach_robot(spec) -> None:  # noqa: ANN001
    """Attach praxis's own G1 + Revo2 MJCF (``praxis_cli/robots/data``); its names get the prefix ``g1/``."""
    import mujoco

    from praxis_cli.robots.files import shipped_mjcf_path

    robot = mujoco.MjSpec.from_file(str(shipped_mjcf_path()))
    frame = spec.worldbody.add_frame()
    spec.attach(robot, frame=frame, prefix="g1/")
    log.debug("attached G1 from %s", shipped_mjcf_path())
