"""ROS 2 message definitions in rosbag2's concatenated ``ros2msg`` form, and the QoS metadata it records.

rosbag2 stores each schema as the top-level ``.msg`` text followed, for every dependency, by a line of 80
``=``, a line ``MSG: pkg/Type`` and that type's text (format: foxglove/mcap docs/specification/profiles/
ros2.md). The field lists below are those of ROS 2 ``sensor_msgs``, ``std_msgs``, ``builtin_interfaces``,
``geometry_msgs`` and ``tf2_msgs`` (comments left out).
"""

from __future__ import annotations

_SEPARATOR = "=" * 80

_TEXTS = {
    "builtin_interfaces/Time": "int32 sec\nuint32 nanosec\n",
    "std_msgs/Header": "builtin_interfaces/Time stamp\nstring frame_id\n",
    "sensor_msgs/Image": (
        "std_msgs/Header header\nuint32 height\nuint32 width\nstring encoding\nuint8 is_bigendian\n"
        "uint32 step\nuint8[] data\n"
    ),
    "sensor_msgs/CompressedImage": "std_msgs/Header header\nstring format\nuint8[] data\n",
    "sensor_msgs/RegionOfInterest": (
        "uint32 x_offset\nuint32 y_offset\nuint32 height\nuint32 width\nbool do_rectify\n"
    ),
    "sensor_msgs/CameraInfo": (
        "std_msgs/Header header\nuint32 height\nuint32 width\nstring distortion_model\nfloat64[] d\n"
        "float64[9] k\nfloat64[9] r\nfloat64[12] p\nuint32 binning_x\nuint32 binning_y\n"
        "sensor_msgs/RegionOfInterest roi\n"
    ),
    "geometry_msgs/Vector3": "float64 x\nfloat64 y\nfloat64 z\n",
    "geometry_msgs/Quaternion": "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n",
    "geometry_msgs/Transform": "Vector3 translation\nQuaternion rotation\n",
    "geometry_msgs/TransformStamped": (
        "std_msgs/Header header\nstring child_frame_id\nTransform transform\n"
    ),
    "tf2_msgs/TFMessage": "geometry_msgs/TransformStamped[] transforms\n",
}

# Dependencies of each top-level type, in the depth-first order of first use.
_DEPENDENCIES = {
    "sensor_msgs/Image": ["std_msgs/Header", "builtin_interfaces/Time"],
    "sensor_msgs/CompressedImage": ["std_msgs/Header", "builtin_interfaces/Time"],
    "sensor_msgs/CameraInfo": [
        "std_msgs/Header",
        "builtin_interfaces/Time",
        "sensor_msgs/RegionOfInterest",
    ],
    "tf2_msgs/TFMessage": [
        "geometry_msgs/TransformStamped",
        "std_msgs/Header",
        "builtin_interfaces/Time",
        "geometry_msgs/Transform",
        "geometry_msgs/Vector3",
        "geometry_msgs/Quaternion",
    ],
}

IMAGE = "sensor_msgs/msg/Image"
COMPRESSED_IMAGE = "sensor_msgs/msg/CompressedImage"
CAMERA_INFO = "sensor_msgs/msg/CameraInfo"
TF_MESSAGE = "tf2_msgs/msg/TFMessage"


def msgdef(schema_name: str) -> str:
    """The concatenated definition of ``schema_name`` (e.g. ``"sensor_msgs/msg/Image"``)."""
    short = schema_name.replace("/msg/", "/")
    parts = [_TEXTS[short].rstrip("\n")]
    for dependency in _DEPENDENCIES[short]:
        parts.append(f"{_SEPARATOR}\nMSG: {dependency}\n{_TEXTS[dependency].rstrip(chr(10))}")
    return "\n".join(parts) + "\n"


_INFINITE = "    sec: 9223372036\n    nsec: 854775807\n"


def offered_qos_profiles(*, transient_local: bool) -> str:
    """The ``offered_qos_profiles`` channel metadata rosbag2 (Humble) records for one publisher.

    rosbag2 serialises the publisher's offered QoS as a YAML list with integer enums: history 3 (unknown:
    not visible over discovery), depth 0, reliability 1 (reliable), durability 1 (transient_local, as
    /tf_static's broadcaster offers) or 2 (volatile, as realsense2_camera's image topics offer), and
    infinite deadline, lifespan and lease duration.
    """
    durability = 1 if transient_local else 2
    return (
        f"- history: 3\n  depth: 0\n  reliability: 1\n  durability: {durability}\n"
        f"  deadline:\n{_INFINITE}  lifespan:\n{_INFINITE}  liveliness: 1\n"
        f"  liveliness_lease_duration:\n{_INFINITE}  avoid_ros_namespace_conventions: false"
    )
