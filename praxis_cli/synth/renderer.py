"""Headless MuJoCo rendering of a demonstration: task scene + mocap hands + head camera.

Kinematic only: per frame the hands' mocap bodies, the loose objects' free joints and the hand-driven
joints are set, then ``mj_forward`` places everything; no physics is stepped. ``mujoco`` is imported
lazily; headless machines use EGL (``praxis_cli.headless``, applied when praxis is imported).
"""

from __future__ import annotations

import numpy as np

from praxis_cli.geometry import Side
from praxis_cli.synth import camera as cam
from praxis_cli.synth.frames import FrameState
from praxis_cli.synth.hand_bodies import SKIN_TONES, add_hand, place_hand, quat_wxyz_from_matrix
from praxis_cli.synth.hand_skeleton import HandModel
from praxis_cli.synth.lighting import add_lighting

CAMERA_NAME = "praxis_head_camera"
_FAR_M = 8.0


def add_demo_elements(spec, sides, model: HandModel, intrinsics, *, skin_tone: str, lighting: str) -> dict:
    """Add hands, lights and the head camera to a task scene spec.

    Args:
        spec: ``mujoco.MjSpec`` of the task scene (modified in place).
        sides: The sides in the demonstration.
        model: Hand bone lengths.
        intrinsics: Colour intrinsics of the camera.
        skin_tone: Key of :data:`SKIN_TONES`.
        lighting: Key of ``LIGHTING_PRESETS``.

    Returns:
        Side -> the hand's body names.
    """
    spec.visual.global_.offwidth = max(int(spec.visual.global_.offwidth), intrinsics.width)
    spec.visual.global_.offheight = max(int(spec.visual.global_.offheight), intrinsics.height)
    add_lighting(spec, lighting)
    cam.add_camera(spec, CAMERA_NAME, cam.T_world_robot() @ cam.T_robot_camera(), intrinsics)
    return {Side(s): add_hand(spec, model, Side(s).value, skin_rgb=SKIN_TONES[skin_tone]) for s in sides}


class DemoRenderer:
    """Renders frames of one scene; use as a context manager.

    Args:
        spec: Scene spec with the demo elements added (:func:`add_demo_elements`).
        hands: Side -> hand bodies, as returned by :func:`add_demo_elements`.
        model: Hand bone lengths.
        intrinsics: Colour intrinsics (image size).
    """

    def __init__(self, spec, hands: dict, model: HandModel, intrinsics) -> None:
        self._spec, self._hands, self._model, self._intrinsics = spec, hands, model, intrinsics
        self._mj = None

    def __enter__(self) -> DemoRenderer:
        import mujoco

        model = self._spec.compile()
        model.vis.map.zfar = _FAR_M / max(model.stat.extent, 1e-6)
        model.vis.map.znear = 0.02 / max(model.stat.extent, 1e-6)
        data = mujoco.MjData(model)
        renderer = mujoco.Renderer(model, self._intrinsics.height, self._intrinsics.width)
        self._mj = (mujoco, model, data, renderer)
        return self

    def __exit__(self, *exc: object) -> None:
        if self._mj is not None:
            self._mj[3].close()
            self._mj = None

    def render(self, state: FrameState) -> tuple[np.ndarray, np.ndarray]:
        """RGB (H, W, 3) uint8 and depth (H, W) float32 along the optical axis [m] of one frame."""
        mujoco, model, data, renderer = self._mj
        self._place(state)
        mujoco.mj_forward(model, data)
        renderer.disable_depth_rendering()
        renderer.update_scene(data, camera=CAMERA_NAME)
        rgb = renderer.render().copy()
        renderer.enable_depth_rendering()
        renderer.update_scene(data, camera=CAMERA_NAME)
        depth = renderer.render().copy()
        renderer.disable_depth_rendering()
        return rgb, depth

    def owner_image(self) -> np.ndarray:
        """(H, W) int: per pixel, the index of the hand seen there (order of ``hands``), -1 = not a hand.

        Renders a segmentation pass of the scene as placed by the last :meth:`render` call.
        """
        mujoco, model, data, renderer = self._mj
        renderer.enable_segmentation_rendering()
        renderer.update_scene(data, camera=CAMERA_NAME)
        segmentation = renderer.render()
        renderer.disable_segmentation_rendering()
        owner = np.full(model.ngeom + 1, -1, dtype=np.int64)
        for k, bodies in enumerate(self._hands.values()):
            names = {bodies.wrist, bodies.forearm, *bodies.bones}
            for g in range(model.ngeom):
                if model.body(model.geom_bodyid[g]).name in names:
                    owner[g] = k
        geom_ids = np.where(segmentation[..., 1] == mujoco.mjtObj.mjOBJ_GEOM, segmentation[..., 0], model.ngeom)
        return owner[geom_ids]

    def _place(self, state: FrameState) -> None:
        _, model, data, _ = self._mj
        T_world_robot = cam.T_world_robot()
        for side, bodies in self._hands.items():
            hand = state.hands[side]
            place_hand(model, data, bodies, self._model, T_world_robot @ hand.T_robot_wrist, hand.angles_deg,
                       T_world_robot)
        for name, T_robot_object in state.objects.items():
            _place_free_body(model, data, name, T_world_robot @ T_robot_object)
        for name, value in state.joints.items():
            data.qpos[model.joint(name).qposadr[0]] = value


def _place_free_body(model, data, name: str, T_world_body: np.ndarray) -> None:
    """Set the free joint of body ``name`` (if it has one) to a world pose."""
    import mujoco

    try:
        body = model.body(name)
    except KeyError:
        return
    if body.jntnum[0] < 1 or model.jnt_type[body.jntadr[0]] != mujoco.mjtJoint.mjJNT_FREE:
        return
    adr = model.jnt_qposadr[body.jntadr[0]]
    data.qpos[adr : adr + 3] = T_world_body[:3, 3]
    data.qpos[adr + 3 : adr + 7] = quat_wxyz_from_matrix(T_world_body[:3, :3])


def hand_sides(script) -> tuple[Side, ...]:
    """Sides present in a demo script, left first."""
    return tuple(s for s in (Side.LEFT, Side.RIGHT) if s in script.hands)


def plain_table_scene():
    """A bare scene (floor, light grey table 0.75 m high in front of the robot) for hand-only renders."""
    import mujoco

    spec = mujoco.MjSpec()
    spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[3, 3, 0.1], rgba=[0.35, 0.35, 0.37, 1])
    spec.worldbody.add_geom(name="table", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.3, 0.5, 0.02],
                            pos=[0.55, 0.0, 0.73], rgba=[0.75, 0.76, 0.78, 1])
    return spec
