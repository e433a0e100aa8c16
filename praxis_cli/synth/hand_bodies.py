"""The rendered hand: mocap bodies with skin-coloured convex pieces, added to a MuJoCo scene.

Each hand is one wrist body (palm slab, knuckles), a forearm body (bare forearm to the elbow) and one
body per bone (tapered phalanx, PIP knuckle, nail on the distal one, thenar bulge on the thumb
metacarpal). All are mocap bodies placed per frame from the skeleton; their geoms have
``contype = conaffinity = 0`` so they never collide with the scene. ``mujoco`` is imported lazily.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from praxis_cli.synth import hand_mesh
from praxis_cli.synth.hand_skeleton import (
    CHAIN_START,
    SHOULDER_IN_ROBOT,
    HandModel,
    elbow_position,
    skeleton_in_hand,
)

# Rendered bones as (parent, child) landmarks: three per chain, thumb first (MediaPipe order).
RENDERED_BONES = tuple((s + k, s + k + 1) for s in CHAIN_START.values() for k in range(3))

SKIN_TONES = {
    "light": (0.93, 0.76, 0.66),
    "medium": (0.84, 0.63, 0.49),
    "tan": (0.71, 0.51, 0.37),
    "brown": (0.53, 0.36, 0.25),
    "dark": (0.36, 0.24, 0.17),
}


@dataclass(frozen=True)
class HandBodies:
    """Names of one hand's mocap bodies.

    Attributes:
        side: ``"left"`` or ``"right"``.
        wrist: The wrist body (pose = the wrist frame).
        forearm: The forearm body (origin at the wrist, -x toward the elbow).
        bones: One body per entry of :data:`RENDERED_BONES`, same order (pose = segment frame).
    """

    side: str
    wrist: str
    forearm: str
    bones: tuple[str, ...]


def _add_materials(spec, prefix: str, skin_rgb) -> None:
    skin = np.asarray(skin_rgb, dtype=np.float64)
    nail = 0.45 * skin + 0.55 * np.array([0.98, 0.86, 0.84])
    palmar = 0.55 * skin + 0.45 * np.array([0.97, 0.76, 0.72])  # palms and finger pads are lighter
    for name, rgb, specular, shininess in (
        ("skin", skin, 0.08, 0.1),
        ("palmar", palmar, 0.15, 0.25),
        ("nail", nail, 0.7, 0.9),
    ):
        material = spec.add_material(name=f"{prefix}{name}")
        material.rgba = [*rgb, 1.0]
        material.specular, material.shininess, material.reflectance = specular, shininess, 0.0


def _add_two_tone(spec, body, name: str, points: np.ndarray, dorsal_axis: np.ndarray, prefix: str) -> None:
    """A convex piece split at its mid plane: dorsal half in skin, palmar half in the lighter palm tone."""
    height = points @ dorsal_axis
    flat = points - np.outer(height, dorsal_axis)
    _add_hull(spec, body, f"{name}_dorsal", np.vstack([points[height >= 0], flat]), f"{prefix}skin")
    _add_hull(spec, body, f"{name}_palmar", np.vstack([points[height <= 0], flat]), f"{prefix}palmar")


def _add_hull(spec, body, name: str, points: np.ndarray, material: str) -> None:
    import mujoco

    mesh = spec.add_mesh(name=name)
    mesh.uservert = np.asarray(points, dtype=np.float64).ravel().tolist()
    mesh.smoothnormal = True
    _no_contact(body.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_MESH, meshname=name, material=material))


def _add_ellipsoid(body, name: str, center, radii, material: str) -> None:
    import mujoco

    geom = body.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_ELLIPSOID, size=list(radii), pos=list(center))
    geom.material = material
    _no_contact(geom)


def _no_contact(geom) -> None:
    geom.contype, geom.conaffinity, geom.group = 0, 0, 1


def add_hand(spec, model: HandModel, side: str, *, skin_rgb=SKIN_TONES["medium"]) -> HandBodies:
    """Add one hand's mocap bodies and geoms to a MuJoCo spec.

    Args:
        spec: ``mujoco.MjSpec`` to extend (modified in place).
        model: Bone lengths.
        side: ``"left"`` or ``"right"``.
        skin_rgb: Skin colour, linear RGB in 0..1.

    Returns:
        The names of the bodies to place per frame with :func:`place_hand`.
    """
    prefix = f"{side}_hand_"
    _add_materials(spec, prefix, skin_rgb)
    mirror = np.array([1.0, -1.0 if side == "left" else 1.0, 1.0])
    wrist = spec.worldbody.add_body(name=f"{prefix}wrist", mocap=True)
    _add_two_tone(spec, wrist, f"{prefix}palm", hand_mesh.palm_points(model) * mirror, np.array([0, 0, -1.0]), prefix)
    forearm = spec.worldbody.add_body(name=f"{prefix}forearm", mocap=True)
    _add_hull(spec, forearm, f"{prefix}forearm_skin", hand_mesh.forearm_points(model), f"{prefix}skin")
    bones = tuple(_add_bone(spec, model, prefix, chain, k, mirror[1]) for chain in CHAIN_START for k in range(3))
    for k, (center, radius) in enumerate(hand_mesh.knuckle_spheres(model)):
        _add_ellipsoid(wrist, f"{prefix}knuckle{k}", center * mirror, (radius, radius, 0.8 * radius), f"{prefix}skin")
    return HandBodies(side=side, wrist=wrist.name, forearm=forearm.name, bones=bones)


def _add_bone(spec, model: HandModel, prefix: str, chain: str, k: int, y_sign: float) -> str:
    body = spec.worldbody.add_body(name=f"{prefix}{chain}{k}", mocap=True)
    length = model.lengths[chain][k]
    r0, r1 = hand_mesh.segment_radii(model, chain, k)
    skin = f"{prefix}skin"
    points = hand_mesh.segment_points(length, r0, r1, is_tip=k == 2)
    _add_two_tone(spec, body, f"{body.name}_skin", points, np.array([1.0, 0, 0]), prefix)
    if chain == "thumb" and k == 0:
        center, radii = hand_mesh.thenar_geometry(model)
        _add_ellipsoid(body, f"{body.name}_thenar", center * (1.0, y_sign, 1.0), radii, skin)
    if k == 0 and chain != "thumb":  # the PIP knuckle: a low dorsal ridge over the joint
        _add_ellipsoid(body, f"{body.name}_knuckle", (0.35 * r1, 0.0, length), (0.75 * r1, 0.95 * r1, 0.9 * r1), skin)
    if k == 2:
        center, radii = hand_mesh.nail_geometry(length, r1)
        _add_ellipsoid(body, f"{body.name}_nail", center, radii, f"{prefix}nail")
    return body.name


def bone_frames(model: HandModel, side: str, T_world_wrist: np.ndarray, angles_deg) -> np.ndarray:
    """World poses of every rendered bone body, (15, 4, 4) [m]: origin at the parent joint, z along the bone.

    Args:
        model: Bone lengths.
        side: ``"left"`` or ``"right"``.
        T_world_wrist: (4, 4) wrist pose in the MuJoCo world [m].
        angles_deg: (11,) Revo2-equivalent angles [deg].
    """
    points, dorsal = skeleton_in_hand(model, angles_deg, left=side == "left")
    frames = np.zeros((len(RENDERED_BONES), 4, 4))
    for b, (parent, child) in enumerate(RENDERED_BONES):
        z = points[child] - points[parent]
        z /= np.linalg.norm(z)
        x = dorsal[child] - z * (dorsal[child] @ z)
        x /= np.linalg.norm(x)
        frames[b, :3, :3] = np.column_stack([x, np.cross(z, x), z])
        frames[b, :3, 3] = points[parent]
        frames[b, 3, 3] = 1.0
    return np.einsum("ij,bjk->bik", T_world_wrist, frames)


def forearm_frame(side: str, T_world_wrist: np.ndarray, T_world_robot: np.ndarray) -> np.ndarray:
    """(4, 4) forearm pose: origin at the wrist, -x toward the demonstrator's elbow, z near the palm normal.

    Args:
        side: ``"left"`` or ``"right"``.
        T_world_wrist: (4, 4) wrist pose in the world [m].
        T_world_robot: (4, 4) robot (demonstrator body) frame in the world [m].
    """
    sign = 1.0 if side == "left" else -1.0
    shoulder = T_world_robot[:3, :3] @ (np.array(SHOULDER_IN_ROBOT) * (1.0, sign, 1.0)) + T_world_robot[:3, 3]
    wrist = T_world_wrist[:3, 3]
    elbow = elbow_position(shoulder, wrist, T_world_robot[:3, 1] * sign)
    x = wrist - elbow
    x /= np.linalg.norm(x)
    z = T_world_wrist[:3, 2] - x * (T_world_wrist[:3, 2] @ x)
    z = z / np.linalg.norm(z) if np.linalg.norm(z) > 1e-6 else np.cross(x, T_world_wrist[:3, 1])
    frame = np.eye(4)
    frame[:3, :3] = np.column_stack([x, np.cross(z, x), z])
    frame[:3, 3] = wrist
    return frame


def place_hand(mj_model, mj_data, bodies: HandBodies, model: HandModel, T_world_wrist, angles_deg,
               T_world_robot: np.ndarray) -> None:
    """Set the mocap poses of one hand (call ``mj_forward`` afterwards).

    Args:
        mj_model: Compiled ``mujoco.MjModel``.
        mj_data: Its ``mujoco.MjData`` (modified in place).
        bodies: The hand's body names.
        model: Bone lengths.
        T_world_wrist: (4, 4) wrist pose in the MuJoCo world [m].
        angles_deg: (11,) Revo2-equivalent angles [deg].
        T_world_robot: (4, 4) demonstrator body frame in the world (where the forearm comes from) [m].
    """
    poses = [np.asarray(T_world_wrist, dtype=np.float64)]
    poses.append(forearm_frame(bodies.side, poses[0], T_world_robot))
    poses += list(bone_frames(model, bodies.side, poses[0], angles_deg))
    for name, pose in zip((bodies.wrist, bodies.forearm, *bodies.bones), poses, strict=True):
        mocap_id = mj_model.body_mocapid[mj_model.body(name).id]
        mj_data.mocap_pos[mocap_id] = pose[:3, 3]
        mj_data.mocap_quat[mocap_id] = quat_wxyz_from_matrix(pose[:3, :3])


def quat_wxyz_from_matrix(rotation: np.ndarray) -> np.ndarray:
    """(4,) unit quaternion wxyz (w >= 0) of a (3, 3) rotation matrix."""
    import mujoco

    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, np.ascontiguousarray(rotation, dtype=np.float64).ravel())
    return quat if quat[0] >= 0 else -quat
