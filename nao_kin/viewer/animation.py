"""Posture sequences as a meshcat animation: the body, the camera's frustum, a target and its ray.

meshcat animations are keyframe tracks per scene node (position and
quaternion, here also the ray's scale), played by the browser at ``fps``
frames per second; the Animations panel of the page replays and scrubs them.
"""

from __future__ import annotations

import math

import numpy as np

from nao_kin._checks import check_count, check_number
from nao_kin.body import Body
from nao_kin.errors import InputError
from nao_kin.viewer import scene as vs
from nao_kin.viewer.robot import RobotDrawing, camera_pose, check_head


def check_sequences(
    body: Body,
    q_arm_seq: object,
    q_head_seq: object | None,
    target_seq: object | None,
    q_head_now: np.ndarray,
    clip: bool,
) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """The checked frames of an animation.

    Parameters
    ----------
    body : Body
    q_arm_seq : array-like, shape (n_frames, n_arm), rad
    q_head_seq : array-like, shape (n_frames, n_head) or (n_head,), rad, or None
        None holds the head at ``q_head_now``.
    target_seq : array-like, shape (n_frames, 3), m, or None
    q_head_now : ndarray, shape (n_head,)
    clip : bool
        Clamp joint angles to the limits instead of raising.

    Returns
    -------
    q_arm : ndarray, shape (n_frames, n_arm)
    q_head : ndarray, shape (n_frames, n_head)
    targets : ndarray, shape (n_frames, 3), float32, or None

    Raises
    ------
    InputError, JointLimitError
    """
    q_arm = body.check_arm(q_arm_seq, clip)
    if q_arm.ndim != 2 or len(q_arm) == 0:
        raise InputError(f"q_arm_seq must have shape (n_frames, {body.n_arm}), n_frames >= 1; "
                         f"got {q_arm.shape}")
    n, k = len(q_arm), body.n_head
    q_head = q_head_now if q_head_seq is None else check_head(body, q_head_seq, clip)
    if q_head.shape not in ((k,), (n, k)):
        raise InputError(f"q_head_seq must have shape ({k},) or ({n}, {k}), got {q_head.shape}")
    q_head = np.broadcast_to(q_head, (n, k)).copy()
    targets = None if target_seq is None else vs.check_points(target_seq, "target_seq")
    if targets is not None and len(targets) != n:
        raise InputError(f"target_seq must have shape ({n}, 3), got {np.shape(target_seq)}")
    return q_arm, q_head, targets


def check_playback(fps: object, repetitions: object) -> tuple[float, int]:
    """``fps`` (positive) and ``repetitions`` (integer >= 1), checked."""
    return check_number(fps, "fps", 0.0, math.inf, low_open=True), check_count(repetitions,
                                                                               "repetitions")


def build_animation(
    vis,
    robot: RobotDrawing,
    q_arm: np.ndarray,
    q_head: np.ndarray,
    targets: np.ndarray | None,
    paths: dict[str, str],
    fps: float,
):
    """The meshcat ``Animation`` of checked frames (see :func:`check_sequences`).

    Parameters
    ----------
    vis : meshcat.Visualizer
    robot : RobotDrawing
        The drawn body (its :attr:`~RobotDrawing.body` gives the kinematics).
    q_arm : ndarray, shape (n_frames, n_arm)
    q_head : ndarray, shape (n_frames, n_head)
    targets : ndarray, shape (n_frames, 3), or None
        When given, the ``target`` group follows them and the ``ray`` group
        runs from the shoulder to them (a unit x segment, scaled).
    paths : dict
        Scene paths of the ``frustum``, ``target`` and ``ray`` groups.
    fps : float

    Returns
    -------
    meshcat.animation.Animation
    """
    body = robot.body
    anim = empty_animation(fps)
    configs = body.full_configuration(q_arm, q_head)
    cams = camera_pose(body, q_head)
    for k in range(len(q_arm)):
        frame = anim.at_frame(vis, k)
        for path, T in robot.placements(configs[k], moving_only=True):
            frame[path].set_transform(T)
        frame[paths["frustum"]].set_transform(cams[k])
        if targets is not None:
            frame[paths["target"]].set_transform(vs.translation(targets[k]))
            T, length = vs.segment_frame(body.shoulder_position, targets[k])
            ray = frame[paths["ray"]]
            ray.set_transform(T)
            ray.set_property("scale", "vector3", [length, 1.0, 1.0])
    return anim


def empty_animation(fps: float = 30.0):
    """A meshcat ``Animation`` without tracks (sending it stops the one playing)."""
    from meshcat.animation import Animation

    return Animation(default_framerate=fps)
