"""Headless rendering: prefer MuJoCo's EGL backend on machines without a display (stdlib only)."""

from __future__ import annotations

import os


def prefer_egl() -> None:
    """Set ``MUJOCO_GL=egl`` when it is unset and there is no X display.

    MuJoCo reads the variable when it is first imported, so this runs when ``praxis_cli`` is imported
    (before any praxis module imports mujoco). A user's own ``MUJOCO_GL`` always wins.
    """
    if "MUJOCO_GL" not in os.environ and not os.environ.get("DISPLAY") and not os.environ.get("WAYLAND_DISPLAY"):
        os.environ["MUJOCO_GL"] = "egl"
