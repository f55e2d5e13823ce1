# SPDX-License-Identifier: Apache-2.0 — python/tests/test_quality.py: planecast.quality() returns
# the report's CT quality-control metrics as one dict (issue 30); its dose values equal the
# header as dcmdump prints it.
import os
import re
import subprocess

import pytest

import planecast
from conftest import SHARED

HEAD = os.path.join(SHARED, "dicom", "ct_philips_head_tilt_minus18p5")


def dcmdump_value(path, tag):
    out = subprocess.run(["dcmdump", "+P", tag, path], capture_output=True, text=True,
                         check=True).stdout
    m = re.search(r"\) (?:FD|DS|IS) \[?([-0-9.eE+]+)", out)
    return float(m.group(1)) if m else None


@pytest.mark.skipif(not os.path.isdir(HEAD), reason="shared DICOM data not present")
def test_quality_of_the_philips_head(tmp_path):
    q = planecast.quality(HEAD, thumbnails=tmp_path)
    assert q["key"].startswith("PC-") and q["region"] == "head"
    first = os.path.join(HEAD, "I10")
    assert q["dose"]["ctdivol"]["value"] == dcmdump_value(first, "0018,9345")
    assert q["dose"]["ctdivol"]["unit"] == "mGy" and q["dose"]["ctdivol"]["source"] == "header"
    assert q["dose"]["kvp"]["value"] == dcmdump_value(first, "0018,0060")
    assert q["dose"]["mas"]["value"] == dcmdump_value(first, "0018,1152")
    assert q["dose"]["dlp"]["value"] is None and "absent" in q["dose"]["dlp"]["note"]
    names = [r["name"] for r in q["quality"]["rois"]]
    assert "air" in names
    assert all(c["ok"] in (True, False) for c in q["quality"]["hu_checks"])
    assert q["body_mask"]["removed_voxels"] > 0  # the headrest
    assert q["calcium"]["scored"] is False and q["calcium"]["reason"].startswith("not scored")
    assert (tmp_path / "images" / "qc-regions.png").stat().st_size > 0


def test_quality_refuses_a_folder_without_series(tmp_path):
    with pytest.raises(planecast.Error) as e:
        planecast.quality(tmp_path)
    assert e.value.kind in ("Usage", "InputMissing", "BadDicom")
