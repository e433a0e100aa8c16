"""Test-wide settings: headless MuJoCo rendering before anything imports mujoco; reproducible hypothesis in CI."""

import os

from hypothesis import settings

os.environ.setdefault("MUJOCO_GL", "egl")

# In CI (CI=true) hypothesis draws the same examples every run, so a red build is reproducible;
# locally it keeps exploring new ones.
settings.register_profile("ci", derandomize=True, deadline=None, print_blob=True)
settings.register_profile("dev", deadline=None)
settings.load_profile("ci" if os.environ.get("CI") else "dev")
