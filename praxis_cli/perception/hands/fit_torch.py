"""Levenberg-Marquardt over a whole clip in torch: the hand model's poses, angles and bone lengths.

The default solver of the hand fit (:mod:`.fit`; ``FitOptions(solver="numpy")`` selects :mod:`.fit_solver`,
the same problem and steps with closed-form Jacobians). Unknowns: per frame a rotation increment (3,
right-multiplied), the wrist position (3) and the 11 angles; once per clip the log bone lengths (20). The
model and cost are in :mod:`.fit_torch_model`, the normal equations (Jacobians from autograd, frames paired
into a block-tridiagonal matrix bordered by the bones) in :mod:`.fit_torch_system`, their solve in
:mod:`.block_solve`. Each damped Gauss-Newton step is accepted only if it lowers the cost (the damping grows
otherwise). float64, no random numbers, a fixed most number of steps and a deterministic stop: the same
input gives bit-identical output on one machine (same torch build and thread count).
"""

from __future__ import annotations

import numpy as np
import torch

from praxis_cli.perception.hands import block_solve
from praxis_cli.perception.hands.fit_solver import Problem, State
from praxis_cli.perception.hands.fit_torch_model import N_FRAME, TorchProblem, TorchState, cost
from praxis_cli.perception.hands.fit_torch_system import linearise
from praxis_cli.perception.hands.skeleton_torch import rotation_exp

_DAMPING = (1e-2, 1e-7, 1e6)  # initial, smallest, largest LM damping (relative to the diagonal)
_DIAGONAL_ADD = 1e-9  # added to every diagonal entry besides the damping (as MuJoCo's band Cholesky)


def _moved(state: TorchState, d_frames: torch.Tensor, d_bones: torch.Tensor) -> TorchState:
    return TorchState(
        state.R @ rotation_exp(d_frames[:, :3]),
        state.t + d_frames[:, 3:6],
        state.angles + d_frames[:, 6:],
        state.log_bones + d_bones,
    )


def _step(system, state: TorchState, damping: float) -> TorchState | None:
    """The state moved by the damped Gauss-Newton step; None if the damped matrix is not positive definite."""
    matrix, gradient, bones_gradient = system
    solved = block_solve.solve(matrix.damped(_DIAGONAL_ADD, damping), -gradient, -bones_gradient)
    if solved is None:
        return None
    frames, bones = solved
    return _moved(state, frames.reshape(-1, N_FRAME)[: len(state.t)], bones)


def solve(problem: Problem, start: State, iterations: int, tolerance: float = 1e-4) -> State:
    """Levenberg-Marquardt from ``start`` (the numpy problem and state in, the numpy state out).

    At most ``iterations`` steps are tried; it stops once a step changes the cost by less than ``tolerance``
    of it (up or down: the occlusion gate and the robust weights make the last digits of the cost jitter).
    """
    tp, state = TorchProblem.of(problem), TorchState.of(start)
    damping, current = _DAMPING[0], cost(tp, state)
    system = linearise(tp, state) if iterations > 0 else None
    for _ in range(iterations):
        trial = _step(system, state, damping)
        trial_cost = np.inf if trial is None else cost(tp, trial)
        converged, accepted = abs(current - trial_cost) < tolerance * current, trial_cost < current
        if accepted:
            state, current, damping = trial, trial_cost, max(damping / 10.0, _DAMPING[1])
        if converged:
            break
        if accepted:
            system = linearise(tp, state)
        elif damping >= _DAMPING[2]:
            break
        else:
            damping *= 10.0
    return state.numpy()
