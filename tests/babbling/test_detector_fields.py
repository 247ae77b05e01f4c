"""The detector's optional dataset columns: round trip, fingerprint, and bad input."""

import dataclasses

import numpy as np
import pytest

from babbling import BabblingDataset, babble
from babbling.detector_fields import COLUMNS, DetectorFields
from babbling.errors import DataError


@pytest.fixture(scope="module")
def dataset():
    return babble(0.1, seed=3)


def _fields(n, seed=0):
    rng = np.random.default_rng(seed)
    corners = rng.uniform(0, 640, (n, 4, 2))
    reproj = rng.uniform(0, 1, n)
    corners[::3] = np.nan  # frames where nothing was found
    reproj[::3] = np.nan
    return DetectorFields(corners, reproj)


def test_detector_columns_survive_a_save_and_load(dataset, tmp_path):
    with_det = dataclasses.replace(dataset, detector=_fields(dataset.n_frames))
    back = BabblingDataset.load(with_det.save(tmp_path / "d.parquet"))
    np.testing.assert_array_equal(back.detector.corners_px, with_det.detector.corners_px)
    np.testing.assert_array_equal(back.detector.reprojection_px,
                                  with_det.detector.reprojection_px)
    assert back.fingerprint() == with_det.fingerprint()
    assert set(COLUMNS) <= set(back.columns())


def test_a_dataset_without_them_reads_as_none_and_they_enter_the_fingerprint(dataset, tmp_path):
    back = BabblingDataset.load(dataset.save(tmp_path / "plain.parquet"))
    assert back.detector is None
    assert not set(COLUMNS) & set(back.columns())
    one = dataclasses.replace(dataset, detector=_fields(dataset.n_frames, 0))
    two = dataclasses.replace(dataset, detector=_fields(dataset.n_frames, 1))
    assert len({dataset.fingerprint(), one.fingerprint(), two.fingerprint()}) == 3


def test_bad_detector_fields_are_refused(dataset):
    with pytest.raises(DataError, match=r"\(n, 4, 2\)"):
        DetectorFields(np.zeros((5, 3, 2)), np.zeros(5))
    with pytest.raises(DataError, match="reprojection_px"):
        DetectorFields(np.zeros((5, 4, 2)), np.zeros(4))
    with pytest.raises(DataError, match="frames"):
        dataclasses.replace(dataset, detector=DetectorFields.empty(dataset.n_frames + 1))
    columns = _fields(4).columns()
    columns.pop(COLUMNS[0])
    with pytest.raises(DataError, match="incomplete"):
        DetectorFields.from_columns(columns)
    assert DetectorFields.from_columns({}) is None
