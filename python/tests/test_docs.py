# SPDX-License-Identifier: Apache-2.0 — docs/python.md's example session runs as written (the shell
# block with build/ and data-synthetic/ pointing at this build and checkout), and the module
# installs with `cmake --install` and imports from the prefix.
import os
import re
import subprocess
import sys

from conftest import BIN, BINARY, SOURCE


def blocks(lang):
    with open(os.path.join(SOURCE, "docs", "python.md")) as f:
        text = f.read()
    session = text[text.index("## Example session"):text.index("## The functions")]
    return re.findall(r"```%s\n(.*?)```" % lang, session, re.S)


def test_example_session_runs_as_written(tmp):
    sh, = blocks("sh")
    py, = blocks("python")
    phantom = sh.splitlines()[0].split()
    assert phantom[0] == "build/bin/planecast-phantom"
    phantom[0] = os.path.join(BIN, "planecast-phantom")
    phantom = [os.path.join(SOURCE, a) if a.startswith("data-synthetic/") else a for a in phantom]
    subprocess.run(phantom, cwd=tmp, check=True, capture_output=True)
    env = dict(os.environ, PYTHONPATH=os.path.join(BINARY, "python"))
    p = subprocess.run([sys.executable, "-c", py], cwd=tmp, env=env, capture_output=True,
                       text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    assert "<planecast.Volume 128x128x60 int16" in p.stdout
    assert "(60, 128, 128) int16" in p.stdout
    for f in ("render.png", "session.png"):
        assert os.path.getsize(os.path.join(tmp, f)) > 1000


def test_cmake_install_into_a_prefix(tmp):
    prefix = os.path.join(tmp, "prefix")
    subprocess.run(["cmake", "--install", BINARY, "--prefix", prefix], check=True,
                   capture_output=True)
    site = os.path.join(prefix, "lib", "python%d.%d" % sys.version_info[:2], "site-packages")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = site
    p = subprocess.run([sys.executable, "-c",
                        "import planecast, numpy as np; print(planecast.__file__); "
                        "v = planecast.Volume.from_array(np.zeros((2, 3, 4), np.int16)); "
                        "print(v.extent)"],
                       cwd=tmp, env=env, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert p.stdout.splitlines()[0].startswith(site)
    assert p.stdout.splitlines()[1] == "(4, 3, 2)"


def test_module_is_debians_python():
    # built for, and run by, /usr/bin/python3 with Debian's numpy
    import numpy

    assert os.path.realpath(sys.executable).startswith("/usr/bin/python3")
    assert numpy.__file__.startswith("/usr/lib/python3/dist-packages")
