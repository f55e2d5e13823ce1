#!/usr/bin/env python3
"""Tissue fractions of CT volumes (NRRD from planecast-import), side by side (docs/phantom.md).

usage: phantom-histogram.py [--tolerance PP] NAME=FILE.nrrd [NAME=FILE.nrrd ...]

Classes by HU: air < -200, fat [-200, -10), soft tissue [-10, 150), cancellous bone
[150, 1000), cortical bone >= 1000. Air is a fraction of all voxels (it depends on the field
of view); the four tissues are fractions of the non-air voxels. With --tolerance, the first
volume is the reference and the script exits 1 when a tissue fraction of another differs by
more than PP percentage points. Volumes over 2 M voxels are read in full and classified on an
even subsample (every n-th voxel).
"""
import array
import gzip
import sys

CLASSES = [("air", -1e9, -200), ("fat", -200, -10), ("soft tissue", -10, 150),
           ("cancellous", 150, 1000), ("cortical", 1000, 1e9)]
TYPES = {"short": "h", "int16": "h", "signed short": "h", "ushort": "H", "unsigned short": "H",
         "uint16": "H", "float": "f", "int": "i", "int32": "i"}


def read_nrrd(path):
    with open(path, "rb") as f:
        blob = f.read()
    end = blob.index(b"\n\n")
    fields = {}
    for line in blob[:end].decode("latin-1").splitlines()[1:]:
        if ":" in line and not line.startswith("#"):
            k, v = line.split(":", 1)
            fields[k.strip()] = v.strip().lstrip("=").strip()
    data = blob[end + 2:]
    if fields.get("encoding", "raw") in ("gzip", "gz"):
        data = gzip.decompress(data)
    elif fields.get("encoding", "raw") != "raw":
        sys.exit(f"{path}: unsupported NRRD encoding {fields.get('encoding')}")
    code = TYPES.get(fields["type"])
    if code is None:
        sys.exit(f"{path}: unsupported NRRD type {fields['type']}")
    values = array.array(code)
    values.frombytes(data)
    if fields.get("endian", "little") == "big":
        values.byteswap()
    return values


def fractions(values):
    counts = [0] * len(CLASSES)
    stride = max(1, len(values) // 2_000_000)  # an even subsample of at most ~2 M voxels
    for v in values[::stride]:
        for i, (_, lo, hi) in enumerate(CLASSES):
            if lo <= v < hi:
                counts[i] += 1
                break
    total = sum(counts)
    body = max(1, total - counts[0])
    return [counts[0] / total] + [c / body for c in counts[1:]]


def main(argv):
    tol = None
    if len(argv) > 1 and argv[1] == "--tolerance":
        tol = float(argv[2])
        argv = argv[:1] + argv[3:]
    if len(argv) < 2 or any("=" not in a for a in argv[1:]):
        sys.exit(__doc__)
    rows = [(a.split("=", 1)[0], fractions(read_nrrd(a.split("=", 1)[1]))) for a in argv[1:]]
    print("| class | " + " | ".join(name for name, _ in rows) + " |")
    print("|---|" + "---|" * len(rows))
    for i, (cls, lo, hi) in enumerate(CLASSES):
        scope = "of all voxels" if i == 0 else "of non-air"
        print(f"| {cls} ({scope}) | " + " | ".join(f"{100 * f[i]:.1f} %" for _, f in rows) + " |")
    if tol is None:
        return 0
    bad = [(name, CLASSES[i][0], 100 * (f[i] - rows[0][1][i])) for name, f in rows[1:]
           for i in range(1, len(CLASSES)) if abs(100 * (f[i] - rows[0][1][i])) > tol]
    for name, cls, d in bad:
        print(f"{name}: {cls} differs from {rows[0][0]} by {d:+.1f} points (> {tol})")
    print("within tolerance" if not bad else "outside tolerance")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
