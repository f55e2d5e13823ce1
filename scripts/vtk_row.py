#!/usr/bin/env python3
"""One row of scripts/render-vs-vtk.sh's table from a planecast-bench results.json.

    vtk_row.py "head mip" THREADS VTK_SECONDS results.json

The plane sampler's best configuration is the fastest plane point (any stride, step, knots,
crossings, classification) whose RMSE against the reference is at most the trilinear sampler's
at 0.3 mm (VTK's step): equal or lower error. When no plane point gets there, the most accurate
one is shown, marked "(higher error)", and the target is not met.
"""
import json
import sys

TARGETS = {"head mip": 0.15, "head bone": 0.25, "heart soft": 0.25}  # issue 12, 2 threads


def label(p):
    s = p["sampler"]
    if s != "trilinear":
        s += "/" + p["plane_family"]
        if p.get("plane_stride", 1) != 1:
            s += "/s%d" % p["plane_stride"]
    return f"{s}/{p['classification']} @ {p['step_mm']}"


def main():
    wl, th, vtk, path = sys.argv[1], sys.argv[2], float(sys.argv[3]), sys.argv[4]
    pts = json.load(open(path))["points"]
    t = lambda p: p["seconds"]["median"]
    r = lambda p: p["error"]["rmse"]
    tri = next(p for p in pts if p["sampler"] == "trilinear" and p["step_mm"] == 0.3)
    pl = next(p for p in pts if p["sampler"] == "plane" and p["step_mm"] == 0.3
              and p.get("plane_stride", 1) == 1 and p["classification"] == "post")
    planes = [p for p in pts if p["sampler"] != "trilinear"]
    ok = [p for p in planes if r(p) <= r(tri)]
    best = min(ok, key=t) if ok else min(planes, key=r)
    ratio = t(best) / vtk
    tg = TARGETS.get(wl)
    met = "–" if tg is None or th != "2" else ("yes" if ratio <= tg and ok else "no")
    print(f"| {wl} | {th} | {vtk:.3f} | {t(tri):.3f} ({r(tri):.3g}) | {t(pl):.3f} ({r(pl):.3g}) | "
          f"{label(best)}{'' if ok else ' (higher error)'} | {t(best):.3f} ({r(best):.3g}) | "
          f"{ratio:.2f} | {'<= %.2f' % tg if tg else '–'} | {met} | {t(tri) / t(best):.2f} |")


if __name__ == "__main__":
    main()
