# SPDX-License-Identifier: Apache-2.0 — planecast/_steps.py: the workflow steps, thin wrappers
# over the engine (planecast._planecast) with each app's defaults and messages (docs/python.md).
import json
import os
import shutil
import tempfile

import numpy as np

from . import _planecast as _pc
from ._planecast import Error, Volume


def _error(kind, code, message):
    e = Error(message)
    e.kind, e.code, e.message = kind, code, message
    return e


class Series:
    """One series of a scan (planecast-scan's row): every field of ``planecast-scan --json`` as
    an attribute (index, series_uid, kind, files, rows, columns, slices, orientation, geometry,
    metadata, importable, warnings, reason ...); ``modality`` and ``description`` for short."""

    def __init__(self, entry):
        self._entry = entry
        for key, value in entry.items():
            setattr(self, key, value)
        meta = entry.get("metadata", {})
        self.modality = meta.get("modality", "")
        self.description = meta.get("series_description", "")

    def to_dict(self):
        """The series exactly as planecast-scan --json lists it."""
        return json.loads(json.dumps(self._entry))

    def __repr__(self):
        g = self._entry.get("geometry", {}).get("extent", [0, 0, 0])
        return "<planecast.Series {} {} {}x{}x{} {} {!r}>".format(
            self.index, self.modality or "?", *g, self.orientation, self.description)


def scan(folder, threads=0):
    """planecast-scan: the series in ``folder`` (searched recursively), as Series objects. The
    whole scan document (skipped files, notes) is ``scan.last_report`` after the call."""
    doc = json.loads(_pc._scan(os.fspath(folder), threads))
    scan.last_report = {k: v for k, v in doc.items() if k != "series"}
    return [Series(e) for e in doc["series"]]


scan.last_report = {}


def import_series(folder, series=0, threads=0, time_point=None):
    """planecast-import: one series of ``folder`` as a Volume (HU for CT). ``series`` is a scan
    index or a SeriesInstanceUID; None means "the folder's only image stack" (the app's
    default without --series). The sidecar is ``.metadata``, warnings ``.warnings``, the
    acquired slice positions ``.slice_positions``. A 4-D series (issue 31): ``time_point``
    None = the first, an index N or a cardiac phase "75%" (the nearest)."""
    which = "" if series is None else str(series)
    tp = "" if time_point is None else str(time_point)
    return _pc._import_series(os.fspath(folder), which, threads, tp)


def import_time_points(folder, series=0, threads=0):
    """Every time point of a 4-D series (issue 31) as a list of (info, Volume), info a dict
    with "label" and, when known, "time_s", "phase_percent_rr", "b_value"; numpy.stack of the
    volumes' ``.array`` is the 4-D array [t, k, j, i]. A 3-D series gives one entry."""
    which = "" if series is None else str(series)
    infos = json.loads(_pc._time_points(os.fspath(folder), which, threads)) or [{"label": ""}]
    return [(info, _pc._import_series(os.fspath(folder), which, threads,
                                      str(t) if len(infos) > 1 else ""))
            for t, info in enumerate(infos)]


def _spacing_text(spacing):
    if isinstance(spacing, str):
        return spacing
    values = [float(v) for v in spacing]
    if len(values) != 3:
        raise _error("Usage", 2, "--spacing %r: expected keep, iso or SX,SY,SZ with each > 0 mm"
                     % (spacing,))
    return ",".join(repr(v) for v in values)


def resample(volume, spacing="keep", interp="linear", orient="keep", pad=-1024.0,
             padding_value=None, threads=0, slice_positions=None):
    """planecast-resample: onto a regular orthogonal grid. ``spacing`` "keep", "iso" or
    (sx, sy, sz) mm; ``interp`` nearest|linear|bspline|sinc; ``orient`` keep|lps|ras.
    ``slice_positions`` (K x 3 LPS, or True for the volume's own acquired positions) is the
    app's --slice-offsets for irregular stacks; the transform is ``.metadata``."""
    positions = None
    if slice_positions is True:
        positions = [tuple(p) for p in volume.slice_positions]
    elif slice_positions is not None and slice_positions is not False:
        positions = [tuple(float(c) for c in p) for p in slice_positions]
    return _pc._resample(volume, _spacing_text(spacing), interp, orient, float(pad),
                         padding_value, threads, positions)


def _input_volume(volume, series, threads, what, acquired=False):
    if isinstance(volume, Volume):
        return volume
    path = os.fspath(volume)
    if not os.path.exists(path):
        raise _error("InputMissing", 3, path + ": no such file or folder")
    # The one volume source, as planecast-window reads IN (volume::load_volume_source)
    which = "" if series is None else str(series)
    return _pc._load_window_input(path, which, threads, acquired)


