# SPDX-License-Identifier: Apache-2.0 — nibabel interop: import_series -> to_nibabel() has the same
# world coordinates as `planecast-import --out x.nii` read by nibabel; from_nibabel back.
import itertools
import os

import numpy as np
import pytest

import planecast
from conftest import app

nibabel = pytest.importorskip("nibabel")


def corners(affine, shape):
    return np.array([affine @ [i, j, k, 1] for i, j, k in
                     itertools.product(*[(0, n - 1) for n in shape[:3]])])[:, :3]


@pytest.mark.parametrize("case", ["head-small", "oblique", "reversed-order",
                                  "shared:mr_siemens_t1_sag_j2k_fragmented",
                                  "shared:ct_tcia_pancreas_reversed_missing_slice"])
def test_to_nibabel_matches_planecast_import_nii(case, study, shared_dicom, tmp):
    folder = (os.path.join(shared_dicom, case.split(":")[1]) if case.startswith("shared:")
              else study(case))
    vol = planecast.import_series(folder, series=None)
    out = os.path.join(tmp, "x.nii")
    if case.endswith("missing_slice"):
        # An uneven stack (a missing slice): NIfTI cannot carry its positions, so the app refuses
        # (exit 5) and so does to_nibabel(); the resampled volume goes to nibabel instead
        assert app("import", folder, "--out", out, check=False).code == 5
        with pytest.raises(ValueError, match="unevenly spaced"):
            vol.to_nibabel()
        grid = planecast.resample(vol, orient="lps", slice_positions=True)
        app("import", folder, "--out", os.path.join(tmp, "x.nrrd"))
        app("resample", os.path.join(tmp, "x.nrrd"), "--orient", "lps", "--out", out)
        vol = grid
    img = vol.to_nibabel()
    if not case.endswith("missing_slice"):
        app("import", folder, "--out", out)
    ref = nibabel.load(out)
    assert img.shape == ref.shape == vol.extent
    # NIfTI keeps the affine in float32: equal to that precision (~1e-5 relative)
    np.testing.assert_allclose(corners(img.affine, img.shape), corners(ref.affine, ref.shape),
                               rtol=0, atol=1e-3)
    np.testing.assert_array_equal(np.asanyarray(img.dataobj), np.asanyarray(ref.dataobj))
    # planecast's LPS corners are nibabel's RAS corners with x, y negated
    lps = corners(vol.affine_lps, vol.extent)
    np.testing.assert_allclose(corners(img.affine, img.shape), lps * [-1, -1, 1], atol=1e-9)
    # the view shares the engine's voxels
    assert np.shares_memory(np.asanyarray(img.dataobj), vol.array)
    # back: the app's file through nibabel gives the same volume
    back = planecast.from_nibabel(ref)
    np.testing.assert_array_equal(back.array, vol.array)
    np.testing.assert_allclose(back.origin, vol.origin, atol=1e-3)
    np.testing.assert_allclose(back.spacing, vol.spacing, atol=1e-5)
    np.testing.assert_allclose(back.direction, vol.direction, atol=1e-5)
    exact = planecast.Volume.from_nibabel(img)
    np.testing.assert_allclose(exact.affine_lps, vol.affine_lps, atol=1e-12)
    assert exact.dtype == vol.dtype
