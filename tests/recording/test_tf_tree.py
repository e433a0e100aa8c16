from __future__ import annotations

import numpy as np
import pytest

from praxis_cli.errors import RecordingError
from praxis_cli.geometry import SE3
from praxis_cli.recording.tf_tree import TransformTree
from praxis_cli.recording.types import StaticTransform


def _edge(parent, child, pose: SE3) -> StaticTransform:
    return StaticTransform(parent, child, pose.as_matrix())


def test_path_composes_down_and_up_the_tree():
    rng = np.random.default_rng(3)
    poses = [SE3.exp(rng.normal(size=6)) for _ in range(3)]
    tree = TransformTree(
        [
            _edge("pelvis", "torso", poses[0]),
            _edge("torso", "head", poses[1]),
            _edge("torso", "arm", poses[2]),
        ]
    )
    np.testing.assert_allclose(tree.lookup("pelvis", "head"), (poses[0] @ poses[1]).as_matrix(), atol=1e-12)
    np.testing.assert_allclose(
        tree.lookup("arm", "head"), (poses[2].inverse() @ poses[1]).as_matrix(), atol=1e-12
    )
    np.testing.assert_allclose(tree.lookup("head", "head"), np.eye(4))


def test_a_later_edge_for_the_same_child_replaces_the_earlier():
    tree = TransformTree([_edge("a", "b", SE3.from_translation([1, 0, 0]))])
    tree.add(_edge("a", "b", SE3.from_translation([2, 0, 0])))
    assert tree.lookup("a", "b")[0, 3] == 2.0


def test_missing_path_lists_frames():
    tree = TransformTree([_edge("camera_link", "camera_color_frame", SE3.identity())])
    with pytest.raises(RecordingError, match=r"frames found: camera_color_frame, camera_link\)"):
        tree.lookup("pelvis", "camera_color_frame")
