"""A babbling dataset's frames in 3-D with the camera's line of sight: occluded frames first.

``nao-pointing view --dataset F --frame K`` and ``--occluded [N]`` draw
through :func:`draw_frames`: the body at frame ``k``'s *true* posture (the
arm's is the command delayed by the session's ``arm_lag_frames``, as
:func:`babbling.session.arm_motion` makes it before the encoder noise; a
real log, without a configuration, has only the measured angles), the head at
its true angles, the marker, the line of sight (red for an ``OCCLUDED``
frame, green otherwise) and the collision object that hides the marker
(:func:`nao_kin.occlusion.first_occluder`), via
:meth:`nao_kin.viewer.ArmViewer.sight`.
"""

from __future__ import annotations

import numpy as np

from eval.errors import EvalInputError

#: How many frames a second the animation of several frames shows.
FRAMES_PER_S = 1.0


def true_postures(ds) -> tuple[np.ndarray, np.ndarray]:
    """The arm's and head's true angles per frame, rad: (n, n_arm), (n, n_head).

    The arm's: the commands delayed by ``ds.config.arm_lag_frames`` (the first
    command held before), what the session's marker positions were computed
    from; a dataset without a configuration (a real log) gives its measured
    angles.
    """
    frames = ds.frames
    if ds.config is None:
        arm = np.asarray(frames.arm_meas_rad, dtype=float)
    else:
        cmd = np.asarray(frames.arm_cmd_rad, dtype=float)
        arm = cmd[np.maximum(np.arange(len(cmd)) - int(ds.config.arm_lag_frames), 0)]
    return arm, np.asarray(frames.head_true_rad, dtype=float)


def occluded_frames(ds) -> np.ndarray:
    """Indices of the frames whose status is ``OCCLUDED``, in time order."""
    from babbling.observation import FrameStatus

    return np.flatnonzero(np.asarray(ds.frames.status) == FrameStatus.OCCLUDED)


def pick_frames(ds, frame: int | None = None, occluded: int | None = None,
                source: str = "the dataset") -> np.ndarray:
    """The frame indices to draw: ``[frame]``, or the first ``occluded`` occluded frames.

    Raises
    ------
    EvalInputError
        If ``frame`` is outside the dataset, the dataset has no occluded
        frame, or the frames' true postures are not known (NaN).
    """
    n = len(ds.frames.t_s)
    if frame is not None:
        if not 0 <= frame < n:
            raise EvalInputError(f"--frame {frame} is outside {source}, which has {n} frames; "
                                 f"give 0 .. {n - 1}")
        picked = np.array([frame])
    else:
        found = occluded_frames(ds)
        if len(found) == 0:
            raise EvalInputError(
                f"{source} has no occluded frame (status OCCLUDED); babble with occlusion on "
                "(ObservationConfig(occlusion=True)) or view one frame with --frame K")
        picked = found[:occluded]
    arm, head = true_postures(ds)
    bad = picked[~(np.isfinite(arm[picked]).all(axis=1) & np.isfinite(head[picked]).all(axis=1))]
    if len(bad):
        raise EvalInputError(f"{source} does not know the true posture of frame {int(bad[0])} "
                             "(a robot's log); the line of sight needs it")
    return picked


def draw_frames(viewer, ds, picked: np.ndarray):
    """Draw frames ``picked`` of ``ds`` into ``viewer`` (one frame posed, several animated).

    Returns
    -------
    nao_kin.viewer.sight.SightFrames
        What was drawn, frame by frame (the occluders' names included).
    """
    from babbling.observation import FrameStatus

    arm, head = true_postures(ds)
    status = np.asarray(ds.frames.status)[picked]
    t = np.asarray(ds.frames.t_s, dtype=float)[picked]
    if len(picked) == 1:
        caption = (f"frame {int(picked[0])} (t = {t[0]:.2f} s), "
                   f"{FrameStatus(int(status[0])).name.lower()}")
    else:
        caption = (f"{len(picked)} frames ({int(picked[0])} .. {int(picked[-1])}), "
                   f"{FRAMES_PER_S:g} per second")
    q_head = head[picked] if viewer.body.has_head else None
    return viewer.sight(arm[picked], q_head, blocked=status == FrameStatus.OCCLUDED,
                        fps=FRAMES_PER_S, caption=caption, clip=True)


__all__ = ["FRAMES_PER_S", "draw_frames", "occluded_frames",
           "pick_frames", "true_postures"]
