"""The declarative description of a URDF body: which joints, frames and camera, and why."""

from __future__ import annotations

from dataclasses import dataclass

from nao_kin.camera import NAO_HFOV_DEG, NAO_VFOV_DEG

#: Rotation (roll, pitch, yaw, rad) from a ROS body frame (x forward, y left, z up) to
#: an optical frame (z forward, x right, y down).
OPTICAL_RPY = (-1.5707963267948966, 0.0, -1.5707963267948966)


@dataclass(frozen=True)
class AddedFrame:
    """A frame the URDF lacks, added to the Pinocchio model on load.

    Attributes
    ----------
    name : str
        The new frame's name.
    parent_frame : str
        An existing frame it is fixed to.
    xyz : (float, float, float)
        Its origin in the parent frame (m).
    rpy : (float, float, float)
        Its orientation in the parent frame, URDF roll-pitch-yaw (rad).
    """

    name: str
    parent_frame: str
    xyz: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class BodySpec:
    """Everything that makes a URDF a babbling body, with where each choice came from.

    Attributes
    ----------
    name : str
        Registry name.
    urdf : str
        The URDF's path inside example-robot-data's ``robots`` folder.
    base_frame : str
        The torso frame every position is expressed in.
    arm_joints : tuple of str
        The babbling joints, root to tip (the others held at 0).
    babbling_ranges_rad : tuple of (float, float)
        Default babbling sub-ranges of the arm limits, one pair per joint.
    hand_frame : str
        The hand point (IK and pointing target).
    marker : str or AddedFrame
        The tracked frame: an existing frame, or one added on the hand.
    head_joints : tuple of str
        The two joints moving the camera, root to tip.
    camera : str or AddedFrame
        The camera's optical frame (z forward, x right, y down): an existing
        frame, or one added with the fixed rotation from the URDF's camera frame.
    sources : str
        Where every choice above came from (for docs/bodies.md).
    marker_has_normal : bool
        Whether the marker frame's +z is the side the camera must see
        (default False: a marker seen from every side).
    resolution_px : (int, int)
        Default 640x480.
    fov_deg : (float, float)
        Horizontal and vertical field of view; default the Nao's.
    """

    name: str
    urdf: str
    base_frame: str
    arm_joints: tuple[str, ...]
    babbling_ranges_rad: tuple[tuple[float, float], ...]
    hand_frame: str
    marker: str | AddedFrame
    head_joints: tuple[str, ...]
    camera: str | AddedFrame
    sources: str
    marker_has_normal: bool = False
    resolution_px: tuple[int, int] = (640, 480)
    fov_deg: tuple[float, float] = (NAO_HFOV_DEG, NAO_VFOV_DEG)

    @property
    def marker_frame(self) -> str:
        """The marker frame's name."""
        return self.marker if isinstance(self.marker, str) else self.marker.name

    @property
    def camera_frame(self) -> str:
        """The optical frame's name."""
        return self.camera if isinstance(self.camera, str) else self.camera.name


__all__ = ["OPTICAL_RPY", "AddedFrame", "BodySpec"]
