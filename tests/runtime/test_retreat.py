"""The opened hand's next targets: the demonstrated back-off from where it let go, else straight away."""

import numpy as np

from praxis_cli.geometry import SE3
from praxis_cli.runtime.attempt import Release
from praxis_cli.runtime.retreat import release_relative, retreats
from praxis_cli.schema import Keyframe, Pose


def _random_pose(rng: np.random.Generator) -> SE3:
    return SE3.exp(np.concatenate([rng.uniform(-0.3, 0.3, 3), rng.uniform(-1.5, 1.5, 3)]))


def test_after_letting_go_the_hand_moves_as_demonstrated_from_where_it_opened():
    """The release-relative target is the demonstrated motion since the opening, in the EE frame, applied to
    the measured pose there: it is the measured pose at the opening keyframe and keeps every demonstrated
    displacement's length and its direction relative to the hand."""
    rng = np.random.default_rng(11)
    for _ in range(20):
        W_open, W_kf, T_open = _random_pose(rng), _random_pose(rng), _random_pose(rng)
        kf_open, released = _kf_at(W_open), Release("cup", T_open, W_open, "hand over", _random_pose(rng))
        assert release_relative(kf_open, released).distance_to(T_open)[0] < 1e-12
        target = release_relative(_kf_at(W_kf), released)
        moved_demo, turned_demo = W_kf.distance_to(W_open)
        moved, turned = target.distance_to(T_open)
        assert abs(moved - moved_demo) < 1e-9 and abs(turned - turned_demo) < 1e-9
        local_demo = W_open.rotation.inverse() @ (W_kf.translation - W_open.translation)
        local = T_open.rotation.inverse() @ (target.translation - T_open.translation)
        assert np.allclose(local, local_demo, atol=1e-9)


def test_the_retreats_move_level_away_from_the_object_the_second_never_toward_the_body():
    """The fallback back-offs keep the opened hand's rotation and height and move it horizontally away from
    where the object was let go of, as far as the demonstrated motion since the opening; the second does not
    move toward the body (robot -x), and with nothing of that direction left it goes straight up."""
    rng = np.random.default_rng(12)
    for _ in range(50):
        W_open, W_kf, T_open, T_object = (_random_pose(rng) for _ in range(4))
        released = Release("cup", T_open, W_open, "hand over", T_object)
        found = retreats(_kf_at(W_kf), released)
        assert len(found) == 2
        for target in found:
            step = target.translation - T_open.translation
            assert abs(np.linalg.norm(step) - W_kf.distance_to(W_open)[0]) < 1e-9 and abs(step[2]) < 1e-12
            assert target.rotation.angle_to(T_open.rotation) < 1e-12
            before = np.linalg.norm((T_open.translation - T_object.translation)[:2])
            assert np.linalg.norm((target.translation - T_object.translation)[:2]) > before
        assert found[1].translation[0] >= T_open.translation[0]
        away = (T_open.translation - T_object.translation)[:2]
        step = (found[0].translation - T_open.translation)[:2]
        assert abs(away[0] * step[1] - away[1] * step[0]) < 1e-9  # along the object's axis-to-EE direction
    T_open = SE3.from_translation((0.3, 0.0, 0.2))
    behind = Release("cup", T_open, SE3.identity(), "hand over", SE3.from_translation((0.4, 0.0, 0.1)))
    up = retreats(_kf_at(SE3.from_translation((0.0, 0.0, 0.05))), behind)[1]
    assert np.allclose(up.translation, (0.3, 0.0, 0.25))


def _kf_at(T_robot_ee: SE3) -> Keyframe:
    return Keyframe(t_s=0.0, frame_index=0, step="hand over", interaction="motion",
                    T_robot_ee=Pose.from_se3(T_robot_ee), reference_object="cup",
                    T_object_ee=Pose.from_se3(SE3.identity()), object_poses={}, hand_angles_deg=[0.0] * 11,
                    motor_commands=[0] * 6, ik=None, verification=None)
