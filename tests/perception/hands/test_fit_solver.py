from __future__ import annotations

import numpy as np
import pytest

from praxis_cli.geometry import Side
from praxis_cli.perception.hands import fit_solver
from tests.perception.hands.clips import problem_and_state

N = 12


def _cost_along(problem, state, d_frames, d_bones, h: float) -> float:
    return fit_solver.cost(problem, fit_solver._moved(state, h * d_frames, h * d_bones))


def test_the_gradient_matches_finite_differences_of_the_cost() -> None:
    problem, state, rng = problem_and_state(N)
    system, cost = fit_solver.linearise(problem, state)
    assert cost == pytest.approx(fit_solver.cost(problem, state))
    d_frames, d_bones = rng.normal(size=(N, 17)), rng.normal(size=20)
    h = 1e-6
    numeric = (
        _cost_along(problem, state, d_frames, d_bones, h) - _cost_along(problem, state, d_frames, d_bones, -h)
    ) / (2 * h)
    analytic = np.sum(system.gradient * d_frames) + system.bones_gradient @ d_bones
    assert analytic == pytest.approx(numeric, rel=1e-5)


def test_the_band_dense_matrix_is_the_assembled_normal_matrix() -> None:
    import mujoco

    problem, state, _ = problem_and_state(N)
    system, _ = fit_solver.linearise(problem, state)
    total = 17 * N + 20
    dense = np.zeros((total, total))
    mujoco.mju_band2Dense(dense, fit_solver._band_dense(system), total, fit_solver._BAND, 20, True)
    expected = np.zeros((total, total))
    for f in range(N):
        expected[17 * f : 17 * f + 17, 17 * f : 17 * f + 17] = system.diagonal[f]
        expected[17 * f : 17 * f + 17, 17 * N :] = system.frame_bones[f]
        for offset, blocks in ((1, system.next1), (2, system.next2)):
            if f + offset < N:
                expected[17 * f : 17 * f + 17, 17 * (f + offset) : 17 * (f + offset) + 17] = blocks[f]
    expected[17 * N :, 17 * N :] = system.bones
    expected = np.triu(expected) + np.triu(expected, 1).T
    np.testing.assert_allclose(dense, expected, atol=1e-9 * np.abs(expected).max())


def test_levenberg_marquardt_never_raises_the_cost() -> None:
    problem, state, _ = problem_and_state(N, Side.RIGHT, occlusion=True)
    costs = [fit_solver.cost(problem, state)]
    for _ in range(4):
        state = fit_solver.solve(problem, state, iterations=1)
        costs.append(fit_solver.cost(problem, state))
    assert all(b <= a for a, b in zip(costs, costs[1:], strict=False)) and costs[-1] < 0.5 * costs[0]
