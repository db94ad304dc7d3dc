"""A planned container motion: pivot path, pitch and the pendulum response, with the exact container pose.

Kinematics handed to the robot (and used by the MuJoCo episode): the planner's x_P(t) and φ(t) are the
pivot displacement along ``direction`` and the pitch of a rigid pendulum hinged at the pivot P, a
height L_P above the free surface. The container origin O (free-surface centre) then follows the EXACT
pendulum kinematics O = P + R(φ) (0, 0, −L_P): it moves back by L_P sin φ and lifts by L_P (1 − cos φ).
The container frame's orientation is R(φ), a rotation by φ about e_z × direction. For methods without
a tray, L_P = 0 and x_P is the container origin itself.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np

from sloshtray.identification.files import atomic_output


@dataclass(frozen=True)
class Trajectory:
    """Samples of a planned move; lengths [m], angles [rad], times [s], derivatives in SI units."""

    t: np.ndarray  # (T,) from 0 to duration + hold
    x_P: np.ndarray  # (T,) pivot displacement along direction, and its derivatives
    xd_P: np.ndarray
    xdd_P: np.ndarray
    xddd_P: np.ndarray
    phi: np.ndarray  # (T,) container pitch about e_z × direction, and its derivatives
    phid: np.ndarray
    phidd: np.ndarray
    phiddd: np.ndarray
    angles: np.ndarray  # (T, N) pendulum angles of the plan's model (linear check, all N pendulums)
    angle_rates: np.ndarray  # (T, N)
    pivot_height: float  # L_P [m]; 0 for methods without a tray
    direction: np.ndarray  # (2,) unit horizontal vector of the move
    duration: float  # end of the move [s]
    hold: float  # settle time appended after the move [s]
    method: str

    @property
    def _axis(self) -> np.ndarray:
        """Unit pitch axis e_z × direction (3,)."""
        return np.array([-self.direction[1], self.direction[0], 0.0])

    def _along(self, horizontal: np.ndarray, vertical: np.ndarray) -> np.ndarray:
        d = np.array([self.direction[0], self.direction[1], 0.0])
        return horizontal[:, None] * d + vertical[:, None] * np.array([0.0, 0.0, 1.0])

    @property
    def origin_acceleration_linear(self) -> np.ndarray:
        """ẍ_O = ẍ_P − L_P φ̈ (T,) [m/s^2]: the linearised origin acceleration along the direction."""
        return self.xdd_P - self.pivot_height * self.phidd

    def container_origin(self) -> np.ndarray:
        """Position (T, 3) [m] of the container origin relative to its start, world z up (exact)."""
        lp, s, c = self.pivot_height, np.sin(self.phi), np.cos(self.phi)
        return self._along(self.x_P - lp * s, lp * (1 - c))

    def container_origin_velocity(self) -> np.ndarray:
        """Velocity (T, 3) [m/s] of the container origin (exact kinematics)."""
        lp, s, c = self.pivot_height, np.sin(self.phi), np.cos(self.phi)
        return self._along(self.xd_P - lp * c * self.phid, lp * s * self.phid)

    def container_origin_acceleration(self) -> np.ndarray:
        """Acceleration (T, 3) [m/s^2] of the container origin (exact kinematics)."""
        lp, s, c = self.pivot_height, np.sin(self.phi), np.cos(self.phi)
        w2 = self.phid**2
        horizontal = self.xdd_P - lp * (c * self.phidd - s * w2)
        return self._along(horizontal, lp * (s * self.phidd + c * w2))

    def container_rotation(self) -> np.ndarray:
        """Orientation (T, 3, 3) of the container frame in the world: rotation by φ about the pitch axis."""
        k = self._axis
        K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
        s, c = np.sin(self.phi)[:, None, None], np.cos(self.phi)[:, None, None]
        return np.eye(3) + s * K + (1 - c) * (K @ K)  # Rodrigues

    def write_csv(self, path: str | os.PathLike[str]) -> None:
        """The DESIGN.md trajectory CSV: t, x_P, xd_P, xdd_P, phi, phid, phidd, phi_1..phi_N."""
        n = self.angles.shape[1]
        header = ["t", "x_P", "xd_P", "xdd_P", "phi", "phid", "phidd"] + [
            f"phi_{i + 1}" for i in range(n)
        ]
        table = np.column_stack(
            [self.t, self.x_P, self.xd_P, self.xdd_P, self.phi, self.phid, self.phidd, self.angles]
        )
        with atomic_output(path) as handle:
            np.savetxt(
                handle, table, delimiter=",", header=",".join(header), comments="", fmt="%.12g"
            )
