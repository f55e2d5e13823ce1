#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0 — python/bench/overhead.py: planecast.render's overhead over
# planecast-render's ray casting on head-paper (docs/python.md "Overhead"). Makes the study and
# volume under BUILD/python-bench once, then interleaves, round by round, one planecast-render
# run (--repeat R, its --json median ray-casting seconds) and R timed planecast.render calls
# (the wall time of each whole call, volume already in memory; median), so that machine load
# hits both alike. Prints one line per round and the medians.
import argparse
import json
import os
import statistics
import subprocess
import sys
import time


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True, env=dict(os.environ, PLANECAST_QUIET="1"))
    if p.returncode != 0:
        sys.exit("%s: exit %d: %s" % (cmd[0], p.returncode, p.stderr))
    return p.stdout


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--build", default="build")
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--study", default="head-paper")
    a = ap.parse_args()
    build = os.path.abspath(a.build)
    src = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    sys.path.insert(0, os.path.join(build, "python"))
    import planecast

    work = os.path.join(build, "python-bench")
    os.makedirs(work, exist_ok=True)
    study = os.path.join(work, a.study)
    vol_path = os.path.join(work, a.study + ".nrrd")
    if not os.path.exists(vol_path):
        run([os.path.join(build, "bin", "planecast-phantom"), "--scene",
             os.path.join(src, "data-synthetic", "scenes", a.study + ".json"), "--out", study,
             "--force"])
        run([os.path.join(build, "bin", "planecast-import"), study, "--out", vol_path])
    scene_path = os.path.join(work, "scene.json")
    scene = {"volume": os.path.basename(vol_path), "transfer_function": "CT-Bone"}
    with open(scene_path, "w") as f:
        json.dump(scene, f)
    vol = planecast.read(vol_path)
    print("%s: %s, scene %s, threads %d, %d rounds x %d renders" %
          (a.study, vol, json.dumps(scene), a.threads, a.rounds, a.repeat))
    app_s, py_s, py_engine, extra = [], [], [], []
    out = os.path.join(work, "overhead.png")
    for r in range(a.rounds):
        j = json.loads(run([os.path.join(build, "bin", "planecast-render"), "--scene", scene_path,
                            "--out", out, "--threads", str(a.threads), "--repeat",
                            str(a.repeat), "--json"]))
        app_s.append(j["seconds"])
        planecast.render(vol, scene_path, threads=a.threads)  # warm-up, as the app's
        walls, engine = [], []
        for _ in range(a.repeat):
            t0 = time.perf_counter()
            _, st = planecast.render(vol, scene_path, threads=a.threads)
            walls.append(time.perf_counter() - t0)
            engine.append(st["seconds"])
            extra.append(walls[-1] - st["seconds"])  # all the call adds to its ray casting
        py_s.append(statistics.median(walls))
        py_engine.append(statistics.median(engine))
        print("round %d: planecast-render ray casting %.4f s | planecast.render whole call "
              "%.4f s (its ray casting %.4f s) | ratio %.4f" %
              (r + 1, app_s[-1], py_s[-1], py_engine[-1], py_s[-1] / app_s[-1]))
    ma, mp, me = (statistics.median(x) for x in (app_s, py_s, py_engine))
    print("median: planecast-render %.4f s, planecast.render %.4f s (ray casting %.4f s): "
          "overhead %+.2f %%" % (ma, mp, me, 100.0 * (mp / ma - 1.0)))
    print("planecast.render beyond its own ray casting (scene, renderer set-up, numpy "
          "wrapping): median %.2f ms = %.3f %% of planecast-render's ray casting" %
          (1e3 * statistics.median(extra), 100.0 * statistics.median(extra) / ma))


if __name__ == "__main__":
    main()
