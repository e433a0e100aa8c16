"""Levenberg-Marquardt over a whole clip: the hand model's poses, angles and bone lengths (numpy only).

Unknowns: per frame a rotation increment (3, right-multiplied), the wrist position (3) and the 11 angles;
once per clip the log bone lengths (20). Residuals (see :mod:`.fit`): per landmark the 2D reprojection and
the 3D point (Huber, by iteratively reweighted least squares, gated by occlusion), per frame the second
differences of position, rotation matrix and angles, and the bone, hand-size and joint-limit priors.

The normal equations are block-tridiagonal once the frames are paired (the second differences couple a
frame with its two neighbours on each side) plus a dense border for the bone lengths, which the solve
removes by a Schur complement: a few batched solves per iteration, whatever the clip's length. Each step is
accepted only if it lowers the cost (the damping grows otherwise). Deterministic: no random numbers.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from praxis_cli.perception.hands.skeleton_batch import PATH, bone_directions, rotation_exp, skew

N_FRAME = 17  # rotation increment, position, angles
_ROT, _POS, _ANG = slice(0, 3), slice(3, 6), slice(6, 17)
_DAMPING = (1e-2, 1e-7, 1e6)  # initial, smallest, largest LM damping (relative to the diagonal)
_BAND = 2 * N_FRAME + 3  # band width of the normal equations (see _band_dense)


@dataclass(frozen=True)
class Problem:
    """The data and weights of one fit (T frames).

    Attributes:
        px: (T, 21, 2) detected keypoints [px]; pixel_weight (T, 21) their weights (0 = unseen).
        points: (T, 21, 3) lifted 3D points [m]; point_weight (T, 21) their weights (0 = unknown).
        intrinsics: (fx, fy, cx, cy) [px].
        left: Mirror-image hand.
        bones0: (20,) bone lengths [m] at zero log deviation.
        pixel_sigma_px, depth_sigma_m: Huber scales of the data terms.
        smooth_sigma: (position [m], rotation, angle [rad]) second-difference scales per frame.
        bone_sigma, size_sigma, log_size0: Bone-shape and hand-size prior spreads, and the log hand size
            relative to the prior at zero deviation.
        prior_frames: Number of frames the shape and size priors count for (the detected frames).
        limits_rad: (11, 2) soft angle limits [rad]; limit_sigma_rad their scale.
        occlusion_margin_m, occlusion_scale_m: The occlusion gate (see :func:`visibility`).
        detector_offset: (21, 3) where the detector puts each keypoint relative to the joint, in the
            hand's wrist frame [m] (already mirrored for a left hand); the data terms compare the keypoints
            with joint + offset.
    """

    px: np.ndarray
    pixel_weight: np.ndarray
    points: np.ndarray
    point_weight: np.ndarray
    intrinsics: tuple[float, float, float, float]
    left: bool
    bones0: np.ndarray
    pixel_sigma_px: float
    depth_sigma_m: float
    smooth_sigma: tuple[float, float, float]
    bone_sigma: float
    size_sigma: float
    log_size0: float
    prior_frames: float
    limits_rad: np.ndarray
    limit_sigma_rad: float
    occlusion_margin_m: float
    occlusion_scale_m: float
    detector_offset: np.ndarray


@dataclass(frozen=True)
class State:
    """Rotations R (T, 3, 3), positions t (T, 3) [m], angles (T, 11) [rad], log bone deviations (20,)."""

    R: np.ndarray
    t: np.ndarray
    angles: np.ndarray
    log_bones: np.ndarray

    def bones(self, problem: Problem) -> np.ndarray:
        """(20,) bone lengths [m]."""
        return problem.bones0 * np.exp(self.log_bones)


def landmarks(problem: Problem, state: State, *, derivative: bool = False):
    """The model's keypoints as the detector sees them (joints + detector offset).

    Returns:
        Camera-frame keypoints (T, 21, 3) [m], the same in the wrist frame, and the bone directions with (if
        ``derivative``) their derivatives in the angles (:func:`.skeleton_batch.bone_directions`).
    """
    directions, derivative = bone_directions(state.angles, left=problem.left, derivative=derivative)
    local = PATH @ (state.bones(problem)[:, None] * directions) + problem.detector_offset
    return np.einsum("tij,tnj->tni", state.R, local) + state.t[:, None], local, (directions, derivative)


def joints(problem: Problem, state: State) -> np.ndarray:
    """(T, 21, 3) camera-frame joint centres [m] (the model's landmarks, without the detector offset)."""
    points, _, _ = landmarks(problem, state)
    return points - np.einsum("tij,nj->tni", state.R, problem.detector_offset)


def visibility(problem: Problem, points: np.ndarray) -> np.ndarray:
    """(T, 21) 0..1: ~0 where the model joint lies far behind the measured surface (hidden by an occluder)."""
    behind = (points[..., 2] - problem.points[..., 2] - problem.occlusion_margin_m) * (problem.point_weight > 0)
    return 1.0 / (1.0 + (np.maximum(behind, 0.0) / problem.occlusion_scale_m) ** 2)


def _huber(e2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Huber cost and IRLS weight of squared normalised residual norms."""
    e = np.sqrt(e2)
    return np.where(e < 1.0, 0.5 * e2, e - 0.5), np.where(e < 1.0, 1.0, 1.0 / np.maximum(e, 1e-12))


def _residuals(problem: Problem, points: np.ndarray):
    """Normalised 2D (T, 21, 2) and 3D (T, 21, 3) residuals, their weights (T, 21) and the data cost."""
    fx, fy, cx, cy = problem.intrinsics
    z = np.maximum(points[..., 2], 0.01)
    proj = np.stack([fx * points[..., 0] / z + cx, fy * points[..., 1] / z + cy], axis=-1)
    r2d = (proj - problem.px) / problem.pixel_sigma_px
    r3d = (points - problem.points) / problem.depth_sigma_m
    seen = visibility(problem, points)
    cost2d, irls2d = _huber(np.sum(r2d * r2d, axis=-1))
    cost3d, irls3d = _huber(np.sum(r3d * r3d, axis=-1))
    w2d, w3d = problem.pixel_weight * (0.2 + 0.8 * seen), problem.point_weight * seen
    cost = float(np.sum(w2d * cost2d) + np.sum(w3d * cost3d))
    return r2d, r3d, w2d * irls2d, w3d * irls3d, cost


def _second_differences(state: State, problem: Problem) -> np.ndarray:
    """(T, 23) per-frame smoothed quantities, each over its sigma: position, angles, rotation matrix."""
    s_pos, s_rot, s_ang = problem.smooth_sigma
    n = len(state.t)
    return np.concatenate([state.t / s_pos, state.angles / s_ang, state.R.reshape(n, 9) / s_rot], axis=1)


def _limit_excess(problem: Problem, angles: np.ndarray) -> np.ndarray:
    return np.maximum(angles - problem.limits_rad[:, 1], 0.0) - np.maximum(problem.limits_rad[:, 0] - angles, 0.0)


def _prior_cost(problem: Problem, state: State) -> float:
    b = state.log_bones
    shape, size = b - b.mean(), problem.log_size0 + b.mean()
    bones = np.sum(shape**2) / problem.bone_sigma**2 + size**2 / problem.size_sigma**2
    limits = np.sum(_limit_excess(problem, state.angles) ** 2) / problem.limit_sigma_rad**2
    return 0.5 * (problem.prior_frames * bones + limits)


def cost(problem: Problem, state: State) -> float:
    """The total cost of ``state`` (data + smoothness + priors)."""
    points, _, _ = landmarks(problem, state)
    y = _second_differences(state, problem)
    d2 = y[2:] - 2.0 * y[1:-1] + y[:-2]
    return _residuals(problem, points)[4] + 0.5 * float(np.sum(d2 * d2)) + _prior_cost(problem, state)


# -- the linearised problem ---------------------------------------------------------------------------------
@dataclass(frozen=True)
class _System:
    """Gauss-Newton normal equations of one linearisation.

    Per-frame blocks (T, 17, 17), couplings to frame +1 (T - 1, 17, 17) and +2 (T - 2, 17, 17), gradient
    (T, 17), frame-bone blocks (T, 17, 20), bone block (20, 20), bone gradient (20,).
    """

    diagonal: np.ndarray
    next1: np.ndarray
    next2: np.ndarray
    gradient: np.ndarray
    frame_bones: np.ndarray
    bones: np.ndarray
    bones_gradient: np.ndarray


def _frame_jacobian(problem: Problem, state: State, points: np.ndarray, derivative: np.ndarray) -> np.ndarray:
    """(T, 21, 3, 17) d camera points / d frame unknowns (rotation increment, position, angles)."""
    n, R = len(state.t), state.R
    jac = np.zeros((n, 21, 3, N_FRAME))
    arm = points - state.t[:, None]  # R q: the landmark relative to the wrist, camera axes
    for k in range(3):  # right increment: d(R exp(w) q)/dw_k = R (e_k x q) = (R e_k) x (R q)
        jac[..., k] = np.cross(R[:, None, :, k], arm)
    jac[..., _POS] = np.eye(3)
    rotated = R @ np.swapaxes(derivative, 1, 2).reshape(n, 3, 20 * 11)  # bone direction derivatives, camera
    rotated = np.swapaxes(rotated.reshape(n, 3, 20, 11), 1, 2).reshape(n, 20, 33)
    jac[..., _ANG] = ((PATH * state.bones(problem)) @ rotated).reshape(n, 21, 3, 11)
    return jac


def _point_precision(problem: Problem, points: np.ndarray, r2d, r3d, w2d, w3d):
    """Per landmark, the data terms as a quadratic in its camera point.

    Returns:
        Precision (T, 21, 3, 3) and gradient (T, 21, 3).
    """
    proj = _projection_jacobian(problem, points)
    proj_t = np.swapaxes(proj, 2, 3)
    inverse_var = w3d / problem.depth_sigma_m**2
    precision = w2d[..., None, None] * (proj_t @ proj) + inverse_var[..., None, None] * np.eye(3)
    gradient = w2d[..., None] * (proj_t @ r2d[..., None])[..., 0] + (w3d / problem.depth_sigma_m)[..., None] * r3d
    return precision, gradient


def _chain_tails(values: np.ndarray) -> np.ndarray:
    """(T, 20, ...) per bone, the sum of ``values`` (T, 21, ...) over the landmarks the bone moves."""
    tails = values[:, 1:].reshape(len(values), 5, 4, *values.shape[2:])  # a copy: landmark 0 dropped
    for k in (2, 1, 0):
        tails[:, :, k] += tails[:, :, k + 1]
    return tails.reshape(len(values), 20, *values.shape[2:])


def _bone_terms(precision, gradient, precision_jac, bone_vectors):
    """Frame-bone blocks (T, 17, 20), the bone block (20, 20) and bone gradient (20,).

    A bone's log length moves the landmarks after it on its chain by its camera-frame vector (T, 20, 3).
    """
    frame_bones = np.einsum("tbjk,tbj->tkb", _chain_tails(precision_jac), bone_vectors)
    bones_gradient = np.einsum("tbj,tbj->b", _chain_tails(gradient), bone_vectors)
    tails = _chain_tails(precision) @ bone_vectors[..., None]  # (T, 20, 3, 1): C_l v_l
    v = bone_vectors.reshape(-1, 5, 4, 3)
    cross = np.einsum("tcki,tcli->ckl", v, tails[..., 0].reshape(-1, 5, 4, 3))  # v_k . C_l v_l
    upper = np.triu(cross)
    blocks = upper + np.swapaxes(np.triu(cross, 1), 1, 2)
    bones = np.zeros((20, 20))
    for c in range(5):
        bones[4 * c : 4 * c + 4, 4 * c : 4 * c + 4] = blocks[c]
    return frame_bones, bones, bones_gradient


def _projection_jacobian(problem: Problem, points: np.ndarray) -> np.ndarray:
    """(T, 21, 2, 3) d normalised pixel / d camera point."""
    fx, fy, _, _ = problem.intrinsics
    z = np.maximum(points[..., 2], 0.01)
    out = np.zeros((*points.shape[:2], 2, 3))
    out[..., 0, 0], out[..., 0, 2] = fx / z, -fx * points[..., 0] / z**2
    out[..., 1, 1], out[..., 1, 2] = fy / z, -fy * points[..., 1] / z**2
    return out / problem.pixel_sigma_px


def _data_system(problem: Problem, state: State):
    """Data terms' normal-equation pieces and cost."""
    points, local, (directions, derivative) = landmarks(problem, state, derivative=True)
    r2d, r3d, w2d, w3d, data_cost = _residuals(problem, points)
    precision, gradient = _point_precision(problem, points, r2d, r3d, w2d, w3d)
    jac = _frame_jacobian(problem, state, points, derivative)
    precision_jac = precision @ jac
    n = len(points)
    rows = np.swapaxes(jac.reshape(n, 63, N_FRAME), 1, 2)
    frame = rows @ precision_jac.reshape(n, 63, N_FRAME)
    frame_gradient = (rows @ gradient.reshape(n, 63, 1))[..., 0]
    bone_vectors = (directions * state.bones(problem)[:, None]) @ np.swapaxes(state.R, 1, 2)
    return (frame, frame_gradient, *_bone_terms(precision, gradient, precision_jac, bone_vectors), data_cost)


def _smoothness_system(problem: Problem, state: State):
    """Second-difference terms: per-frame blocks, couplings to +1 and +2 frames, gradient, cost."""
    n = len(state.t)
    s_pos, s_rot, s_ang = problem.smooth_sigma
    y = _second_differences(state, problem)
    G = np.zeros((n, 23, N_FRAME))  # d y_g / d frame g's unknowns
    G[:, 0:3, _POS] = np.eye(3) / s_pos
    G[:, 3:14, _ANG] = np.eye(11) / s_ang
    G[:, 14:23, _ROT] = np.stack([(state.R @ skew(e)).reshape(n, 9) for e in np.eye(3)], axis=-1) / s_rot
    d2 = y[2:] - 2.0 * y[1:-1] + y[:-2]  # centres 1 .. T-2
    s = np.zeros_like(y)
    s[:-2] += d2
    s[1:-1] -= 2.0 * d2
    s[2:] += d2
    centre = np.zeros(n + 2)  # centre[g + 1]: frame g is the centre of a second difference
    centre[2:-2] = 1.0
    w0 = centre[2:] + 4.0 * centre[1:-1] + centre[:-2]
    w1 = -2.0 * (centre[2:-1] + centre[1:-2])
    w2 = centre[2:-2]
    Gt = np.swapaxes(G, 1, 2)
    return (
        w0[:, None, None] * (Gt @ G),
        w1[:, None, None] * (Gt[:-1] @ G[1:]),
        w2[:, None, None] * (Gt[:-2] @ G[2:]),
        (Gt @ s[..., None])[..., 0],
        0.5 * float(np.sum(d2 * d2)),
    )


def _prior_system(problem: Problem, state: State):
    """Bone and size priors (bone block, gradient) and the joint limits (per-frame diagonal, gradient)."""
    b, count = state.log_bones, problem.prior_frames
    mean = np.full((20, 20), 1.0 / 20.0)
    bones = count * ((np.eye(20) - mean) / problem.bone_sigma**2 + mean / (20.0 * problem.size_sigma**2))
    bones_gradient = count * (
        (b - b.mean()) / problem.bone_sigma**2 + (problem.log_size0 + b.mean()) / (20.0 * problem.size_sigma**2)
    )
    excess = _limit_excess(problem, state.angles)
    return bones, bones_gradient, (excess != 0.0) / problem.limit_sigma_rad**2, excess / problem.limit_sigma_rad**2


def linearise(problem: Problem, state: State) -> tuple[_System, float]:
    """The Gauss-Newton normal equations at ``state`` and its cost."""
    H, g, H_fb, H_bb, g_b, data_cost = _data_system(problem, state)
    A0, A1, A2, g_smooth, smooth_cost = _smoothness_system(problem, state)
    P_bb, g_prior, limit_diag, g_limit = _prior_system(problem, state)
    diagonal = H + A0
    diagonal[:, _ANG, _ANG] += limit_diag[:, :, None] * np.eye(11)
    gradient = g + g_smooth
    gradient[:, _ANG] += g_limit
    system = _System(diagonal, A1, A2, gradient, H_fb, H_bb + P_bb, g_b + g_prior)
    return system, data_cost + smooth_cost + _prior_cost(problem, state)


# -- the damped step and the loop ---------------------------------------------------------------------------
def _band_dense(system: _System) -> np.ndarray:
    """The normal-equation matrix in MuJoCo's band-dense layout (``mju_cholFactorBand``).

    Unknown 17 f + i is frame f's unknown i, the 20 bones come last (the dense rows). Band row r holds
    A[r, r - 36 .. r] at 0 .. 36: entry A[17 f + i, 17 g + j] sits at 17 (g - f) + j - i + 36. That is the
    frame's own block, the whole block of the frame before, and of two frames before the entries with
    j >= i - 2: the second differences couple only like unknowns there, so the band holds all of them.
    """
    n, last = len(system.diagonal), _BAND - 1
    band = np.zeros((n, N_FRAME, _BAND))
    for i in range(N_FRAME):
        band[:, i, last - i :] = system.diagonal[:, i, : i + 1]
        band[1:, i, last - N_FRAME - i : last - i] = system.next1[:, :, i]
        first = max(i - 2, 0)
        band[2:, i, first - i + 2 : N_FRAME - i + 2] = system.next2[:, first:, i]
    dense = np.zeros((20, N_FRAME * n + 20))
    dense[:, : N_FRAME * n] = np.moveaxis(system.frame_bones, 2, 0).reshape(20, -1)
    dense[:, N_FRAME * n :] = np.tril(system.bones)
    return np.concatenate([band.ravel(), dense.ravel()])


def _step(system: _System, matrix: np.ndarray, damping: float) -> tuple[np.ndarray, np.ndarray] | None:
    """Damped Gauss-Newton step, per frame (T, 17) and bones (20,); None if the matrix is not positive.

    ``matrix`` is :func:`_band_dense` of ``system``; it is factorised in a copy (band-dense Cholesky).
    """
    import mujoco

    n = len(system.diagonal)
    total = N_FRAME * n + 20
    factor = matrix.copy()
    if mujoco.mju_cholFactorBand(factor, total, _BAND, 20, 1e-9, damping) <= 0.0:
        return None
    step = np.zeros(total)
    gradient = np.concatenate([system.gradient.ravel(), system.bones_gradient])
    mujoco.mju_cholSolveBand(step, factor, -gradient, total, _BAND, 20)
    return step[: N_FRAME * n].reshape(n, N_FRAME), step[N_FRAME * n :]


def _moved(state: State, d_frames: np.ndarray, d_bones: np.ndarray) -> State:
    return State(
        state.R @ rotation_exp(d_frames[:, _ROT]),
        state.t + d_frames[:, _POS],
        state.angles + d_frames[:, _ANG],
        state.log_bones + d_bones,
    )


def solve(problem: Problem, state: State, iterations: int, tolerance: float = 1e-4) -> State:
    """Levenberg-Marquardt from ``state``.

    At most ``iterations`` steps are tried; it stops once a step changes the cost by less than ``tolerance``
    of it (up or down: the occlusion gate and the robust weights make the last digits of the cost jitter).
    """
    damping = _DAMPING[0]
    system, current = linearise(problem, state)
    matrix = _band_dense(system)
    for _ in range(iterations):
        step = _step(system, matrix, damping)
        trial = None if step is None else _moved(state, *step)
        trial_cost = np.inf if trial is None else cost(problem, trial)
        converged = abs(current - trial_cost) < tolerance * current
        if trial_cost < current:
            state, damping = trial, max(damping / 10.0, _DAMPING[1])
        if converged:
            break
        if trial_cost < current:
            system, current = linearise(problem, state)
            matrix = _band_dense(system)
        elif damping >= _DAMPING[2]:
            break
        else:
            damping *= 10.0
    return state
