# SPDX-License-Identifier: Apache-2.0 — bad input raises planecast.Error with the app's error kind,
# exit code and message (the app prints "planecast-STEP: MESSAGE" and exits with the code).
import os
import re

import pytest

import planecast
from conftest import app, write_scene

KINDS = {2: "Usage", 3: "InputMissing", 4: "BadDicom", 5: "Unsupported", 6: "WriteFailed",
         7: "BadInput", 8: "LimitExceeded", 70: "Internal"}


def same_error(excinfo, result, step):
    e = excinfo.value
    assert isinstance(e, planecast.Error) and isinstance(e, RuntimeError)
    assert result.code != 0
    assert e.code == result.code
    assert e.kind == KINDS[result.code]
    # ITK puts an object address in some messages: the one thing that differs by process
    norm = lambda t: re.sub(r"\(0x[0-9a-f]+\)", "(0x)", t)  # noqa: E731
    assert norm(result.error_line()) == norm("planecast-%s: %s" % (step, e)), result.stderr
    assert e.message == str(e)


def test_missing_and_bad_dicom(tmp, shared_dicom):
    missing = os.path.join(tmp, "nope")
    with pytest.raises(planecast.Error) as ei:
        planecast.import_series(missing, series=None)
    same_error(ei, app("import", missing, "--out", os.path.join(tmp, "x.nrrd"), check=False),
               "import")
    with pytest.raises(planecast.Error) as ei:
        planecast.scan(missing)
    same_error(ei, app("scan", missing, check=False), "scan")
    # a folder of non-DICOM files
    junk = os.path.join(tmp, "junk")
    os.makedirs(junk)
    with open(os.path.join(junk, "a.dcm"), "wb") as f:
        f.write(b"not dicom at all" * 20)
    with pytest.raises(planecast.Error) as ei:
        planecast.import_series(junk, series=None)
    same_error(ei, app("import", junk, "--out", os.path.join(tmp, "x.nrrd"), check=False),
               "import")
    assert ei.value.kind == "BadDicom"
    # several series and no choice; a series index that does not exist
    mixed = os.path.join(shared_dicom, "ct_philips_head_study_mixed_localizer")
    for which in (None, 99):
        extra = [] if which is None else ["--series", which]
        with pytest.raises(planecast.Error) as ei:
            planecast.import_series(mixed, series=which)
        same_error(ei, app("import", mixed, "--out", os.path.join(tmp, "x.nrrd"), *extra,
                           check=False), "import")


def test_bad_volume_file_and_resample_options(tmp, study):
    bad = os.path.join(tmp, "bad.nrrd")
    with open(bad, "w") as f:
        f.write("NRRD0004\ntype: nonsense\n\n")
    with pytest.raises(planecast.Error) as ei:
        planecast.read(bad)
    same_error(ei, app("resample", bad, "--out", os.path.join(tmp, "o.nrrd"), check=False),
               "resample")
    good = os.path.join(tmp, "good.nrrd")
    app("import", study("tilt-plus15"), "--out", good)
    vol = planecast.read(good)
    for kw, flag in ((dict(spacing="0,1,1"), ["--spacing", "0,1,1"]),
                     (dict(interp="cubic"), ["--interp", "cubic"]),
                     (dict(orient="up"), ["--orient", "up"])):
        with pytest.raises(planecast.Error) as ei:
            planecast.resample(vol, **kw)
        same_error(ei, app("resample", good, "--out", os.path.join(tmp, "o.nrrd"), *flag,
                           check=False), "resample")
    # an engine error names the input file, as the app's does: an absurd grid
    with pytest.raises(planecast.Error) as ei:
        planecast.resample(vol, spacing=(0.001, 0.001, 0.001))
    same_error(ei, app("resample", good, "--out", os.path.join(tmp, "o.nrrd"),
                       "--spacing", "0.001,0.001,0.001", check=False), "resample")
    assert ei.value.kind == "LimitExceeded"
    # writing where nothing can be written
    with pytest.raises(planecast.Error) as ei:
        vol.write(os.path.join(tmp, "no", "such", "dir", "v.nrrd"))
    assert ei.value.kind == "WriteFailed"


def test_window_errors(tmp, study):
    folder = study("head-small")
    vol = planecast.import_series(folder)
    out = os.path.join(tmp, "w.png")
    cases = [(dict(preset="nosuch"), ["--preset", "nosuch"]),
             (dict(window=(0, 40)), ["--window", "0,40"]),
             (dict(preset="brain", view="diagonal"), ["--preset", "brain", "--view", "diagonal"]),
             (dict(preset="brain", slice="9999"), ["--preset", "brain", "--slice", "9999"]),
             (dict(preset="brain", bits=12), ["--preset", "brain", "--bits", "12"]),
             (dict(preset="brain", function="cubic"), ["--preset", "brain", "--function", "cubic"]),
             (dict(file_window=5), ["--file-window", "5"])]
    for kw, flags in cases:
        with pytest.raises(planecast.Error) as ei:
            planecast.window(folder if "file_window" in kw else vol, **kw)
        same_error(ei, app("window", folder, "--out", out, *flags, check=False), "window")


def test_render_errors(tmp, study):
    scene, _ = write_scene(tmp, "v.nrrd", name="s.json", colour=1)
    with pytest.raises(planecast.Error) as ei:
        planecast.render(None, scene)
    same_error(ei, app("render", "--scene", scene, "--out", os.path.join(tmp, "o.png"),
                       check=False), "render")
    assert ei.value.kind == "BadInput"
    write_scene(tmp, "v.nrrd", name="s.json")
    for kw, flags in ((dict(sampler="cubic"), ["--sampler", "cubic"]),
                      (dict(step=-1), ["--step", "-1.0"]),
                      (dict(size="0x3"), ["--size", "0x3"]),
                      (dict(size=(20000, 20)), ["--size", "20000x20"]),
                      (dict(repeat=0), ["--repeat", "0"]),
                      ({}, [])):  # the scene's volume file is missing
        with pytest.raises(planecast.Error) as ei:
            planecast.render(None, scene, **kw)
        same_error(ei, app("render", "--scene", scene, "--out", os.path.join(tmp, "o.png"),
                           *flags, check=False), "render")
    with pytest.raises(planecast.Error) as ei:
        planecast.render(None, os.path.join(tmp, "absent.json"))
    same_error(ei, app("render", "--scene", os.path.join(tmp, "absent.json"), "--out",
                       os.path.join(tmp, "o.png"), check=False), "render")
    with pytest.raises(planecast.Error) as ei:
        planecast.render(None, scene, out=os.path.join(tmp, "o.jpg"))
    same_error(ei, app("render", "--scene", scene, "--out", os.path.join(tmp, "o.jpg"),
                       check=False), "render")


def test_from_array_errors():
    import numpy as np

    with pytest.raises(planecast.Error) as ei:
        planecast.Volume.from_array(np.zeros((4, 4), np.int16))
    assert ei.value.kind == "Usage"
    with pytest.raises(planecast.Error) as ei:
        planecast.Volume.from_array(np.zeros((2, 2, 2), np.int16), spacing=(1, 0, 1))
    assert ei.value.kind == "BadInput"
