import numpy as np
import pytest

from praxis_cli.compile.retarget import apply_mimic, h_max_deg, motor_commands
from praxis_cli.robots.revo2 import REVO2_JOINT_NAMES, Revo2LimitSet

# SDK motor order: thumb_proximal, thumb_metacarpal, index, middle, ring, pinky (upper limits, description set).
H_MAX = np.degrees([1.03, 1.57, 1.41, 1.41, 1.41, 1.41])


def _angles(controlled: list[float]) -> np.ndarray:
    a = dict.fromkeys(REVO2_JOINT_NAMES, 0.0)
    for name, v in zip(
        ("thumb_proximal", "thumb_metacarpal", "index_proximal", "middle_proximal", "ring_proximal", "pinky_proximal"),
        controlled,
        strict=True,
    ):
        a[name] = v
    return np.array([a[n] for n in REVO2_JOINT_NAMES])


def test_h_max_is_each_controlled_joints_upper_limit() -> None:
    np.testing.assert_allclose(h_max_deg(Revo2LimitSet.DESCRIPTION), H_MAX)
    np.testing.assert_allclose(
        h_max_deg(Revo2LimitSet.RETARGET), np.degrees([1.0472, 1.5184, 1.4661, 1.4661, 1.4661, 1.4661])
    )


@pytest.mark.parametrize(
    ("fraction", "expected"),
    [
        (0.0, 0),
        (-0.3, 0),
        (1.0, 1000),
        (1.7, 1000),
        (0.5, 500),
        (0.2999, 299),
        (0.0015, 1),
        (0.9999, 999),
    ],
)
def test_motor_command_is_floor_of_1000_times_clipped_ratio(fraction: float, expected: int) -> None:
    m = motor_commands(_angles(list(fraction * H_MAX)))
    assert m.tolist() == [expected] * 6


def test_motor_table_per_joint() -> None:
    # thumb_proximal 30 deg of 59.01 -> 508.3 -> 508; metacarpal 45 of 89.95 -> 500.2 -> 500; index 80.79 -> 1000 ...
    m = motor_commands(_angles([30.0, 45.0, 80.79, 40.0, 0.0, 100.0]))
    assert m.tolist() == [508, 500, 1000, 495, 0, 1000]


def test_mimic_sets_distal_from_proximal() -> None:
    a = apply_mimic(_angles([20.0, 10.0, 40.0, 0.0, 0.0, 0.0]))
    by = dict(zip(REVO2_JOINT_NAMES, a, strict=True))
    assert by["thumb_distal"] == pytest.approx(20.0)
    assert by["index_distal"] == pytest.approx(1.155 * 40.0)
