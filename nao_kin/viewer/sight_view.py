"""The line-of-sight view of :class:`~nao_kin.viewer.arm_viewer.ArmViewer` (a mixin).

:meth:`SightView.sight` draws the camera's line of sight to the marker and
the collision objects that hide it, from the pieces of :mod:`.sight`; it
uses the viewer's drawing primitives (``target``, ``ray``, ``_draw``, the
meshcat link), so it is only ever mixed into ``ArmViewer``.
"""

from __future__ import annotations

import numpy as np

from nao_kin.viewer import legend as lg
from nao_kin.viewer import sight as sg
from nao_kin.viewer.animation import build_animation, check_playback, check_sequences
from nao_kin.viewer.robot import camera_pose

#: The marker's radius in :meth:`SightView.sight` (a fraction of the workspace: 5 mm for the
#: Nao), and keyframes per frame.
MARKER_RADIUS = 1.0 / 60.0
SIGHT_KEYFRAMES = 5


class SightView:
    """The ``sight`` method of the arm viewer."""

    def sight(self, q_arm: object, q_head: object | None = None, *, blocked: object | None = None,
              fps: float = 1.0, caption: str | None = None,
              clip: bool = False) -> sg.SightFrames:
        """The camera's line of sight to the marker, and what hides it (:mod:`.sight`).

        Poses the body, draws the marker, the line from the camera's optical
        centre to it (red where hidden, green where in sight) and each
        collision object that hides it (half transparent red, named in the
        legend). Several frames play as an animation, each held ``1 / fps`` s.

        Parameters
        ----------
        q_arm : array-like, shape (n_arm,) or (n_frames, n_arm), rad
        q_head : array-like, shape (n_head,) or (n_frames, n_head), rad, optional
            :attr:`q_head` when None.
        blocked : array-like of bool, shape (n_frames,), optional
            The frames to draw red (a dataset's ``OCCLUDED`` frames); by
            default those where :func:`nao_kin.occlusion.first_occluder`
            finds an object.
        fps : float > 0
            Frames shown per second.
        caption : str, optional
            Added to the lines' legend text (which frames these are).
        clip : bool

        Returns
        -------
        SightFrames
            What was drawn: camera and marker positions, the flags, the occluders.
        """
        q_arm, q_head, _ = check_sequences(self.body, np.atleast_2d(q_arm), q_head, None,
                                           self.q_head, clip)
        fps = check_playback(fps, 1)[0]
        frames = sg.sight_frames(self.body, q_arm, q_head, blocked)
        for name in self._sight:
            self.remove(name)
        self._sight = [sg.MARKER]
        self.target(frames.marker_m[0], name=sg.MARKER, color=sg.MARKER_COLOR,
                    radius=self._size(None, MARKER_RADIUS, "radius"), label="marker")
        note = "" if caption is None else f": {caption}"
        for name, flag, color, text in (
                (sg.BLOCKED, True, sg.SIGHT_BLOCKED_COLOR, "line of sight, hidden"),
                (sg.CLEAR, False, sg.SIGHT_CLEAR_COLOR, "line of sight, clear")):
            if (frames.blocked == flag).any():
                self._sight.append(name)
                self.ray(frames.camera_m[0], frames.marker_m[0], name=name, color=color,
                         label=text + note)
                T, scale = sg.line_pose(frames, 0, bool(frames.blocked[0]) == flag)
                with self._link.talk():
                    self._group(name).set_transform(sg.scaled(T, sg.line_scale(scale)))
        configs = self.body.full_configuration(q_arm, q_head)
        poses = {}
        for i in np.unique(frames.occluder[frames.occluder >= 0]):
            name = frames.names[i]
            overlay = sg.occluder_overlay(name)
            poses[name] = sg.occluder_poses(self.body, configs, name)
            parts, fixed = sg.occluder_parts(self.body, name)
            entry = lg.swatch_entry(f"hides the marker: {name}", sg.OCCLUDER_COLOR)
            self._draw(overlay, parts, poses[name][frames.occluder == i, :3, 3], entry)
            self._sight.append(overlay)
            with self._link.talk():
                for child, T in fixed.items():
                    self._group(overlay)[child].set_transform(T)
                shown = 1.0 if frames.occluder[0] == i else sg.HIDDEN_SCALE
                self._group(overlay).set_transform(sg.scaled(poses[name][0], shown))
        for name in {sg.MARKER, sg.BLOCKED, sg.CLEAR} & set(self._sight):
            self._overview.widen(name, np.vstack([frames.camera_m, frames.marker_m]))
        self._update_view()
        if len(q_arm) == 1:
            self.show(q_arm[0], q_head[0] if self.body.has_head else None)
            return frames
        n_key = SIGHT_KEYFRAMES
        paths = {name: self._path(name) for name in ("frustum", *self._sight)}
        with self._link.talk() as vis:
            anim = build_animation(vis, self._robot, sg.hold(q_arm, n_key),
                                   sg.hold(q_head, n_key), None, paths, fps * n_key)
            sg.add_tracks(anim, vis, paths, frames, poses, n_key)
            self._robot.display(vis, configs[0])
            self._group("frustum").set_transform(camera_pose(self.body, q_head[0]))
            vis.set_animation(anim, play=True, repetitions=1)
        self._animated = True
        self.q_arm, self.q_head = q_arm[-1].copy(), q_head[-1].copy()
        return frames


__all__ = ["MARKER_RADIUS", "SIGHT_KEYFRAMES", "SightView"]
