# SPDX-License-Identifier: Apache-2.0 — scan, import_series, read/write, Volume, resample and window
# against the apps' own outputs, voxel for voxel and image for image.
import json
import os

import numpy as np
import pytest

import planecast
from conftest import app, file_bytes, load_json, read_png


def app_import(folder, out, *extra):
    app("import", folder, "--out", out, *extra)
    return planecast.read(out)


def same_geometry(a, b):
    # a volume file keeps the geometry to the last bit or two (ITK's text/float formats)
    assert a.extent == b.extent
    assert a.dtype == b.dtype
    np.testing.assert_allclose(a.spacing, b.spacing, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(a.origin, b.origin, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(a.direction, b.direction, rtol=0, atol=1e-12)


def test_scan_fields_are_the_apps(study, shared_dicom):
    for folder in (study("mixed-folder"),
                   os.path.join(shared_dicom, "ct_philips_head_study_mixed_localizer")):
        series = planecast.scan(folder)
        doc = json.loads(app("scan", folder, "--json").stdout)
        assert [s.to_dict() for s in series] == doc["series"]
        assert len(series) >= 2
        for s, e in zip(series, doc["series"]):
            assert s.index == e["index"] and s.series_uid == e["series_uid"]
            assert s.files == e["files"] and s.importable == e["importable"]
            assert s.modality == e["metadata"]["modality"]
        assert planecast.scan.last_report["skipped"] == doc["skipped"]


@pytest.mark.parametrize("case", ["study:head-small", "study:tilt-plus15", "study:missing-slice",
                                  "shared:ct_philips_head_tilt_minus18p5",
                                  "shared:ct_tcia_pancreas_reversed_missing_slice",
                                  "shared:mr_siemens_t1_sag_j2k_fragmented"])
def test_import_equals_planecast_import(case, study, shared_dicom, tmp):
    kind, name = case.split(":")
    folder = study(name) if kind == "study" else os.path.join(shared_dicom, name)
    vol = planecast.import_series(folder, series=None)
    out = os.path.join(tmp, "x.nrrd")
    ref = app_import(folder, out)
    same_geometry(vol, ref)
    assert vol.array.dtype == ref.array.dtype and vol.array.shape == ref.array.shape
    np.testing.assert_array_equal(vol.array, ref.array)
    # the sidecar and the warnings are the app's
    assert vol.metadata == load_json(os.path.join(tmp, "x.json"))
    printed = [l for l in app("import", folder, "--out", os.path.join(tmp, "y.nrrd")).stderr
               .splitlines() if ": warning: " in l]
    assert ["planecast-import: warning: %s: %s" % (w["kind"], w["message"])
            for w in vol.warnings] == printed
    # acquired slice positions: one per slice, on the volume's k axis from the origin
    pos = vol.slice_positions
    assert pos.shape == (vol.extent[2], 3)
    np.testing.assert_allclose(pos[0], vol.origin, atol=1e-6)


def test_array_is_a_view_of_the_engine_voxels(study):
    vol = planecast.import_series(study("head-small"))
    a = vol.array
    assert a.__array_interface__["data"][0] == vol._data_ptr
    assert vol.array.__array_interface__["data"][0] == vol._data_ptr
    assert a.shape == tuple(reversed(vol.extent)) and a.dtype == np.int16
    assert a.flags["C_CONTIGUOUS"] and not a.flags["OWNDATA"]
    old = int(a[3, 4, 5])
    a[3, 4, 5] = old + 7  # writes reach the engine's volume
    assert int(vol.array[3, 4, 5]) == old + 7
    a[3, 4, 5] = old
    # the view keeps the volume alive
    del vol
    assert int(a[3, 4, 5]) == old


def test_affines_and_index_order(study):
    vol = planecast.import_series(study("oblique"))
    A = vol.affine_lps
    D, s, o = vol.direction, np.array(vol.spacing), np.array(vol.origin)
    i, j, k = 5, 7, 3
    np.testing.assert_allclose(A @ [i, j, k, 1], np.r_[o + D @ (s * [i, j, k]), 1])
    np.testing.assert_allclose(vol.affine_ras, np.diag([-1, -1, 1, 1]) @ A)
    assert vol.array[k, j, i] == vol.array.transpose(2, 1, 0)[i, j, k]


def test_read_write_roundtrip_and_from_array(study, tmp):
    vol = planecast.import_series(study("head-small"))
    for ext in (".nrrd", ".mha", ".nii.gz"):
        p = os.path.join(tmp, "v" + ext)
        vol.write(p)
        back = planecast.read(p)
        np.testing.assert_array_equal(back.array, vol.array)
        np.testing.assert_allclose(back.origin, vol.origin, atol=1e-4)
        np.testing.assert_allclose(back.spacing, vol.spacing, atol=1e-6)
    copy = planecast.Volume.from_array(vol.array.copy(), vol.spacing, vol.origin, vol.direction)
    same_geometry(copy, vol)
    np.testing.assert_array_equal(copy.array, vol.array)
    f = planecast.Volume.from_array(vol.array.astype(np.float64), vol.spacing)
    assert f.dtype == "float32" and f.array.dtype == np.float32
    # non-contiguous input is accepted (copied in C order)
    t = planecast.Volume.from_array(vol.array[:, ::2, :], (1, 2, 1))
    np.testing.assert_array_equal(t.array, vol.array[:, ::2, :])


@pytest.mark.parametrize("args", [dict(spacing="iso", interp="linear", orient="lps"),
                                  dict(spacing=(1.5, 1.5, 2.0), interp="nearest", orient="ras"),
                                  dict(spacing="keep", interp="bspline", orient="keep")])
def test_resample_equals_planecast_resample(args, study, shared_dicom, tmp):
    for folder in (study("tilt-plus15"), os.path.join(shared_dicom, "ct_philips_head_tilt_minus18p5")):
        src = os.path.join(tmp, "in.nrrd")
        vol = app_import(folder, src)
        mine = planecast.resample(vol, threads=2, **args)
        sp = args["spacing"] if isinstance(args["spacing"], str) else ",".join(
            repr(float(v)) for v in args["spacing"])
        out = os.path.join(tmp, "out.nrrd")
        side = os.path.join(tmp, "out.json")
        app("resample", src, "--out", out, "--spacing", sp, "--interp", args["interp"],
            "--orient", args["orient"], "--sidecar", side)
        ref = planecast.read(out)
        same_geometry(mine, ref)
        np.testing.assert_array_equal(mine.array, ref.array)
        assert mine.metadata == load_json(side)


def test_resample_with_acquired_positions_equals_slice_offsets(study, tmp):
    folder = study("missing-slice")
    vol = planecast.import_series(folder)
    src = os.path.join(tmp, "in.nrrd")
    vol.write(src)
    offsets = os.path.join(tmp, "pos.json")
    with open(offsets, "w") as f:
        json.dump({"slice_positions_lps_mm": vol.slice_positions.tolist()}, f)
    out = os.path.join(tmp, "out.nrrd")
    app("resample", src, "--out", out, "--slice-offsets", offsets)
    mine = planecast.resample(vol, slice_positions=True)
    ref = planecast.read(out)
    same_geometry(mine, ref)
    np.testing.assert_array_equal(mine.array, ref.array)
    assert mine.warnings and all(w["kind"] == "resample" for w in mine.warnings)


@pytest.mark.parametrize("opts", [
    dict(preset="brain"),
    dict(window=(400, 40), view="coronal", slice="10"),
    dict(preset="bone", view="sagittal", slice="-5mm", function="sigmoid"),
    dict(preset="subdural", view="oblique:0.2,0.1,1", montage=4),
    dict(window=(80, 40), bits=16, ext=".tif"),
])
def test_window_equals_planecast_window(opts, study, tmp):
    opts = dict(opts)
    ext = opts.pop("ext", ".png")
    folder = study("head-small")
    vol = planecast.import_series(folder)
    args = []
    for k, v in opts.items():
        flag = "--" + k.replace("_", "-")
        args += [flag, "%g,%g" % v if k == "window" else v]
    ref_path = os.path.join(tmp, "app" + ext)
    app("window", folder, "--out", ref_path, *args)
    mine_path = os.path.join(tmp, "py" + ext)
    img = planecast.window(vol, out=mine_path, **opts)
    assert img.dtype == (np.uint16 if opts.get("bits") == 16 else np.uint8)
    assert file_bytes(mine_path) == file_bytes(ref_path)
    if ext == ".png":
        np.testing.assert_array_equal(img, read_png(ref_path))
    # a folder or a file path works like the app's IN
    np.testing.assert_array_equal(planecast.window(folder, **opts), img)


def test_window_file_window(shared_dicom, tmp):
    # The acquired view (issue 25 point 2): the stored slice, as planecast-window --view acquired
    # shows it, from an imported Volume and from the folder alike
    for name, k in (("ct_philips_head_tilt_minus18p5", 3), ("ct_tcia_pancreas_reversed_missing_slice", 20)):
        folder = os.path.join(shared_dicom, name)
        vol = planecast.import_series(folder)
        ref = os.path.join(tmp, "a.png")
        app("window", folder, "--out", ref, "--file-window", "0", "--view", "acquired",
            "--slice", str(k))
        img = planecast.window(vol, file_window=0, view="acquired", slice=k,
                               out=os.path.join(tmp, "b.png"))
        assert file_bytes(os.path.join(tmp, "b.png")) == file_bytes(ref)
        assert img.shape == (vol.array.shape[1], vol.array.shape[2]) == read_png(ref).shape
        np.testing.assert_array_equal(
            planecast.window(folder, file_window=0, view="acquired", slice=k), img)


def test_window_presets_are_the_apps():
    listed = json.loads(app("window", "--list", "--json").stdout)["window_presets"]
    assert planecast.window_presets() == listed
