"""The reference: coal's distance query per frame, on the same GeometryModel.

The line of sight is a coal capsule of radius 0 (a segment) from the camera's
optical centre to :data:`~nao_kin.occlusion.END_MARGIN_M` short of the marker;
each kept collision object is placed by ``pin.updateGeometryPlacements`` and
``coal.distance`` gives the signed distance (negative when they overlap). A
frame is occluded where any distance is <= 0. One Python loop over frames:
slow, and independent of the compiled kernel it checks.
"""

from __future__ import annotations

import coal
import numpy as np
import pinocchio as pin

from nao_kin.body import Body, as_body
from nao_kin.occlusion import END_MARGIN_M, occluders


def segment_distances(body: Body, q_arm: np.ndarray, q_head: np.ndarray,
                      end_margin_m: float = END_MARGIN_M) -> np.ndarray:
    """Signed distance of each frame's line of sight to each kept collision object.

    Parameters
    ----------
    body : Body
    q_arm : ndarray, shape (n, n_arm), rad, within the limits
    q_head : ndarray, shape (n, n_head), rad, within the limits
    end_margin_m : float

    Returns
    -------
    ndarray, shape (n, n_objects), m
        Columns in ``occluders(body).names`` order; <= 0 where the segment
        touches or enters the object.
    """
    body = as_body(body)
    occ = occluders(body)
    gm = occ.geometry_model
    ids = [gm.getGeometryId(name) for name in occ.names]
    data, gdata = body.model.createData(), gm.createData()
    q_full = body.full_configuration(q_arm, q_head if body.has_head else None)
    p_marker = body.marker_position(q_arm)
    p_cam = body.camera_pose(q_head)[..., :3, 3]
    R_root_base = occ.T_base_root[:3, :3].T
    t_root_base = -R_root_base @ occ.T_base_root[:3, 3]
    request = coal.DistanceRequest()
    out = np.empty((len(q_full), len(ids)))
    for i, q in enumerate(q_full):
        pin.updateGeometryPlacements(body.model, data, gm, gdata, q)
        a = R_root_base @ p_cam[i] + t_root_base
        b = R_root_base @ p_marker[i] + t_root_base
        length = float(np.linalg.norm(b - a))
        keep = max(length - end_margin_m, 0.0)
        u = (b - a) / length
        segment = coal.Capsule(0.0, keep)
        pose = coal.Transform3s(_rotation_z_to(u), a + 0.5 * keep * u)
        for k, gid in enumerate(ids):
            result = coal.DistanceResult()
            out[i, k] = coal.distance(segment, pose, gm.geometryObjects[gid].geometry,
                                      coal.Transform3s(gdata.oMg[gid].rotation,
                                                       gdata.oMg[gid].translation), request,
                                      result)
    return out


def occluded(body: Body, q_arm: np.ndarray, q_head: np.ndarray) -> np.ndarray:
    """coal's answer: whether any kept object touches the line of sight, shape ``(n,)``."""
    return (segment_distances(body, q_arm, q_head) <= 0.0).any(axis=1)


def _rotation_z_to(u: np.ndarray) -> np.ndarray:
    """A rotation (3, 3) taking the z axis to the unit vector ``u``."""
    return pin.Quaternion.FromTwoVectors(np.array([0.0, 0.0, 1.0]), u).matrix()


__all__ = ["occluded", "segment_distances"]
