"""A static transform tree: compose ``T_root_frame`` along the edges between two frames."""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable

import numpy as np

from praxis_cli.errors import RecordingError
from praxis_cli.recording.types import StaticTransform


class TransformTree:
    """Static edges ``T_parent_child``; later edges with the same child replace earlier ones."""

    def __init__(self, edges: Iterable[StaticTransform] = ()) -> None:
        self._edges: dict[str, StaticTransform] = {}
        for edge in edges:
            self.add(edge)

    def add(self, edge: StaticTransform) -> None:
        """Add (or replace) the edge that gives ``edge.child`` its parent."""
        self._edges[edge.child] = edge

    @property
    def frames(self) -> list[str]:
        """Every frame named by an edge, sorted."""
        return sorted({e.parent for e in self._edges.values()} | set(self._edges))

    def find(self, root: str, frame: str) -> np.ndarray | None:
        """``T_root_frame`` as a (4, 4) matrix, or None when no chain of edges links the two frames."""
        if root == frame:
            return np.eye(4)
        neighbours = self._neighbours()
        previous: dict[str, tuple[str, np.ndarray]] = {root: (root, np.eye(4))}
        queue = deque([root])
        while queue:
            current = queue.popleft()
            for nxt, T_current_next in neighbours.get(current, []):
                if nxt not in previous:
                    previous[nxt] = (current, previous[current][1] @ T_current_next)
                    queue.append(nxt)
        return previous[frame][1] if frame in previous else None

    def lookup(self, root: str, frame: str) -> np.ndarray:
        """``T_root_frame`` as a (4, 4) matrix.

        Raises:
            RecordingError: No chain links ``root`` and ``frame``; lists the frames that were found.
        """
        found = self.find(root, frame)
        if found is None:
            frames = ", ".join(self.frames) or "none"
            raise RecordingError(
                f"no transform from robot frame {root!r} to camera frame {frame!r} in the recording "
                f"(frames found: {frames}); expected a /tf_static path or --extrinsic FILE"
            )
        return found

    def _neighbours(self) -> dict[str, list[tuple[str, np.ndarray]]]:
        graph: dict[str, list[tuple[str, np.ndarray]]] = {}
        for edge in self._edges.values():
            graph.setdefault(edge.parent, []).append((edge.child, edge.T_parent_child))
            graph.setdefault(edge.child, []).append((edge.parent, np.linalg.inv(edge.T_parent_child)))
        return graph
