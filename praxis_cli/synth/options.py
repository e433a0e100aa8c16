"""Options of one synthetic demonstration, validated at construction."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from praxis_cli.errors import InvalidInputError, UnknownNameError
from praxis_cli.synth.camera import MAX_FPS
from praxis_cli.synth.hand_bodies import SKIN_TONES
from praxis_cli.synth.lighting import LIGHTING_PRESETS


@dataclass(frozen=True)
class SynthOptions:
    """How to render one demonstration.

    Attributes:
        seed: Seed of every random draw (layout, depth noise).
        hand_length_m: Wrist-to-middle-fingertip length of the demonstrator's hands [m].
        skin_tone: One of :data:`~praxis_cli.synth.hand_bodies.SKIN_TONES`.
        lighting: One of :data:`~praxis_cli.synth.lighting.LIGHTING_PRESETS`.
        speed: Motion speed multiplier (2.0 = twice as fast, half the duration).
        width: Image width [px] (<= 1280).
        height: Image height [px] (<= 720).
        fps: Frame rate [1/s] (<= 30).
        fov_scale: Focal length multiplier relative to the D435i's (1.0 = 605 px at 640 wide).
        noise: Apply the D435-like depth noise model.
        layout: ``"default"`` (the task's layout) or ``"random"`` (``random_layout`` with ``seed``).
        raw: Write raw ``Image`` messages instead of JPEG colour + compressedDepth.
        jpeg_quality: JPEG quality 1..100 of the colour stream.
        max_duration_s: Stop after this long [s] (None: the whole demonstration).
        lens_blur: Gaussian lens blur of the colour image, sigma [px] per 320 px of image width (the same
            softness at every resolution); 0 = the renderer's sharp image.
    """

    seed: int = 0
    hand_length_m: float = 0.185
    skin_tone: str = "medium"
    lighting: str = "studio"
    speed: float = 1.0
    width: int = 640
    height: int = 480
    fps: float = 15.0
    fov_scale: float = 1.0
    noise: bool = False
    layout: Literal["default", "random"] = "default"
    raw: bool = False
    jpeg_quality: int = 90
    max_duration_s: float | None = None
    lens_blur: float = 1.0

    def __post_init__(self) -> None:
        if self.skin_tone not in SKIN_TONES:
            raise UnknownNameError("skin tone", self.skin_tone, SKIN_TONES)
        if self.lighting not in LIGHTING_PRESETS:
            raise UnknownNameError("lighting", self.lighting, LIGHTING_PRESETS)
        if self.layout not in ("default", "random"):
            raise UnknownNameError("layout", str(self.layout), ("default", "random"))
        _check_range("speed", self.speed, 0.25, 4.0)
        _check_range("fps", self.fps, 1.0, MAX_FPS)
        _check_range("jpeg quality", self.jpeg_quality, 1, 100)
        _check_range("hand length [m]", self.hand_length_m, 0.12, 0.25)
        _check_range("lens blur [px per 320 px]", self.lens_blur, 0.0, 4.0)
        if self.max_duration_s is not None:
            _check_range("max duration [s]", self.max_duration_s, 0.0, 600.0)
        if self.seed < 0:
            raise InvalidInputError(f"seed {self.seed}, expected >= 0")


def _check_range(name: str, value: float, low: float, high: float) -> None:
    if not low <= value <= high:
        raise InvalidInputError(f"{name} {value}, expected {low}..{high}")
