"""Oracle object perception: simulator ground truth with configurable noise and dropouts (fast runs, evaluation)."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass

import numpy as np

from praxis_cli.geometry import SE3, SO3
from praxis_cli.perception.objects.base import ObjectEstimate, RateGate


@dataclass(frozen=True)
class OracleConfig:
    """Noise model of the oracle.

    Attributes:
        rate_hz: Observation rate [Hz] (the paper's cameras run at 25 Hz).
        position_noise_m: Standard deviation of the position noise per axis [m].
        rotation_noise_rad: Standard deviation of the rotation noise per axis (rotation vector) [rad].
        dropout: Probability that an object is missing from one observation.
        seed: Seed of the noise.
    """

    rate_hz: float = 25.0
    position_noise_m: float = 0.002
    rotation_noise_rad: float = 0.01
    dropout: float = 0.0
    seed: int = 0

    def as_dict(self) -> dict[str, object]:
        """The parameters as a JSON-ready dict."""
        return asdict(self)


class OracleEstimator:
    """Object poses from a ground-truth source, perturbed per :class:`OracleConfig`.

    Args:
        truth: Returns ``T_robot_object`` of every task object now (e.g. a simulator's ``object_poses``).
        config: Rate, noise and dropouts.
        objects: Only report these objects (None: all the source returns).
    """

    name = "oracle"

    def __init__(
        self,
        truth: Callable[[], Mapping[str, SE3]],
        config: OracleConfig = OracleConfig(),
        objects: tuple[str, ...] | None = None,
    ) -> None:
        self.truth, self.config, self.objects = truth, config, objects
        self._rng = np.random.default_rng(config.seed)
        self._gate = RateGate(config.rate_hz)
        self._estimate = ObjectEstimate(float("-inf"))

    def reset(self) -> None:
        """Forget the estimates; the next call observes."""
        self._gate.reset()
        self._estimate = ObjectEstimate(float("-inf"))

    def estimate(self, t_s: float) -> ObjectEstimate:
        """A new noisy observation when due, else the cached estimate (``fresh=False``)."""
        if not self._gate.due(t_s):
            return ObjectEstimate(self._estimate.t_s, self._estimate.poses, self._estimate.stamps, fresh=False)
        seen = {name: self._perturb(T) for name, T in self.truth().items() if self._keeps(name)}
        self._estimate = self._estimate.merged(seen, t_s)
        return self._estimate

    def _keeps(self, name: str) -> bool:
        if self.objects is not None and name not in self.objects:
            return False
        return not (self.config.dropout > 0 and self._rng.random() < self.config.dropout)

    def _perturb(self, T: SE3) -> SE3:
        c = self.config
        if c.position_noise_m == 0 and c.rotation_noise_rad == 0:
            return T
        dR = SO3.exp(self._rng.normal(0.0, c.rotation_noise_rad, 3))
        dp = self._rng.normal(0.0, c.position_noise_m, 3)
        return SE3.from_rotation_translation(T.rotation @ dR, T.translation + dp)


__all__ = ["OracleConfig", "OracleEstimator"]
