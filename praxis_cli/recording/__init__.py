"""MCAP recordings: read RGB-D demonstrations (ROS 2 or Foxglove) and write them the way recorders do.

Layers: :mod:`msgdefs` / :mod:`encoders` / :mod:`messages` (message codecs) -> :mod:`images` (pixels) ->
:mod:`source` (MCAP access, linear-scan fallback) -> :mod:`discovery`, :mod:`pairing`, :mod:`tf_tree` ->
:mod:`reader` (``open_recording``), :mod:`writer` (``RecordingWriter``), :mod:`probe`.
"""

from praxis_cli.recording.reader import ReadOptions, Recording, open_recording
from praxis_cli.recording.topics import T_optical_camera_link, TopicNames, realsense_chain
from praxis_cli.recording.types import Intrinsics, PairingReport, RGBDFrame, StaticTransform
from praxis_cli.recording.writer import RecordingWriter

__all__ = [
    "Intrinsics",
    "PairingReport",
    "RGBDFrame",
    "ReadOptions",
    "Recording",
    "RecordingWriter",
    "StaticTransform",
    "T_optical_camera_link",
    "TopicNames",
    "open_recording",
    "realsense_chain",
]