def read(path):
    """A volume file (.nrrd, .nii, .nii.gz, .mha) as a Volume."""
    return _pc.read(os.fspath(path))


def window(volume, preset=None, window=None, file_window=None, function="linear", view="axial",
           slice="mid", bits=8, montage=None, presets=None, series=None, threads=0, out=None):
    """planecast-window: one windowed plane (or a montage) as a numpy uint8 array [rows, cols]
    (uint16 with bits=16), top row first, radiological display convention (docs/window.md).

    ``volume``: a Volume, a volume file or a DICOM folder. One of ``preset`` (name),
    ``window`` = (W, L) in HU, or ``file_window`` (index of the DICOM file's own window).
    ``view`` axial|coronal|sagittal|oblique:NX,NY,NZ (true LPS planes) or acquired (stored
    slice K as stored: no resampling, its own file window); ``slice`` "mid", an index or "-35mm".
    ``out``: also write the image file exactly as planecast-window does."""
    presets_text, presets_source = "", ""
    if presets is not None:
        presets_source = os.fspath(presets)
        try:
            with open(presets_source, "rb") as f:
                presets_text = f.read().decode("utf-8", "replace")
        except OSError:
            raise _error("InputMissing", 3, presets_source + ": cannot read") from None
    vol = _input_volume(volume, series, threads, "window", acquired=(view == "acquired"))
    wl = None if window is None else tuple(float(v) for v in window)
    image, params = _pc._window(vol, preset or "", wl, file_window, function, view, str(slice),
                                bits, montage, presets_text, presets_source)
    if out is not None:
        _pc._write_grey(image, os.fspath(out), {"planecast:window": params})
    return image


def write_image(image, path, metadata=None):
    """Writes a window() result (2-D uint8/uint16: .png, .tif) or a render() result ((H, W, 4)
    float32 linear premultiplied RGBA: .png as sRGB 8-bit, .exr as float) through the apps'
    image writer (libs/imageio), with text ``metadata``."""
    arr = np.asarray(image)
    meta = dict(metadata or {})
    if arr.ndim == 3 and arr.shape[2] == 4 and arr.dtype.kind == "f":
        _pc._write_rgba(arr, os.fspath(path), meta)
    else:
        _pc._write_grey(arr, os.fspath(path), meta)


def _scene_text(scene, volume):
    """(text, source, base_dir) of a scene path or dict (docs/scene.md)."""
    if isinstance(scene, dict):
        d = dict(scene)
        if "volume" not in d and volume is not None:
            d["volume"] = "<planecast.Volume>"
        return json.dumps(d), "<scene dict>", os.getcwd()
    path = os.fspath(scene)
    return _pc._read_scene_file(path), path, os.path.dirname(path)


def render(volume, scene, out=None, *, sampler=None, plane_interp=None, plane_family=None,
           step=None, classification=None, mode=None, threads=None, size=None, repeat=1):
    """planecast-render: ``(rgba, stats)``. ``rgba`` is float32 (H, W, 4), linear,
    premultiplied, top row first (the engine's buffer, not copied); ``stats`` the app's --json
    fields. ``volume`` None renders the scene's own volume; ``scene`` is a scene file or a dict
    (docs/scene.md; "volume" may be left out when a Volume is given). The keywords are the
    app's flags; ``out`` writes the file exactly as the app does (.png or .exr)."""
    text, source, base = _scene_text(scene, volume)
    o = _pc._RenderOverrides()
    for name, value in (("sampler", sampler), ("plane_interp", plane_interp),
                        ("plane_family", plane_family), ("classification", classification),
                        ("mode", mode)):
        if value is not None:
            setattr(o, name, str(value))
    if step is not None:
        o.step = step if isinstance(step, str) else repr(float(step))
    if size is not None:
        o.size = size if isinstance(size, str) else "%dx%d" % tuple(size)
    if threads is not None:
        o.threads = int(threads)
        o.threads_given = True
    o.repeat = int(repeat)
    if out is not None:
        ext = os.path.splitext(os.fspath(out))[1].lower()
        if ext not in (".png", ".exr"):
            raise _error("Usage", 2, os.fspath(out) + ": output must end in .png or .exr")
    rgba, stats = _pc._render(volume, text, source, base, o)
    stats["out"] = None  # the app's --json line names its image; here: only when written
    if out is not None:
        _pc._write_rgba(rgba, os.fspath(out), stats["image_metadata"])
        stats["out"] = os.fspath(out)
    return rgba, stats


def _listify(value):
    if isinstance(value, str):
        return [v for v in value.split(",") if v]
    return list(value)


