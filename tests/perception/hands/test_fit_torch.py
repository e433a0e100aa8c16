"""The torch solver of the hand fit (``FitOptions(solver="torch")``): derivatives, solve, recovery, determinism."""

from __future__ import annotations

import numpy as np
import pytest

from praxis_cli.geometry import Side
from praxis_cli.perception.hands import fit_solver
from praxis_cli.perception.hands.fit import ClipObservations, fit_hand
from praxis_cli.perception.hands.skeleton_batch import bone_directions as numpy_directions
from praxis_cli.perception.hands.track import FitOptions
from tests.perception.hands.clips import INTRINSICS, make_clip, problem_and_state, rotation_error_deg

torch = pytest.importorskip("torch")
from praxis_cli.perception.hands import block_solve, fit_torch  # noqa: E402
from praxis_cli.perception.hands import fit_torch_model as model  # noqa: E402
from praxis_cli.perception.hands import fit_torch_system as system  # noqa: E402
from praxis_cli.perception.hands.skeleton_torch import bone_directions  # noqa: E402

TORCH = FitOptions(solver="torch")


@pytest.mark.parametrize("left", [False, True])
def test_torch_skeleton_is_the_numpy_skeleton(left: bool) -> None:
    angles = np.random.default_rng(1).uniform(-0.5, 1.6, (9, 11))
    expected, _ = numpy_directions(angles, left=left, derivative=False)
    np.testing.assert_allclose(bone_directions(torch.tensor(angles), left=left).numpy(), expected, atol=1e-14)


@pytest.mark.parametrize("n", [11, 12])
def test_the_autograd_gradient_matches_finite_differences_of_the_cost(n: int) -> None:
    problem, state, rng = problem_and_state(n)
    tp, ts = model.TorchProblem.of(problem), model.TorchState.of(state)
    _, gradient, bones_gradient = system.linearise(tp, ts)
    d_frames, d_bones = rng.normal(size=(n, 17)), rng.normal(size=20)

    def along(h: float) -> float:
        moved = fit_torch._moved(ts, torch.tensor(h * d_frames), torch.tensor(h * d_bones))
        return model.cost(tp, moved)

    numeric = (along(1e-6) - along(-1e-6)) / 2e-6
    analytic = np.sum(gradient.numpy().reshape(-1, 17)[:n] * d_frames) + bones_gradient.numpy() @ d_bones
    assert analytic == pytest.approx(numeric, rel=1e-5)


def test_the_normal_equations_are_the_numpy_solvers() -> None:
    n = 13
    problem, state, _ = problem_and_state(n, occlusion=True)
    expected, cost = fit_solver.linearise(problem, state)
    tp, ts = model.TorchProblem.of(problem), model.TorchState.of(state)
    assert model.cost(tp, ts) == pytest.approx(cost, rel=1e-12)
    matrix, gradient, bones_gradient = system.linearise(tp, ts)
    scale = np.abs(expected.diagonal).max()
    D, U = matrix.diagonal.numpy(), matrix.upper.numpy()
    np.testing.assert_allclose(D[:, :17, :17], expected.diagonal[0::2], atol=1e-12 * scale)
    np.testing.assert_allclose(D[:6, :17, 17:], expected.next1[0::2], atol=1e-12 * scale)
    np.testing.assert_allclose(U[:, 17:, :17], expected.next1[1::2], atol=1e-12 * scale)
    np.testing.assert_allclose(U[:, :17, :17], expected.next2[0::2][: len(U)], atol=1e-12 * scale)
    np.testing.assert_allclose(matrix.border.numpy().reshape(-1, 17, 20)[:n], expected.frame_bones, atol=1e-12 * scale)
    np.testing.assert_allclose(matrix.corner.numpy(), expected.bones, atol=1e-12 * scale)
    np.testing.assert_allclose(gradient.numpy().reshape(-1, 17)[:n], expected.gradient, atol=1e-12 * scale)
    np.testing.assert_allclose(bones_gradient.numpy(), expected.bones_gradient, atol=1e-12 * scale)


