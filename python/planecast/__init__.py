# SPDX-License-Identifier: Apache-2.0 — planecast: the toolkit's engine from Python (docs/python.md).
"""planecast from Python: the same engine as the apps, numpy arrays in and out.

Each step mirrors its app (docs/apps.md) and raises :class:`planecast.Error` with the app's
error kind (``e.kind``), exit code (``e.code``) and one-line message (``str(e)``)::

    import planecast
    series = planecast.scan("study/")              # planecast-scan
    vol = planecast.import_series("study/", 0)     # planecast-import
    iso = planecast.resample(vol, spacing="iso")   # planecast-resample
    img = planecast.window(iso, preset="brain")    # planecast-window -> uint8 [rows, cols]
    rgba, stats = planecast.render(iso, "scene.json", sampler="plane")   # planecast-render

Conventions: patient coordinates are DICOM LPS millimetres; ``Volume.array`` is indexed
``[k, j, i]`` (slice, row, column: C order, i fastest, exactly the engine's memory);
``p_LPS = origin + direction @ diag(spacing) @ (i, j, k)``; ``Volume.affine_ras`` is the
4x4 nibabel expects for ``array.transpose(2, 1, 0)``.
"""

from ._planecast import Error, ReportOptions, SweepConfig, Volume, window_presets  # noqa: F401
from ._steps import (  # noqa: F401
    Series,
    read,
    bench,
    import_series,
    import_time_points,
    render,
    quality,
    report,
    resample,
    scan,
    window,
    write_image,
)
from ._interop import from_nibabel, to_nibabel  # noqa: F401

__all__ = [
    "Error", "Volume", "Series", "scan", "import_series", "import_time_points", "read", "resample",
    "window", "render", "write_image", "bench", "report", "quality", "window_presets", "to_nibabel",
    "from_nibabel",
    "SweepConfig", "ReportOptions",
]
