# SPDX-License-Identifier: Apache-2.0 — planecast/_interop.py: Volume <-> nibabel (RAS affines),
# and the Volume conveniences written in Python (affine_ras, metadata, repr).
import json

import numpy as np

from ._planecast import Volume

# LPS -> RAS: x and y change sign (NIfTI and nibabel use RAS+ world coordinates).
_LPS_TO_RAS = np.diag([-1.0, -1.0, 1.0, 1.0])


def _affine_ras(self):
    """4x4 voxel (i, j, k, 1) -> RAS mm: what nibabel expects with array.transpose(2, 1, 0)."""
    return _LPS_TO_RAS @ self.affine_lps


def _metadata(self):
    """The import sidecar (planecast-import's JSON) or the resample transform, as a dict."""
    text = self._metadata_json
    return json.loads(text) if text else {}


def _repr(self):
    return "<planecast.Volume {}x{}x{} {} spacing=({:.4g}, {:.4g}, {:.4g}) mm{}>".format(
        *self.extent, self.dtype, *self.spacing, " from " + self.source if self.source else "")


def to_nibabel(volume):
    """A nibabel Nifti1Image viewing the volume's voxels (array.transpose(2, 1, 0), no copy)
    with affine_ras: every voxel has the same world position as in planecast (LPS <-> RAS)."""
    import nibabel

    # As planecast-import: NIfTI's affine cannot hold an unevenly spaced stack's true positions
    positions = np.asarray(volume.slice_positions, dtype=float)
    lps = np.asarray(volume.affine_lps, dtype=float)
    grid = np.array([(lps @ [0, 0, k, 1])[:3] for k in range(len(positions))])
    spacing_k = float(volume.spacing[2])
    if len(positions) == volume.extent[2] and np.abs(positions - grid).max() > 0.1 * spacing_k:
        raise ValueError(
            "%s: NIfTI cannot keep an unevenly spaced stack's slice positions; resample the "
            "volume to a regular grid first (planecast.resample(volume, slice_positions=True))"
            % (volume.source or "<array>"))
    img = nibabel.Nifti1Image(volume.array.transpose(2, 1, 0), volume.affine_ras)
    # scanner-based codes, as planecast-import's NIfTI (ITK) has; img.affine stays exact
    img.set_qform(volume.affine_ras, code=1, update_affine=False)
    img.set_sform(volume.affine_ras, code=1, update_affine=False)
    return img


def from_nibabel(image):
    """A Volume from a nibabel image (3-D): int16 data stays int16 (scaled data becomes
    float32), the RAS affine becomes LPS origin, spacing and direction."""
    data = np.asanyarray(image.dataobj)
    if data.ndim != 3:
        from ._planecast import Error  # noqa: F401  (message mirrors Volume.from_array)
        raise ValueError("from_nibabel: expected a 3-D image, got %d-D" % data.ndim)
    if data.dtype != np.int16:
        data = data.astype(np.float32, copy=False)
    lps = _LPS_TO_RAS @ np.asarray(image.affine, dtype=float)
    linear = lps[:3, :3]
    spacing = np.linalg.norm(linear, axis=0)
    direction = linear / spacing
    return Volume.from_array(np.ascontiguousarray(data.transpose(2, 1, 0)),
                             spacing=tuple(spacing), origin=tuple(lps[:3, 3]),
                             direction=direction)


Volume.affine_ras = property(_affine_ras)
Volume.metadata = property(_metadata)
Volume.__repr__ = _repr
Volume.to_nibabel = to_nibabel
Volume.from_nibabel = staticmethod(from_nibabel)
