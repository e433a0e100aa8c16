"""Backend test fixtures: headless rendering for the simulator."""

import os

os.environ.setdefault("MUJOCO_GL", "egl")
