"""Hand and arm sides."""

from __future__ import annotations

import enum


class Side(enum.StrEnum):
    """A hand or arm of the robot or of the demonstrator: ``left`` or ``right``."""

    LEFT = "left"
    RIGHT = "right"

    @property
    def other(self) -> Side:
        """The opposite side."""
        return Side.RIGHT if self is Side.LEFT else Side.LEFT

    @property
    def letter(self) -> str:
        """``L`` or ``R``, as the paper's step lists name arms."""
        return "L" if self is Side.LEFT else "R"
