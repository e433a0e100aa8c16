"""Symmetric positive definite solves of block-tridiagonal systems with a dense border (torch, float64).

The normal equations of the whole-clip hand fit (:mod:`.fit_torch`): per frame a block of unknowns, the
second differences coupling a frame with the two frames before and after it, and the bone lengths shared by
every frame. Pairing consecutive frames makes the frame part block-tridiagonal; the border (the bones) is
removed by a Schur complement:

    [A  B] [x]   [g]      A: block-tridiagonal (M blocks of m), B: (M m, k) border, C: (k, k)
    [B' C] [y] = [h]      y = (C - B' A^-1 B)^-1 (h - B' A^-1 g),   x = A^-1 (g - B y)

``A^-1`` is applied by block cyclic reduction (odd-even elimination: log2(M) levels of batched Cholesky
solves, whatever the clip's length). Deterministic (no pivoting choices).
"""

from __future__ import annotations

from dataclasses import dataclass

import torch


@dataclass(frozen=True)
class BlockTridiagonal:
    """A symmetric block-tridiagonal matrix with a dense border.

    Attributes:
        diagonal: (M, m, m) diagonal blocks.
        upper: (M - 1, m, m) blocks right of the diagonal (block row j, block column j + 1).
        border: (M, m, k) the coupling of each block with the k border unknowns.
        corner: (k, k) the border block.
    """

    diagonal: torch.Tensor
    upper: torch.Tensor
    border: torch.Tensor
    corner: torch.Tensor

    def damped(self, add: float, scale: float) -> BlockTridiagonal:
        """The matrix with ``add + scale * diagonal entry`` added to every diagonal entry (LM damping)."""
        return BlockTridiagonal(
            _damp(self.diagonal, add, scale), self.upper, self.border, _damp(self.corner, add, scale)
        )


def _damp(blocks: torch.Tensor, add: float, scale: float) -> torch.Tensor:
    diagonal = torch.diagonal(blocks, dim1=-2, dim2=-1)
    return blocks + torch.diag_embed(add + scale * diagonal)


def _cholesky(blocks: torch.Tensor) -> torch.Tensor | None:
    """Batched Cholesky factors of (n, m, m) blocks; None if one is not positive definite."""
    factor, info = torch.linalg.cholesky_ex(blocks)
    return None if bool(torch.any(info != 0)) else factor


def _reduced_solve(diagonal: torch.Tensor, upper: torch.Tensor, rhs: torch.Tensor) -> torch.Tensor | None:
    """A^-1 rhs by block cyclic reduction (odd-even elimination); None if A is not positive definite.

    The odd blocks are eliminated in one batched step, leaving a block-tridiagonal system of the even
    blocks (half as many) that is solved the same way; then the odd blocks are read back. log2(M) levels
    of batched ops. Shapes: diagonal (M, m, m), upper (M - 1, m, m), rhs (M, m, r).
    """
    n = len(diagonal)
    if n == 1:
        factor = _cholesky(diagonal)
        return None if factor is None else torch.cholesky_solve(rhs, factor)
    odd = _cholesky(diagonal[1::2])
    if odd is None:
        return None
    zero = torch.zeros_like(upper[:1])
    left = upper[0::2].mT  # odd block j's coupling to the even block before it (j - 1)
    right = torch.cat([upper[1::2], zero])[: len(odd)]  # ... and to the one after it (j + 1), zero at the end
    m = diagonal.shape[1]
    solved = torch.cholesky_solve(torch.cat([left, right, rhs[1::2]], dim=-1), odd)  # D_j^-1 [L, R, b]
    inv_left, inv_right, inv_rhs = solved[..., :m], solved[..., m : 2 * m], solved[..., 2 * m :]
    evens = (n + 1) // 2
    diagonal_even, rhs_even = diagonal[0::2].clone(), rhs[0::2].clone()
    k = len(odd)
    diagonal_even[:k] -= left.mT @ inv_left  # through the odd block after each even one
    rhs_even[:k] -= left.mT @ inv_rhs
    diagonal_even[1 : k + 1] -= (right.mT @ inv_right)[: evens - 1]  # through the odd block before it
    rhs_even[1 : k + 1] -= (right.mT @ inv_rhs)[: evens - 1]
    upper_even = -(left.mT @ inv_right)[: evens - 1]
    x_even = _reduced_solve(diagonal_even, upper_even, rhs_even)
    if x_even is None:
        return None
    after = torch.cat([x_even[1:], torch.zeros_like(x_even[:1])])[:k]
    x_odd = inv_rhs - inv_left @ x_even[:k] - inv_right @ after
    out = torch.empty_like(rhs)
    out[0::2], out[1::2] = x_even, x_odd
    return out


def solve(matrix: BlockTridiagonal, g: torch.Tensor, h: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor] | None:
    """The solution x (M, m), y (k,) of ``[A B; B' C] [x; y] = [g; h]``; None if not positive definite.

    Shapes: g (M, m), h (k,).
    """
    rhs = torch.cat([g[..., None], matrix.border], dim=-1)  # (M, m, 1 + k)
    solved = _reduced_solve(matrix.diagonal, matrix.upper, rhs)  # A^-1 [g, B]
    if solved is None:
        return None
    a_inv_g, a_inv_b = solved[..., 0], solved[..., 1:]
    schur = matrix.corner - torch.einsum("jmk,jml->kl", matrix.border, a_inv_b)
    schur_factor = _cholesky(schur[None])
    if schur_factor is None:
        return None
    right = h - torch.einsum("jmk,jm->k", matrix.border, a_inv_g)
    y = torch.cholesky_solve(right[:, None], schur_factor[0])[:, 0]
    return a_inv_g - a_inv_b @ y, y
