"""Sampled signals at new times: the servo reference between IK samples, the plan on the IK's clock."""

from __future__ import annotations

import numpy as np


def resample(t_in: np.ndarray, values: np.ndarray, t_out: np.ndarray) -> np.ndarray:
    """Linear interpolation of (T, k) samples to new times."""
    return np.column_stack([np.interp(t_out, t_in, values[:, j]) for j in range(values.shape[1])])


def resample_rotations(t_in: np.ndarray, rotations: np.ndarray, t_out: np.ndarray) -> np.ndarray:
    """Rotations at new times: elementwise linear interpolation, re-orthonormalised (small steps)."""
    flat = resample(t_in, rotations.reshape(-1, 9), t_out).reshape(-1, 3, 3)
    # The nearest rotation (polar factor) by Newton-Schulz steps X <- X (3I - XᵀX)/2, quadratically
    # convergent; a sample step's deviation from orthogonality is ~(rotation per sample)² ≪ 1.
    for _ in range(3):
        flat = flat @ (1.5 * np.eye(3) - 0.5 * np.swapaxes(flat, 1, 2) @ flat)
    return flat
