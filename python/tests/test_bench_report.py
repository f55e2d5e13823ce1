# SPDX-License-Identifier: Apache-2.0 — bench and report through Python against their apps.
import json
import os

import pytest

import planecast
from conftest import app, gridded_volume, write_scene


@pytest.fixture(scope="module")
def scene(study):
    vol = gridded_volume(study("heart-small"), "bench", "v.nrrd")
    return write_scene(os.path.dirname(vol), "v.nrrd", 40, 40, name="tiny.json")[0]


def errors(results):
    return [(p["sampler"], p["plane_family"], p["step_mm"], p["threads"], p["error"])
            for p in results["points"]]


def test_bench_equals_planecast_bench(scene, tmp):
    opts = dict(samplers="trilinear,plane", steps="1,0.5", threads="1", repeat=1)
    out = os.path.join(tmp, "app")
    app("bench", "--scene", scene, "--out", out, "--samplers", opts["samplers"], "--steps",
        opts["steps"], "--threads", opts["threads"], "--repeat", 1, "--no-plots")
    with open(os.path.join(out, "results.json")) as f:
        ref = json.load(f)
    mine = planecast.bench(None, scene, samplers=["trilinear", "plane"], steps=[1, 0.5],
                           threads=[1], repeat=1, out=os.path.join(tmp, "py"))
    assert mine["complete"] is True
    assert len(mine["points"]) == 4
    assert errors(mine) == errors(ref)
    assert os.path.exists(os.path.join(tmp, "py", "results.csv"))
    # a Volume given from Python: the same voxels, the same errors; no output folder kept
    vol = planecast.read(os.path.join(os.path.dirname(scene), "v.nrrd"))
    again = planecast.bench(vol, scene, samplers=("trilinear", "plane"), steps=(1, 0.5),
                            threads=(1,), repeat=1)
    assert errors(again) == errors(ref)
    with pytest.raises(planecast.Error) as ei:
        planecast.bench(None, scene, samplers=["cubic"])
    r = app("bench", "--scene", scene, "--out", os.path.join(tmp, "x"), "--samplers", "cubic",
            check=False)
    assert r.error_line() == "planecast-bench: %s" % ei.value and r.code == ei.value.code


def test_report_equals_planecast_report(study, tmp):
    folder = study("head-small")
    args = dict(size=48, planes=4, bench=False)
    res = planecast.report(folder, os.path.join(tmp, "py"), **args)
    r = app("report", folder, "--out", os.path.join(tmp, "app"), "--size", 48, "--planes", 4,
            "--no-bench")
    first = r.stdout.splitlines()[0]
    assert first == "study %s: region %s (%s)" % (res["key"], res["region"],
                                                   res["region_explanation"])
    assert "%d files" % len(res["outputs"]) in r.stdout.splitlines()[1]
    assert sorted(os.listdir(os.path.join(tmp, "py"))) == sorted(
        os.listdir(os.path.join(tmp, "app")))
    assert "report.html" in res["outputs"]
    with pytest.raises(planecast.Error) as ei:
        planecast.report(folder, os.path.join(tmp, "bad"), region="knee")
    r = app("report", folder, "--out", os.path.join(tmp, "bad"), "--region", "knee", check=False)
    assert r.error_line() == "planecast-report: %s" % ei.value and r.code == ei.value.code


def test_options_are_keyword_objects_checked_as_the_apps_flags():
    # bench and report take their options as objects (bench::SweepConfig,
    # report::ReportOptions), not 15-17 positional arguments; each value checked on assignment
    c = planecast.SweepConfig()
    assert c.samplers == ["trilinear", "plane"] and c.repeat == 5
    c.samplers = ["plane"]
    c.steps = [1.0, 0.5]
    assert c.samplers == ["plane"] and c.steps == [1.0, 0.5]
    with pytest.raises(planecast.Error) as ei:
        c.samplers = ["nope"]
    assert ei.value.kind == "Usage" and "--samplers" in str(ei.value)
    with pytest.raises(planecast.Error) as ei:
        c.steps = [0.0]
    assert "--steps" in str(ei.value)
    o = planecast.ReportOptions()
    assert o.region == "auto" and o.montage_planes == 9
    o.region = "head"
    o.dicom_out = "x"
    assert o.region == "head" and str(o.dicom_out) == "x"
    with pytest.raises(planecast.Error) as ei:
        o.region = "elbow"
    assert ei.value.kind == "Usage"
