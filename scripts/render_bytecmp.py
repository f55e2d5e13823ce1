#!/usr/bin/env python3
"""Byte comparison of two planecast-render binaries (scripts/render-bytecmp.sh is the entry).

Writes synthetic volumes (int16 and float32 with NaN/Inf, oblique, anisotropic; a one-voxel
thick slab; an x extent of 1, which takes the scalar code) and several hundred scenes under
WORK, renders each scene with OLD and NEW into WORK/old and WORK/new (EXR, linear float, so
every bit of every pixel counts) and compares the image bytes, the exit code, stderr and the
--json statistics without their timings (samples, rays hit, table bytes). The cases cover every
mode, projection, sampler, step mode (mm, crossings, knots), plane stride, in-plane formula,
plane family, classification, effect and a camera inside the volume; refusals (e.g. knots with
post composite) must be refused identically. OLD's outputs are reused while OLD is unchanged.
Prints `N identical, M refused identically, K differ` last; exit 1 when K > 0.
"""
import argparse
import concurrent.futures
import hashlib
import json
import math
import os
import struct
import subprocess
import sys

TIMING_KEYS = {"seconds", "seconds_all", "prepare_seconds", "preint_build_seconds",
               "samples_per_second", "samples_per_second_per_thread", "out"}


def lcg(seed):
    x = seed
    while True:
        x = (1103515245 * x + 12345) & 0x7FFFFFFF
        yield x / 0x7FFFFFFF


def write_nrrd(path, dims, spacing, rot_deg, origin, values, kind):
    c, s = math.cos(math.radians(rot_deg)), math.sin(math.radians(rot_deg))
    dirs = [(spacing[0] * c, spacing[0] * s, 0.0), (-spacing[1] * s, spacing[1] * c, 0.0),
            (0.0, 0.0, spacing[2])]
    hdr = ["NRRD0004", f"type: {'short' if kind == 'h' else 'float'}", "dimension: 3",
           "space: left-posterior-superior", "sizes: %d %d %d" % tuple(dims),
           "space directions: " + " ".join("(%r,%r,%r)" % d for d in dirs),
           "kinds: domain domain domain", "endian: little", "encoding: raw",
           "space origin: (%r,%r,%r)" % tuple(origin), "", ""]
    with open(path, "wb") as f:
        f.write("\n".join(hdr).encode())
        f.write(struct.pack("<%d%s" % (len(values), kind), *values))


