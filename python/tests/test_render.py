# SPDX-License-Identifier: Apache-2.0 — render: the same volume and scene give byte-identical
# images through planecast-render and through Python; a numpy-made volume renders; the GIL is
# released while the engine works; threads= as in the app.
import json
import os
import re
import threading
import time

import numpy as np
import pytest

import planecast
from conftest import app, file_bytes, gridded_volume, write_scene


@pytest.fixture(scope="module")
def gridded(study):
    """head-small imported and resampled onto an LPS grid by the apps (a file scenes name)."""
    return gridded_volume(study("head-small"), "render", "head-small.nrrd")


@pytest.mark.parametrize("flags", [{}, {"sampler": "plane"},
                                   {"sampler": "plane", "step": "crossings", "plane_family": "z"},
                                   {"sampler": "plane", "plane_interp": "paper", "step": 0.75},
                                   {"mode": "mip", "size": (48, 40)},
                                   {"sampler": "plane", "mode": "mip", "step": "knots",
                                    "size": (48, 40)},
                                   {"classification": "pre"}])
def test_png_byte_identical_to_planecast_render(flags, gridded, tmp):
    scene, _ = write_scene(tmp, gridded)
    args = []
    for k, v in flags.items():
        args += ["--" + k.replace("_", "-"), "%dx%d" % v if k == "size" else v]
    ref = os.path.join(tmp, "app.png")
    r = app("render", "--scene", scene, "--out", ref, "--threads", 2, "--json", *args)
    app_stats = json.loads(r.stdout)
    mine = os.path.join(tmp, "py.png")
    rgba, stats = planecast.render(planecast.read(gridded), scene, out=mine, threads=2, **flags)
    assert file_bytes(mine) == file_bytes(ref)
    assert rgba.dtype == np.float32 and rgba.shape == (stats["height"], stats["width"], 4)
    # the image says what was rendered: "crossings", "knots" or the step in mm
    if flags.get("step") in ("crossings", "knots"):
        assert stats["image_metadata"]["planecast:step"] == flags["step"]
    # every field of the app's --json line, from the same scene::render_stats_json (issue 25)
    assert set(app_stats) <= set(stats), set(app_stats) - set(stats)
    for key in ("sampler", "plane_interp", "plane_family", "plane_stride", "step",
                "classification", "mode", "width", "height", "threads", "samples", "rays_hit",
                "volume_bytes", "extra_bytes", "nonfinite_replaced"):
        assert stats[key] == app_stats[key], key
    assert stats["out"] == mine and isinstance(stats["warnings"], list)
    # the scene's own volume (volume=None) and the Python-written file: the same again
    rgba2, _ = planecast.render(None, scene, threads=2, **flags)
    np.testing.assert_array_equal(rgba2, rgba)
    planecast.write_image(rgba2, os.path.join(tmp, "again.png"), stats["image_metadata"])
    assert file_bytes(os.path.join(tmp, "again.png")) == file_bytes(ref)


def test_exr_and_dicom_folder_scene(study, tmp):
    # A scene naming a DICOM folder: imported and resampled on the fly by the scene library
    scene, _ = write_scene(tmp, study("tilt-plus15"))
    ref = os.path.join(tmp, "app.exr")
    app("render", "--scene", scene, "--out", ref, "--threads", 2)
    rgba, stats = planecast.render(None, scene, out=os.path.join(tmp, "py.exr"), threads=2)
    # OpenEXR stamps capDate (the write time) into every file, the app's too: mask it
    def undated(path):
        return re.sub(rb"capDate\x00string\x00\x13\x00\x00\x00.{19}", b"capDate", file_bytes(path),
                      flags=re.S)

    assert undated(os.path.join(tmp, "py.exr")) == undated(ref)
    assert b"capDate" in undated(ref)
    assert any("series" in n for n in stats["notes"])


def test_scene_dict_and_numpy_volume(gridded, tmp):
    vol = planecast.read(gridded)
    scene, d = write_scene(tmp, gridded)
    ref, _ = planecast.render(vol, scene, threads=2)
    del d["volume"]
    rgba, _ = planecast.render(vol, d, threads=2)  # a dict without "volume"
    np.testing.assert_array_equal(rgba, ref)
    # the same voxels and geometry built from numpy render the same image
    copy = planecast.Volume.from_array(np.array(vol.array), vol.spacing, vol.origin,
                                       vol.direction)
    rgba, _ = planecast.render(copy, d, threads=2)
    np.testing.assert_array_equal(rgba, ref)
    # a volume made from scratch in numpy: a bone-dense ball in air
    k, j, i = np.mgrid[0:40, 0:48, 0:48]
    ball = np.where((i - 24) ** 2 + (j - 24) ** 2 + (k - 20) ** 2 < 15 ** 2, 1200, -1000)
    v = planecast.Volume.from_array(ball.astype(np.int16), (1.0, 1.0, 1.0), (-24.0, -24.0, -20.0))
    rgba, stats = planecast.render(v, {"transfer_function": "CT-Bone",
                                       "image": {"width": 64, "height": 64}})
    assert stats["rays_hit"] > 0
    assert rgba[32, 32, 3] > 0.9 and rgba[0, 0, 3] == pytest.approx(1.0)  # opaque background
    assert rgba[32, 32, :3].sum() > rgba[0, 0, :3].sum()


def test_threads_and_gil_released(gridded):
    vol = planecast.read(gridded)
    scene = {"transfer_function": "CT-Bone", "image": {"width": 160, "height": 160},
             "step": 0.2}
    one, s1 = planecast.render(vol, scene, threads=1)
    two, s2 = planecast.render(vol, scene, threads=2)
    assert s1["threads"] == 1 and s2["threads"] == 2
    np.testing.assert_array_equal(one, two)
    # While the engine renders in another thread, this one keeps running Python code
    done = threading.Event()
    ticks = [0]

    def work():
        planecast.render(vol, scene, threads=1, repeat=3)
        done.set()

    t = threading.Thread(target=work)
    start = time.perf_counter()
    t.start()
    time.sleep(0.01)
    while not done.is_set():
        ticks[0] += 1
    t.join()
    elapsed = time.perf_counter() - start
    assert elapsed > 0.05
    assert ticks[0] > 1000, "the render held the GIL"
