import numpy as np

from praxis_cli.synth.depth import RMS_PER_M2, d435_noise, depth_to_mm, edge_mask


def test_metres_become_millimetres_and_out_of_range_becomes_zero():
    depth = np.array([[0.5, 1.2344, 0.1], [7.0, np.nan, np.inf]])
    assert depth_to_mm(depth).tolist() == [[500, 1234, 0], [0, 0, 0]]
    assert depth_to_mm(depth).dtype == np.uint16


def test_noise_grows_with_the_square_of_the_range():
    rng = np.random.default_rng(0)
    for z in (0.5, 2.0):
        noisy = d435_noise(np.full((200, 200), z), rng)
        sigma = np.nanstd(noisy)
        assert abs(sigma - RMS_PER_M2 * z**2) < 0.1 * RMS_PER_M2 * z**2


def test_holes_appear_at_depth_edges():
    depth = np.full((50, 50), 0.6)
    depth[:, 25:] = 1.5
    assert edge_mask(depth)[:, 24:26].all() and not edge_mask(depth)[:, :20].any()
    noisy = d435_noise(depth, np.random.default_rng(1))
    assert np.isnan(noisy[:, 24:26]).mean() > 0.4 and np.isnan(noisy[:, :20]).mean() < 0.01


def test_noise_is_seeded():
    depth = np.full((20, 20), 1.0)
    a, b = (d435_noise(depth, np.random.default_rng(7)) for _ in range(2))
    assert np.array_equal(a, b, equal_nan=True)
