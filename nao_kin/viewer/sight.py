"""The camera's line of sight to the marker, and the collision object that hides it.

What :meth:`nao_kin.viewer.ArmViewer.sight` draws, from postures: the
marker, the segment from the camera's optical centre to it (red where the
marker is hidden, green where it is in sight) and, where it is hidden, the
collision primitive that hides it (:func:`nao_kin.occlusion.first_occluder`:
the object of ``occluders(body).names`` the line meets first), drawn
half transparent red from the URDF's collision geometry as Pinocchio reads it
(the same ``GeometryModel`` the occlusion test uses), and named in the legend.

Over several frames the overlays are animated (a frame every ``1 / fps``
seconds): each line and each occluder drawn once, posed per frame, and shrunk
to nothing (scale :data:`HIDDEN_SCALE`) in the frames where it does not apply.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from nao_kin.body import Body
from nao_kin.errors import InputError
from nao_kin.occlusion import first_occluder, occluders
from nao_kin.viewer import scene as vs
from nao_kin.viewer.robot import camera_pose, geometry_parts, node_name

SIGHT_CLEAR_COLOR = (0.10, 0.75, 0.20)
SIGHT_BLOCKED_COLOR = (0.95, 0.05, 0.05)
MARKER_COLOR = (1.00, 0.80, 0.00)
OCCLUDER_COLOR = (1.00, 0.10, 0.10)
OCCLUDER_OPACITY = 0.55
#: The scale that hides a drawn overlay in the frames it does not belong to.
HIDDEN_SCALE = 1e-6
#: Overlay names: the marker, the two lines of sight; occluders are ``OCCLUDER_PREFIX + name``.
MARKER, CLEAR, BLOCKED = "marker", "sight_clear", "sight_blocked"
OCCLUDER_PREFIX = "occluder_"


@dataclass(frozen=True)
class SightFrames:
    """Frames of the line of sight, as :meth:`~nao_kin.viewer.ArmViewer.sight` drew them.

    Attributes
    ----------
    camera_m, marker_m : ndarray, shape (n, 3), m, base frame
        The camera's optical centre and the marker's centre.
    blocked : ndarray of bool, shape (n,)
        Drawn red (hidden) or green (in sight).
    occluder : ndarray of int64, shape (n,)
        Index into :attr:`names` of the object that hides the marker, -1 where none does.
    names : tuple of str
        ``occluders(body).names``: the collision objects that may hide the marker.
    """

    camera_m: np.ndarray
    marker_m: np.ndarray
    blocked: np.ndarray
    occluder: np.ndarray
    names: tuple[str, ...]

    def occluder_names(self) -> list[str | None]:
        """The hiding object's name per frame (None where the line is clear)."""
        return [None if i < 0 else self.names[i] for i in self.occluder]


def sight_frames(body: Body, q_arm: np.ndarray, q_head: np.ndarray,
                 blocked: object | None = None) -> SightFrames:
    """The line of sight of checked postures ``q_arm`` (n, n_arm) and ``q_head`` (n, n_head).

    Parameters
    ----------
    blocked : array-like of bool, shape (n,), optional
        Which frames to draw as hidden (e.g. a dataset's ``OCCLUDED`` status);
        by default where :func:`~nao_kin.occlusion.first_occluder` finds an object.

    Raises
    ------
    InputError
        If ``blocked`` is not one flag per frame.
    """
    occluder = np.asarray(first_occluder(body, q_arm, q_head), dtype=np.int64)
    if blocked is None:
        flags = occluder >= 0
    else:
        flags = np.asarray(blocked)
        if flags.shape != occluder.shape or flags.dtype != bool:
            raise InputError(f"blocked must be {len(occluder)} booleans, one per frame, "
                             f"got {flags.dtype} of shape {flags.shape}")
    return SightFrames(camera_m=camera_pose(body, q_head)[:, :3, 3],
                       marker_m=body.marker_position(q_arm), blocked=flags.copy(),
                       occluder=occluder, names=occluders(body).names)


def occluder_poses(body: Body, configs: np.ndarray, name: str) -> np.ndarray:
    """The collision object ``name``'s pose in the base frame, shape (n, 4, 4), per configuration.

    Parameters
    ----------
    configs : ndarray, shape (n, model.nq)
        Full configurations (:meth:`Body.full_configuration`).
    """
    import pinocchio as pin

    occ = occluders(body)
    gm = occ.geometry_model
    index = gm.getGeometryId(name)
    data, gdata = body.model.createData(), pin.GeometryData(gm)
    out = np.empty((len(configs), 4, 4))
    for k, q in enumerate(configs):
        pin.updateGeometryPlacements(body.model, data, gm, gdata, q)
        out[k] = occ.T_base_root @ gdata.oMg[index].homogeneous
    return out