@pytest.mark.parametrize("blocks", [1, 2, 5, 8])
def test_block_cyclic_reduction_solves_the_bordered_system(blocks: int) -> None:
    rng = np.random.default_rng(blocks)
    m, k = 4, 3
    size = blocks * m + k
    A = _bordered_tridiagonal(rng, blocks, m, k)
    rhs = rng.normal(size=size)
    t = torch.tensor
    matrix = block_solve.BlockTridiagonal(
        t(np.stack([A[j * m : j * m + m, j * m : j * m + m] for j in range(blocks)])),
        t(np.array([A[j * m : j * m + m, j * m + m : j * m + 2 * m] for j in range(blocks - 1)]).reshape(-1, m, m)),
        t(A[: blocks * m, -k:].reshape(blocks, m, k)),
        t(A[-k:, -k:]),
    )
    x, y = block_solve.solve(matrix, t(rhs[:-k].reshape(blocks, m)), t(rhs[-k:]))
    np.testing.assert_allclose(np.concatenate([x.numpy().ravel(), y.numpy()]), np.linalg.solve(A, rhs), atol=1e-9)
    assert block_solve.solve(matrix.damped(-1e6, 0.0), t(rhs[:-k].reshape(blocks, m)), t(rhs[-k:])) is None


def _bordered_tridiagonal(rng, blocks: int, m: int, k: int) -> np.ndarray:
    """A random symmetric positive definite block-tridiagonal matrix with a dense border."""
    size = blocks * m + k
    near = np.abs(np.subtract.outer(np.arange(size) // m, np.arange(size) // m)) <= 1
    near[-k:, :] = near[:, -k:] = True
    factor = np.tril(rng.normal(size=(size, size))) * near
    return factor @ factor.T * near + size * np.eye(size)


@pytest.mark.parametrize("side", list(Side))
def test_the_torch_fit_recovers_a_known_trajectory(side: Side) -> None:
    clip = make_clip(90, side, seed=2, gap=(45, 50))
    result = fit_hand(ClipObservations.stack(clip.observations), INTRINSICS, side, TORCH, dt_s=clip.dt_s)
    seen = np.array([o is not None for o in clip.observations])
    position = np.linalg.norm(result.T_camera_wrist[seen, :3, 3] - clip.T_camera_wrist[seen, :3, 3], axis=1)
    rotation = rotation_error_deg(result.T_camera_wrist[seen, :3, :3], clip.T_camera_wrist[seen, :3, :3])
    assert np.median(position) < 0.004 and np.percentile(position, 95) < 0.012
    assert np.median(rotation) < 3.0 and np.percentile(rotation, 95) < 8.0
    assert np.median(np.abs(result.angles_deg[seen] - clip.angles_deg[seen])) < 3.0
    assert np.max(np.abs(result.bone_lengths_m - clip.bones_m)) < 0.004


def test_the_torch_fit_is_deterministic_and_follows_the_numpy_one() -> None:
    clip = make_clip(40, Side.RIGHT, seed=3)
    obs = ClipObservations.stack(clip.observations)
    a, b = (fit_hand(obs, INTRINSICS, Side.RIGHT, TORCH, dt_s=clip.dt_s) for _ in range(2))
    assert np.array_equal(a.T_camera_wrist, b.T_camera_wrist) and np.array_equal(a.angles_deg, b.angles_deg)
    assert np.array_equal(a.bone_lengths_m, b.bone_lengths_m)
    reference = fit_hand(obs, INTRINSICS, Side.RIGHT, FitOptions(solver="numpy"), dt_s=clip.dt_s)
    assert np.max(np.abs(a.T_camera_wrist[:, :3, 3] - reference.T_camera_wrist[:, :3, 3])) < 1e-3


def test_torch_levenberg_marquardt_never_raises_the_cost() -> None:
    problem, state, _ = problem_and_state(12, Side.RIGHT, occlusion=True)
    tp = model.TorchProblem.of(problem)
    costs = [model.cost(tp, model.TorchState.of(state))]
    for _ in range(4):
        state = fit_torch.solve(problem, state, iterations=1)
        costs.append(model.cost(tp, model.TorchState.of(state)))
    assert all(b <= a for a, b in zip(costs, costs[1:], strict=False)) and costs[-1] < 0.5 * costs[0]