def bench(volume, scene, out=None, samplers=("trilinear", "plane"), plane_families=("most",),
          steps=(1, 0.5, 0.3, 0.15, 0.075), classification=("post",), threads=(1, 0), repeat=5,
          reference_divisor=16, truth=None, truth_refine=0, heatmap_step=0.3, plots=False,
          cache=None, max_points=-1):
    """planecast-bench: the accuracy-versus-time sweep; returns results.json as a dict (plus
    "complete"). ``volume`` None benches the scene's own volume; a Volume is benched with the
    scene in memory (nothing is written for the engine to read back). ``out`` None: a temporary
    folder, removed after."""
    tmp = tempfile.mkdtemp(prefix="planecast-bench-")
    try:
        if isinstance(scene, dict):
            d, name = dict(scene), "scene"
        else:
            path = os.fspath(scene)
            text = _pc._read_scene_file(path)
            name = os.path.splitext(os.path.basename(path))[0]
            try:
                d = json.loads(text)
            except ValueError:
                d = None  # let the engine report the malformed scene
            if d is not None and "volume" in d and volume is None and isinstance(d, dict):
                d["volume"] = os.path.join(os.path.dirname(os.path.abspath(path)), d["volume"])
            if d is None:
                d = text
        if volume is not None and isinstance(d, dict):
            d["volume"] = "<planecast.Volume>"  # the scene's own volume is not read
        scene_path = os.path.join(tmp, name + ".json")
        with open(scene_path, "w") as f:
            f.write(d if isinstance(d, str) else json.dumps(d))
        outdir = os.fspath(out) if out is not None else os.path.join(tmp, "out")
        thr = [0 if t in ("N", "all") else int(t) for t in _listify(threads)]
        c = _pc.SweepConfig()  # each attribute checked on assignment, as the app's flag
        c.scene, c.out, c.cache = scene_path, outdir, os.fspath(cache) if cache else ""
        c.samplers = _listify(samplers)
        c.plane_families = _listify(plane_families)
        c.steps = [float(s) for s in _listify(steps)]
        c.classifications = _listify(classification)
        c.threads = thr
        c.repeat, c.reference_divisor = int(repeat), int(reference_divisor)
        c.truth, c.truth_refine = truth or "", int(truth_refine)
        c.heatmap_step, c.plots, c.max_points = float(heatmap_step), bool(plots), int(max_points)
        complete = _pc._bench(volume, c)
        with open(os.path.join(outdir, "results.json")) as f:
            results = json.load(f)
        results["complete"] = complete
        return results
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def report(folder, out, region="auto", pdf=False, dicom_out=None, show_phi=False, series=None,
           size=256, planes=9, bench=True, bench_size=128, bench_steps=(1, 0.5, 0.25),
           bench_repeat=3, chromium="chromium", threads=0):
    """planecast-report: the de-identified study report of a DICOM folder, written to ``out``;
    returns {key, region, region_explanation, outputs, dicom_outputs, timings}."""
    o = _pc.ReportOptions()  # each attribute checked on assignment, as the app's flag
    o.dicom_dir, o.out_dir = os.fspath(folder), os.fspath(out)
    o.region, o.pdf, o.show_phi, o.series = region, bool(pdf), bool(show_phi), series
    o.dicom_out = os.fspath(dicom_out) if dicom_out else None
    o.render_size, o.montage_planes = int(size), int(planes)
    o.bench, o.bench_size, o.bench_repeat = bool(bench), int(bench_size), int(bench_repeat)
    o.bench_steps = [float(s) for s in bench_steps]
    o.chromium, o.threads = chromium, int(threads)
    return _pc._report(o)


def quality(folder, series=None, thumbnails=None, threads=0):
    """The report's CT quality-control metrics of one series, as a dict from one call (issue
    30, docs/report.md "Quality control"): ``key`` (pseudonymous), ``region``, ``series`` (scan
    index), ``dose`` (each value with ``unit``, ``source`` header/RDSR/derived, or absent with a
    ``note``), ``quality`` (regions' mean/SD HU, HU checks, NPS peak and mean frequency,
    truncation, metal, table), ``body_mask`` and ``calcium`` (whether scored and why, scores).
    ``series`` defaults to the CT stack with the most slices; ``thumbnails``, a folder, receives
    images/qc-regions.png (and images/qc-calcium.png, the scored lesions, when scored). Raises planecast.Error (Unsupported for a series that is not CT)."""
    text = _pc._quality(os.fspath(folder), series, os.fspath(thumbnails) if thumbnails else "",
                        int(threads))
    return json.loads(text)
