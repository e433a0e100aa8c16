"""The committed self-collision filter: link pairs never checked, with the parameters that produced them.

The file (``praxis_cli/robots/data/collision_filter.json``) is written by
``scripts/generate_collision_filter.py``; see docs/ROBOT_MODEL.md for the procedure.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from praxis_cli import atomic
from praxis_cli.errors import InvalidInputError

FILTER_FORMAT = "praxis.collision_filter/1"


@dataclass(frozen=True)
class CollisionFilter:
    """Link pairs excluded from self-collision checks, each pair sorted, the tuple sorted.

    Attributes:
        pairs: Excluded (link_a, link_b) pairs.
        reasons: Parallel to ``pairs``: ``adjacent``, ``same_hand`` or ``always``.
        samples: Number of random configurations sampled for ``always`` pairs.
        seed: Seed of the sampler.
    """

    pairs: tuple[tuple[str, str], ...]
    reasons: tuple[str, ...]
    samples: int
    seed: int

    def excludes(self, a: str, b: str) -> bool:
        """Whether the pair (a, b) (any order) is filtered out."""
        return (min(a, b), max(a, b)) in set(self.pairs)

    def to_json(self) -> str:
        """Deterministic JSON text of the filter."""
        rows = [{"a": a, "b": b, "reason": r} for (a, b), r in zip(self.pairs, self.reasons, strict=True)]
        doc = {"format": FILTER_FORMAT, "samples": self.samples, "seed": self.seed, "pairs": rows}
        return json.dumps(doc, indent=1) + "\n"

    @staticmethod
    def from_json(text: str) -> CollisionFilter:
        """Parse :meth:`to_json` output.

        Raises:
            InvalidInputError: The text is not a praxis collision filter.
        """
        doc = json.loads(text)
        if doc.get("format") != FILTER_FORMAT:
            raise InvalidInputError(
                f"collision filter format is {doc.get('format')!r}, expected {FILTER_FORMAT!r}"
            )
        pairs = tuple((r["a"], r["b"]) for r in doc["pairs"])
        return CollisionFilter(pairs, tuple(r["reason"] for r in doc["pairs"]), doc["samples"], doc["seed"])


def default_filter_path() -> Path:
    """Path of the committed filter file inside the package."""
    return Path(str(resources.files("praxis_cli.robots") / "data" / "collision_filter.json"))


def load_collision_filter(path: Path | None = None) -> CollisionFilter:
    """Read a filter file (the committed one by default)."""
    return CollisionFilter.from_json((path or default_filter_path()).read_text())


def write_atomic(path: Path, text: str) -> None:
    """Write ``text`` (UTF-8) to ``path`` through a temporary file and a rename."""
    atomic.write_atomic(path, text.encode("utf-8"))
