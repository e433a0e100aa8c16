import numpy as np

from praxis_cli.compile.objects import relative_pose
from praxis_cli.geometry import SE3


def test_delta_t_maps_back_to_the_ee_pose() -> None:
    rng = np.random.default_rng(3)
    for _ in range(20):
        T_o, T_a = SE3.exp(rng.normal(size=6)).as_matrix(), SE3.exp(rng.normal(size=6)).as_matrix()
        np.testing.assert_allclose(T_o @ relative_pose(T_o, T_a), T_a, atol=1e-9)
