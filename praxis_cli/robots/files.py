"""The URDF and MJCF files shipped in the package, generated from the Python description."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from praxis_cli.robots.assembly import g1_revo2_model
from praxis_cli.robots.collision_filter import CollisionFilter, load_collision_filter, write_atomic
from praxis_cli.robots.mjcf import mjcf_text
from praxis_cli.robots.model import RobotModel
from praxis_cli.robots.urdf import urdf_text

URDF_NAME = "g1_revo2.urdf"
MJCF_NAME = "g1_revo2.xml"


def data_dir() -> Path:
    """The package's ``robots/data`` folder."""
    return Path(str(resources.files("praxis_cli.robots") / "data"))


def shipped_urdf_path() -> Path:
    """Path of the shipped praxis robot URDF (G1 + two Revo2, primitive geometry)."""
    return data_dir() / URDF_NAME


def shipped_mjcf_path() -> Path:
    """Path of the shipped praxis robot MJCF (free-floating pelvis, no actuators)."""
    return data_dir() / MJCF_NAME


def model_files_text(
    model: RobotModel | None = None, collision_filter: CollisionFilter | None = None
) -> dict[str, str]:
    """File name -> text of the URDF and MJCF of ``model`` (the praxis robot by default).

    The MJCF excludes contacts between the pairs of ``collision_filter`` (the committed one by default).
    """
    model = model or g1_revo2_model()
    pairs = (collision_filter or load_collision_filter()).pairs
    return {URDF_NAME: urdf_text(model), MJCF_NAME: mjcf_text(model, pairs)}


def write_model_files(
    directory: Path | None = None, collision_filter: CollisionFilter | None = None
) -> list[Path]:
    """(Re)write the URDF and MJCF into ``directory`` (the package data folder by default)."""
    directory = directory or data_dir()
    written = []
    for name, text in model_files_text(collision_filter=collision_filter).items():
        write_atomic(directory / name, text)
        written.append(directory / name)
    return written
