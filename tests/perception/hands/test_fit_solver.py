from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from praxis_cli.geometry import Side
from praxis_cli.perception.hands import fit, fit_solver
from praxis_cli.perception.hands.skeleton import bone_lengths
from praxis_cli.perception.hands.track import FitOptions
from tests.perception.hands.clips import INTRINSICS, make_clip

N = 12


def _problem_and_state(side: Side = Side.LEFT, *, occlusion: bool = False):
    clip = make_clip(N, side, seed=2, outlier_rate=0.0)
    obs = fit.ClipObservations.stack(clip.observations)
    bones0 = bone_lengths(0.18)
    problem = fit.build_problem(obs, INTRINSICS, side, FitOptions(detector_offsets=True), bones0, 1 / 30)
    if not occlusion:  # the gate is held fixed in a linearisation: switch it off to compare derivatives
        problem = dataclasses.replace(problem, occlusion_margin_m=10.0)
    R0, t0, a0 = fit.initial_state(obs, side, bones0)
    rng = np.random.default_rng(0)
    state = fit_solver.State(
        R0, t0 + 0.003 * rng.normal(size=t0.shape), np.deg2rad(a0) + 0.05 * rng.normal(size=a0.shape),
        0.02 * rng.normal(size=20),
    )  # fmt: skip
    return problem, state, rng


def _cost_along(problem, state, d_frames, d_bones, h: float) -> float:
    return fit_solver.cost(problem, fit_solver._moved(state, h * d_frames, h * d_bones))


def test_the_gradient_matches_finite_differences_of_the_cost() -> None:
    problem, state, rng = _problem_and_state()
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

    problem, state, _ = _problem_and_state()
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
    problem, state, _ = _problem_and_state(Side.RIGHT, occlusion=True)
    costs = [fit_solver.cost(problem, state)]
    for _ in range(4):
        state = fit_solver.solve(problem, state, iterations=1)
        costs.append(fit_solver.cost(problem, state))
    assert all(b <= a for a, b in zip(costs, costs[1:], strict=False)) and costs[-1] < 0.5 * costs[0]
