"""Lighting presets of the rendered scene: the scene's own lights scaled, the headlight, extra lights.

Task scenes bring a top and a fill light; a preset scales their diffuse colour, sets MuJoCo's headlight and
may add directional lights. The default keeps skin from washing out (over-exposed hands are found far less
often by MediaPipe; see docs/SYNTH.md).
"""

from __future__ import annotations

from types import MappingProxyType

# name -> (scale of the scene's lights, headlight ambient, headlight diffuse,
#          extra lights as ((pos (3,), dir (3,), diffuse rgb (3,)), ...) in the world frame).
LIGHTING_PRESETS = MappingProxyType({
    "studio": (0.8, 0.12, 0.22, ()),
    "dim": (0.5, 0.08, 0.12, ()),
    "warm": (0.6, 0.1, 0.15, (((0.6, 0.5, 2.2), (-0.2, -0.2, -1.0), (0.35, 0.25, 0.15)),)),
    "window": (0.4, 0.1, 0.15, (((0.6, 1.8, 1.6), (-0.1, -1.0, -0.5), (0.45, 0.45, 0.5)),)),
})


def add_lighting(spec, preset: str) -> None:
    """Apply a preset to ``spec`` (modified in place): scale its lights, set the headlight, add lights."""
    scale, ambient, diffuse, lights = LIGHTING_PRESETS[preset]
    for light in spec.lights:
        light.diffuse = [scale * c for c in light.diffuse]
    spec.visual.headlight.ambient = [ambient] * 3
    spec.visual.headlight.diffuse = [diffuse] * 3
    for k, (pos, direction, rgb) in enumerate(lights):
        light = spec.worldbody.add_light(name=f"synth_light{k}", pos=list(pos), dir=list(direction))
        light.diffuse, light.castshadow = list(rgb), True
