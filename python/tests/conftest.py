# SPDX-License-Identifier: Apache-2.0 — python/tests/conftest.py: fixtures of the planecast Python
# suite (run by ctest: planecast_python_pytest). Studies are made by planecast-phantom into the
# build tree; the apps are the build tree's (PLANECAST_BIN).
import json
import os
import shutil
import subprocess

import pytest

SOURCE = os.environ.get("PLANECAST_SOURCE_DIR",
                        os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
BINARY = os.environ.get("PLANECAST_BINARY_DIR", os.path.join(SOURCE, "build"))
BIN = os.environ.get("PLANECAST_BIN", os.path.join(BINARY, "bin"))
SHARED = os.environ.get("PLANECAST_SHARED_DIR", os.path.join(SOURCE, "..", "shared"))
SCENES = os.path.join(SOURCE, "data-synthetic", "scenes")
WORK = os.path.join(BINARY, "python-tests")


def pytest_sessionfinish(session, exitstatus):
    # "No tests collected" (exit 5) must fail the ctest entry, never pass quietly.
    if exitstatus == 5:
        session.exitstatus = 1


class AppResult:
    def __init__(self, p):
        self.code = p.returncode
        self.stdout = p.stdout
        self.stderr = p.stderr

    def error_line(self):
        lines = [l for l in self.stderr.splitlines() if l.strip()]
        return lines[-1] if lines else ""


def app(name, *args, check=True):
    """Runs build/bin/planecast-NAME; check=True asserts exit 0."""
    exe = os.path.join(BIN, "planecast-" + name)
    env = dict(os.environ, PLANECAST_QUIET="1")
    p = subprocess.run([exe, *map(str, args)], capture_output=True, text=True, env=env,
                       timeout=900)
    r = AppResult(p)
    if check:
        assert r.code == 0, "planecast-%s %s: exit %d: %s" % (name, args, r.code, r.stderr)
    return r


def _study(name):
    out = os.path.join(WORK, "studies", name)
    stamp = out + ".done"
    scene = os.path.join(SCENES, name + ".json")
    if not (os.path.exists(stamp) and os.path.getmtime(stamp) >= os.path.getmtime(scene)):
        os.makedirs(os.path.dirname(out), exist_ok=True)
        app("phantom", "--scene", scene, "--out", out, "--force")
        open(stamp, "w").close()
    return out


@pytest.fixture(scope="session")
def study():
    """planecast-phantom studies by scene name (made once per build tree)."""
    return _study


@pytest.fixture(scope="session")
def shared_dicom():
    d = os.path.join(SHARED, "dicom")
    if not os.path.isdir(d):
        pytest.skip("../shared/dicom is not present")
    return d


@pytest.fixture()
def tmp(tmp_path):
    return str(tmp_path)


def load_json(path):
    with open(path) as f:
        return json.load(f)


def gridded_volume(study_dir, folder, name):
    """`study_dir` imported and resampled onto an LPS grid by the apps, once: WORK/folder/name
    (a file scenes name)."""
    d = os.path.join(WORK, folder)
    os.makedirs(d, exist_ok=True)
    vol = os.path.join(d, name)
    if not os.path.exists(vol):
        acq = os.path.join(d, "acq-" + name)
        app("import", study_dir, "--out", acq)
        app("resample", acq, "--out", vol, "--orient", "lps")
    return vol


def write_scene(folder, volume, width=80, height=64, name="scene.json", **extra):
    """A CT-Bone render scene of `volume` in folder/name (the one place the tests write one);
    returns its path and the scene as a dict."""
    scene = {"volume": volume, "transfer_function": "CT-Bone",
             "image": {"width": width, "height": height}}
    scene.update(extra)
    path = os.path.join(folder, name)
    with open(path, "w") as f:
        json.dump(scene, f)
    return path, scene


def read_png(path):
    import numpy as np
    from PIL import Image

    return np.asarray(Image.open(path))


def file_bytes(path):
    with open(path, "rb") as f:
        return f.read()


@pytest.fixture(scope="session", autouse=True)
def _work():
    os.makedirs(WORK, exist_ok=True)
    yield
    shutil.rmtree(os.path.join(WORK, "tmp"), ignore_errors=True)