def phantom(dims, floating, seed):
    rnd = lcg(seed)
    nx, ny, nz = dims
    out = []
    for k in range(nz):
        for j in range(ny):
            for i in range(nx):
                x = (i + 0.5) / nx - 0.5
                y = (j + 0.5) / ny - 0.5
                z = (k + 0.5) / nz - 0.5 if nz > 1 else 0.0
                r2 = (x / 0.45) ** 2 + (y / 0.4) ** 2 + (z / 0.45) ** 2
                v = -1000.0
                if r2 < 1.0:
                    v = 40.0 + 60.0 * (next(rnd) - 0.5) + 400.0 * x
                if (x - 0.1) ** 2 + (y + 0.05) ** 2 + z ** 2 < 0.03:
                    v = 1200.0 + 300.0 * y
                if (x + 0.15) ** 2 + (z - 0.1) ** 2 < 0.004:
                    v = 300.0
                out.append(v + (0.37 * next(rnd) if floating else 0.0) if floating else int(v))
    if floating and len(out) > 20:
        out[len(out) // 2] = float("nan")
        out[len(out) // 3] = float("inf")
        out[len(out) // 5] = float("-inf")
    return out


def volumes(work):
    vols = {
        "i16": ((36, 30, 26), (0.7, 0.9, 1.3), 17.0, "h"),
        "f32": ((30, 28, 22), (0.8, 0.8, 1.1), -9.0, "f"),
        "slab": ((34, 30, 1), (0.6, 0.6, 2.0), 0.0, "h"),
        "xone": ((1, 30, 26), (0.8, 0.7, 0.9), 0.0, "h"),
    }
    for name, (dims, sp, rot, kind) in vols.items():
        path = os.path.join(work, name + ".nrrd")
        if not os.path.exists(path):
            origin = [-dims[a] * sp[a] / 2 for a in range(3)]
            write_nrrd(path, dims, sp, rot, origin, phantom(dims, kind == "f", len(name)), kind)
    return list(vols)


GOP_TF = {"name": "gop", "scalar_opacity": [[-500, 0], [0, 0.2], [900, 0.8], [2000, 0.9]],
          "color": [[-500, 0.2, 0.1, 0.1], [400, 0.9, 0.6, 0.4], [2000, 1, 1, 1]],
          "gradient_opacity": [[0, 0.0], [200, 1.0]]}

CAMERAS = {
    "oblique": {"view": "anterior", "azimuth": 30, "elevation": 20},
    "ortho": {"view": "left", "azimuth": -50, "elevation": 10, "projection": "orthographic"},
    "inside": {"eye": [0.5, -1.0, 0.3], "target": [3, 100, 5], "up": [0, 0, 1], "fov": 90},
    "axis": {"view": "superior", "azimuth": 0, "elevation": 0, "projection": "orthographic"},
}

# sampler, step, interp, stride, family
SAMPLERS = [
    ("trilinear", 0.5, None, None, None), ("trilinear", 0.37, None, None, None),
    ("plane", 0.5, "bilinear", 1, "most"), ("plane", 0.5, "paper", 1, "most"),
    ("plane", "crossings", "bilinear", 1, "most"), ("plane", "crossings", "paper", 1, "fewest"),
    ("plane", "knots", "bilinear", 1, "most"), ("plane", "knots", "paper", 1, "most"),
    ("plane", 0.4, "bilinear", 2, "y"), ("plane", "knots", "bilinear", 3, "most"),
    ("plane", "crossings", "paper", 2, "z"), ("plane", "knots", "paper", 4, "x"),
]
MODES = [("composite", "post"), ("composite", "pre"), ("composite", "preintegrated"),
         ("mip", "post"), ("minip", "post"), ("average", "post")]
EFFECTS = [
    {}, {"empty_space_skipping": True}, {"early_termination": 0.9},
    {"shading": True}, {"gradient_opacity": True},
    {"jitter": {"seed": 7}, "clip": {"planes": [{"point": [0, 0, 0], "normal": [0.2, 0, -1]}]}},
    {"clip": {"box": {"min": [-8, -9, -6], "max": [9, 6, 7]}}, "empty_space_skipping": True},
    {"empty_space_skipping": True, "early_termination": 0.95, "shading": True,
     "jitter": {"seed": 3}},
]


def scenes():
    """(name, scene dict) for every case."""
    out = []

    def add(tag, vol, sam, mode, eff, cam, size=(40, 34)):
        sampler, step, interp, stride, family = sam
        sc = {"volume": "../" + vol + ".nrrd", "transfer_function": "CT-Bone",
              "camera": CAMERAS[cam], "image": {"width": size[0], "height": size[1],
                                                "background": [0.1, 0.2, 0.3, 1]},
              "sampler": sampler, "step": step, "mode": mode[0], "classification": mode[1]}
        if interp:
            sc.update({"plane_interp": interp, "plane_stride": stride, "plane_family": family})
        if mode[0] in ("mip", "minip"):
            sc["transfer_function"] = "CT-MIP"
        if eff:
            sc["effects"] = eff
            if "gradient_opacity" in eff:
                sc["transfer_function"] = GOP_TF
        out.append(("%s-%s-%d" % (tag, vol, len(out)), sc))

    # Every sampler x mode, no effect, on the two full volumes and two cameras
    for vol, cam in (("i16", "oblique"), ("f32", "ortho")):
        for sam in SAMPLERS:
            for mode in MODES:
                add("base", vol, sam, mode, {}, cam)
    # Every sampler x mode with an effect set and camera that rotate over the cases
    n = 0
    for vol in ("i16", "f32"):
        for sam in SAMPLERS:
            for mode in MODES:
                n += 1
                add("fx", vol, sam, mode, EFFECTS[1 + n % (len(EFFECTS) - 1)],
                    list(CAMERAS)[n % len(CAMERAS)])
    # Hard cases: the slab, an x extent of 1 (scalar code), axis-aligned rays, a camera inside
    for vol in ("slab", "xone"):
        for i, sam in enumerate(SAMPLERS):
            for j, mode in enumerate(MODES[::2] + MODES[1::2][1:]):
                if (i + j) % 2 == 0:
                    add("hard", vol, sam, mode, EFFECTS[(i + j) % len(EFFECTS)],
                        ("axis", "inside", "oblique")[(i + j) % 3])
    return out


def sha(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def render(binary, work, outdir, case):
    name, _ = case
    exr = os.path.join(outdir, name + ".exr")
    p = subprocess.run([binary, "--scene", os.path.join(work, "scenes", name + ".json"),
                        "--out", exr, "--threads", "2", "--json"],
                       capture_output=True, text=True)
    stats = {}
    for line in p.stdout.splitlines():
        try:
            stats = {k: v for k, v in json.loads(line).items() if k not in TIMING_KEYS}
        except ValueError:
            pass
    err = p.stderr.replace(outdir, "OUT")
    digest = sha(exr) if p.returncode == 0 and os.path.exists(exr) else None
    rec = {"rc": p.returncode, "stderr": err, "stats": stats, "image": digest}
    with open(os.path.join(outdir, name + ".result.json"), "w") as f:
        json.dump(rec, f, sort_keys=True)
    return rec


def run_all(binary, work, outdir, cases, jobs):
    os.makedirs(outdir, exist_ok=True)
    with concurrent.futures.ThreadPoolExecutor(jobs) as ex:
        return dict(zip([c[0] for c in cases],
                        ex.map(lambda c: render(binary, work, outdir, c), cases)))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("work")
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    work = os.path.abspath(a.work)
    os.makedirs(os.path.join(work, "scenes"), exist_ok=True)
    volumes(work)
    cases = scenes()
    for name, sc in cases:
        with open(os.path.join(work, "scenes", name + ".json"), "w") as f:
            json.dump(sc, f)
    case_key = hashlib.sha256(json.dumps(cases).encode()).hexdigest()
    stamp = os.path.join(work, "old.stamp")
    key = sha(a.old) + case_key
    old_dir = os.path.join(work, "old")
    if os.path.exists(stamp) and open(stamp).read() == key:
        old = {}
        for name, _ in cases:
            with open(os.path.join(old_dir, name + ".result.json")) as f:
                old[name] = json.load(f)
    else:
        old = run_all(a.old, work, old_dir, cases, a.jobs)
        with open(stamp, "w") as f:
            f.write(key)
    new = run_all(a.new, work, os.path.join(work, "new"), cases, a.jobs)
    same = refused = differ = 0
    for name, _ in cases:
        o, n = old[name], new[name]
        if o != n:
            differ += 1
            print("differ: %s old rc %d new rc %d%s" % (
                name, o["rc"], n["rc"],
                "" if o["rc"] or n["rc"] else " (image %s, stats %s)" % (
                    "same" if o["image"] == n["image"] else "differs",
                    "same" if o["stats"] == n["stats"] else "differ")))
            if o["stderr"] != n["stderr"]:
                print("  old stderr: %s\n  new stderr: %s" % (o["stderr"].strip(),
                                                              n["stderr"].strip()))
        elif o["rc"] != 0:
            refused += 1
        else:
            same += 1
    print("%d identical, %d refused identically, %d differ" % (same, refused, differ))
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
