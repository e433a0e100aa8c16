"""Pixel codecs: raw and compressed color and depth payloads to numpy arrays, and back.

Color comes out as (H, W, 3) uint8 RGB; depth as (H, W) uint16 [mm]. ``compressedDepth`` payloads
(image_transport's compressed_depth plugin) are a 12-byte ConfigHeader (int32 format, float32
depthParam[2]) followed by a 16-bit PNG stream; the header is skipped when present.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass

import cv2
import numpy as np

from praxis_cli.errors import RecordingError

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
COMPRESSED_DEPTH_HEADER = struct.pack("<iff", 0, 0.0, 0.0)  # format INV_DEPTH (0), params unused for 16UC1

COLOR_ENCODINGS = ("rgb8", "bgr8", "rgba8", "bgra8", "mono8")
DEPTH_ENCODINGS = ("16UC1", "mono16", "32FC1")
_CHANNELS = {"rgb8": 3, "bgr8": 3, "rgba8": 4, "bgra8": 4, "mono8": 1, "16UC1": 1, "mono16": 1, "32FC1": 1}
_TO_RGB = {
    "bgr8": cv2.COLOR_BGR2RGB,
    "rgba8": cv2.COLOR_RGBA2RGB,
    "bgra8": cv2.COLOR_BGRA2RGB,
    "mono8": cv2.COLOR_GRAY2RGB,
}


@dataclass(frozen=True)
class ImagePayload:
    """One image message, independent of the message encoding (ROS 2 CDR or Foxglove protobuf).

    Attributes:
        topic: Topic it came from.
        t_ns: Sensor timestamp [ns] (header stamp, or log time when the stamp is zero).
        frame_id: Frame of the image.
        compressed: True for CompressedImage messages.
        encoding: Raw pixel encoding (``rgb8``, ``16UC1``...) or compressed ``format`` string.
        width: Width [px] (0 for compressed images: known after decoding).
        height: Height [px] (0 for compressed images).
        step: Row length [bytes] of raw images.
        big_endian: Byte order of raw multi-byte pixels.
        data: The payload bytes.
    """

    topic: str
    t_ns: int
    frame_id: str
    compressed: bool
    encoding: str
    width: int
    height: int
    step: int
    big_endian: bool
    data: bytes


def is_depth_format(compressed_format: str) -> bool:
    """Whether a CompressedImage ``format`` string names a depth payload (compressedDepth or 16-bit)."""
    text = compressed_format.lower()
    return "compresseddepth" in text or text.startswith(("16uc1", "mono16", "32fc1"))


def decode_color(image: ImagePayload) -> np.ndarray:
    """Decode a color payload to (H, W, 3) uint8 RGB, read-only.

    Raises:
        RecordingError: Empty image, unknown encoding or a payload that does not decode.
    """
    _check_not_empty(image)
    rgb = _decode_compressed_color(image) if image.compressed else _decode_raw_color(image)
    rgb.setflags(write=False)
    return rgb


def decode_depth(image: ImagePayload) -> np.ndarray:
    """Decode a depth payload to (H, W) uint16 [mm], read-only.

    Raises:
        RecordingError: Empty image, unknown encoding or a payload that does not decode.
    """
    _check_not_empty(image)
    depth = _decode_compressed_depth(image) if image.compressed else _decode_raw_depth(image)
    depth.setflags(write=False)
    return depth


def _check_not_empty(image: ImagePayload) -> None:
    if not image.data or (not image.compressed and (image.width == 0 or image.height == 0)):
        raise RecordingError(
            f"empty image on {image.topic} at t={image.t_ns} ns ({image.width}x{image.height}, "
            f"{len(image.data)} bytes); expected pixel data"
        )


def _raw_pixels(image: ImagePayload, dtype: np.dtype) -> np.ndarray:
    """View the rows of a raw image as (H, W[, C]) of ``dtype``, dropping row padding."""
    channels = _CHANNELS[image.encoding]
    row_bytes = image.width * channels * np.dtype(dtype).itemsize
    if image.step < row_bytes or len(image.data) < image.step * image.height:
        raise RecordingError(
            f"raw image on {image.topic} has {len(image.data)} bytes and step {image.step}; expected "
            f"{image.height} rows of at least {row_bytes} bytes for {image.width}x{image.height} "
            f"{image.encoding}"
        )
    rows = np.frombuffer(image.data, np.uint8, image.step * image.height).reshape(image.height, image.step)
    pixels = rows[:, :row_bytes].view(np.dtype(dtype).newbyteorder(">" if image.big_endian else "<"))
    shape = (image.height, image.width) if channels == 1 else (image.height, image.width, channels)
    return pixels.reshape(shape).astype(dtype, copy=False)


def _decode_raw_color(image: ImagePayload) -> np.ndarray:
    if image.encoding not in COLOR_ENCODINGS:
        raise RecordingError(
            f"unknown color encoding {image.encoding!r} on {image.topic}; expected one of "
            f"{', '.join(COLOR_ENCODINGS)}"
        )
    pixels = _raw_pixels(image, np.dtype(np.uint8))
    if image.encoding == "rgb8":
        return np.array(pixels)
    return cv2.cvtColor(np.ascontiguousarray(pixels), _TO_RGB[image.encoding])


def _decode_raw_depth(image: ImagePayload) -> np.ndarray:
    if image.encoding not in DEPTH_ENCODINGS:
        raise RecordingError(
            f"unknown depth encoding {image.encoding!r} on {image.topic}; expected one of "
            f"{', '.join(DEPTH_ENCODINGS)} (depth in mm, or metres for 32FC1)"
        )
    if image.encoding == "32FC1":
        metres = _raw_pixels(image, np.dtype(np.float32))
        millimetres = np.nan_to_num(metres * 1000.0, nan=0.0, posinf=0.0, neginf=0.0)
        return np.clip(np.rint(millimetres), 0, 65535).astype(np.uint16)
    return np.array(_raw_pixels(image, np.dtype(np.uint16)))


def _compressed_kind(image: ImagePayload) -> str:
    text = image.encoding.lower()
    if "compresseddepth" in text:
        return "compressedDepth"
    for kind in ("jpeg", "jpg", "png"):
        if kind in text:
            return "jpeg" if kind == "jpg" else kind
    raise RecordingError(
        f"unknown compressed format {image.encoding!r} on {image.topic}; expected jpeg, png or "
        "'16UC1; compressedDepth png'"
    )


def _imdecode(image: ImagePayload, payload: bytes | memoryview, flags: int) -> np.ndarray:
    decoded = cv2.imdecode(np.frombuffer(payload, np.uint8), flags)
    if decoded is None:
        raise RecordingError(
            f"could not decode the {image.encoding!r} image on {image.topic} at t={image.t_ns} ns "
            f"({len(payload)} bytes); expected a valid {_compressed_kind(image)} stream"
        )
    return decoded


def _decode_compressed_color(image: ImagePayload) -> np.ndarray:
    kind = _compressed_kind(image)
    if kind == "compressedDepth":
        raise RecordingError(
            f"color topic {image.topic} carries depth ({image.encoding!r}); expected jpeg or png"
        )
    rgb = _imdecode(image, image.data, cv2.IMREAD_COLOR_RGB)
    return rgb


def _decode_compressed_depth(image: ImagePayload) -> np.ndarray:
    kind = _compressed_kind(image)
    payload = memoryview(image.data)
    if kind == "compressedDepth":
        if image.encoding.lower().startswith("32fc1"):
            raise RecordingError(
                f"compressedDepth on {image.topic} is 32FC1 (quantized inverse depth); expected 16UC1 [mm]"
            )
        if payload[:8] != PNG_SIGNATURE and payload[12:20] == PNG_SIGNATURE:
            payload = payload[12:]
        if payload[:8] != PNG_SIGNATURE:
            raise RecordingError(
                f"compressedDepth on {image.topic} holds no PNG stream ({image.encoding!r}); expected the "
                "12-byte ConfigHeader and a 16-bit PNG"
            )
    elif kind != "png":
        raise RecordingError(
            f"depth topic {image.topic} is {image.encoding!r}; expected png or compressedDepth"
        )
    depth = _imdecode(image, payload, cv2.IMREAD_UNCHANGED)
    if depth.dtype != np.uint16 or depth.ndim != 2:
        raise RecordingError(
            f"depth PNG on {image.topic} is {depth.dtype} with shape {depth.shape}; "
            "expected 16-bit single channel"
        )
    return depth


def encode_color(color_rgb: np.ndarray, color_format: str, jpeg_quality: int) -> bytes:
    """Encode (H, W, 3) uint8 RGB as ``"jpeg"`` or ``"png"`` bytes (deterministic for equal input)."""
    bgr = cv2.cvtColor(np.ascontiguousarray(color_rgb), cv2.COLOR_RGB2BGR)
    if color_format == "jpeg":
        ok, buffer = cv2.imencode(".jpg", bgr, [cv2.IMWRITE_JPEG_QUALITY, int(jpeg_quality)])
    else:
        ok, buffer = cv2.imencode(".png", bgr, [cv2.IMWRITE_PNG_COMPRESSION, 1])
    assert ok
    return buffer.tobytes()


def encode_depth_png(depth_mm: np.ndarray) -> bytes:
    """Encode (H, W) uint16 depth [mm] as a 16-bit PNG (zlib level 1, as image_transport's default)."""
    ok, buffer = cv2.imencode(".png", np.ascontiguousarray(depth_mm), [cv2.IMWRITE_PNG_COMPRESSION, 1])
    assert ok
    return buffer.tobytes()
