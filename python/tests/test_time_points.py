# SPDX-License-Identifier: Apache-2.0 — 4-D series in Python (issue 31): every time point of a
# series imported, equal to planecast-import --time-point N, stacked into a [t, k, j, i] array.
import os

import numpy as np
import pytest

import planecast
from conftest import app


def test_time_points_of_a_mosaic_dwi_equal_the_app(shared_dicom, tmp):
    folder = os.path.join(shared_dicom, "mr_siemens_mosaic_dwi_hfs")
    points = planecast.import_time_points(folder, series=1)
    assert len(points) == 13
    assert points[0][0]["label"].startswith("AcquisitionTime")
    assert points[12][0]["time_s"] == pytest.approx(36.0, abs=0.01)
    four_d = np.stack([v.array for _, v in points])
    assert four_d.shape == (13, 25, 128, 128)
    out = os.path.join(tmp, "t5.nrrd")
    app("import", folder, "--series", "1", "--time-point", "5", "--out", out)
    np.testing.assert_array_equal(planecast.read(out).array, four_d[5])
    one = planecast.import_series(folder, series=1, time_point=5)
    np.testing.assert_array_equal(one.array, four_d[5])
    assert not np.array_equal(four_d[0], four_d[5])
    with pytest.raises(planecast.Error):
        planecast.import_series(folder, series=1, time_point="all")