def occluder_parts(body: Body, name: str) -> tuple[dict, dict[str, np.ndarray]]:
    """The meshcat parts of collision object ``name``, half transparent red.

    Returns
    -------
    parts : dict
        Child name -> ``(geometry, material)``.
    fixed : dict
        Child name -> its fixed transform (4, 4) in the object's frame.
    """
    import meshcat.geometry as mg

    gm = occluders(body).geometry_model
    g = gm.geometryObjects[gm.getGeometryId(name)]
    look = mg.MeshPhongMaterial(color=vs.rgb_int(OCCLUDER_COLOR), transparent=True,
                                opacity=OCCLUDER_OPACITY)
    shapes = geometry_parts(g)
    return ({child: (geometry, look) for child, (geometry, _) in shapes.items()},
            {child: T for child, (_, T) in shapes.items()})


def occluder_overlay(name: str) -> str:
    """The overlay name of collision object ``name``."""
    return OCCLUDER_PREFIX + node_name(name)


def scaled(T: np.ndarray, scale: float | np.ndarray) -> np.ndarray:
    """``T`` (4, 4) with its axes scaled by ``scale`` (a number or (3,))."""
    return T @ np.diag(np.append(np.broadcast_to(scale, (3,)), 1.0))


def line_pose(frames: SightFrames, k: int, shown: bool) -> tuple[np.ndarray, float]:
    """Frame ``k``'s line of sight as the pose (4, 4) of a unit x segment, and its x scale.

    The scale is the line's length (m) when ``shown``, :data:`HIDDEN_SCALE` when not.
    """
    T, length = vs.segment_frame(frames.camera_m[k], frames.marker_m[k])
    return T, (length if shown else HIDDEN_SCALE)


def line_scale(scale: float) -> list[float]:
    """The (3,) scale of a line of x scale ``scale``: hidden lines shrink on every axis."""
    return [scale, 1.0, 1.0] if scale > HIDDEN_SCALE else [HIDDEN_SCALE] * 3


def hold(a: np.ndarray, keyframes: int) -> np.ndarray:
    """Each row of ``a`` repeated ``keyframes`` times: a frame held, then a short move on."""
    return np.repeat(a, keyframes, axis=0)


def add_tracks(anim, vis, paths: dict[str, str], frames: SightFrames,
               poses: dict[str, np.ndarray], keyframes: int) -> None:
    """Add the marker's, the lines' and the occluders' tracks to the animation ``anim``.

    Parameters
    ----------
    paths : dict
        Scene paths of the overlays :data:`MARKER`, :data:`CLEAR`, :data:`BLOCKED`
        and of each occluder's overlay (:func:`occluder_overlay`).
    poses : dict
        Occluder name -> its poses (n, 4, 4) (:func:`occluder_poses`).
    keyframes : int
        Keyframes per frame (:func:`hold`).
    """
    for k in range(len(frames.blocked)):
        step = [anim.at_frame(vis, k * keyframes + j) for j in range(keyframes)]
        for frame in step:
            frame[paths[MARKER]].set_transform(vs.translation(frames.marker_m[k]))
            for name, flag in ((BLOCKED, True), (CLEAR, False)):
                if name in paths:
                    T, scale = line_pose(frames, k, bool(frames.blocked[k]) == flag)
                    frame[paths[name]].set_transform(T)
                    frame[paths[name]].set_property("scale", "vector3", line_scale(scale))
            for name, T in poses.items():
                node = frame[paths[occluder_overlay(name)]]
                node.set_transform(T[k])
                here = frames.occluder[k] >= 0 and frames.names[frames.occluder[k]] == name
                node.set_property("scale", "vector3", [1.0 if here else HIDDEN_SCALE] * 3)


__all__ = [
    "BLOCKED",
    "CLEAR",
    "HIDDEN_SCALE",
    "MARKER",
    "MARKER_COLOR",
    "OCCLUDER_COLOR",
    "SIGHT_BLOCKED_COLOR",
    "SIGHT_CLEAR_COLOR",
    "SightFrames",
    "add_tracks",
    "hold",
    "line_pose",
    "line_scale",
    "occluder_overlay",
    "occluder_parts",
    "occluder_poses",
    "scaled",
    "sight_frames",
]
