// SPDX-License-Identifier: Apache-2.0 — python/src/binding.hpp: the planecast._planecast
// extension's shared pieces. Binds only the public library headers (libs/*/include).
#pragma once

#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <planecast/core/volume.hpp>

namespace planecast::python {

namespace py = pybind11;

/// One warning as the apps print it: kind label and one-line message (no PHI).
struct PyWarning {
    std::string kind, message;
};

/// What a Python `planecast.Volume` holds: the engine's volume (its voxels are the numpy
/// view's memory) and what the step that made it knows about it.
struct PyVolume {
    core::Volume volume;
    std::string source;                   ///< file or folder it came from ("" for numpy)
    std::vector<core::Vec3> positions;    ///< acquired slice positions (import), else empty
    std::vector<PyWarning> warnings;      ///< import or resample warnings
    std::string metadata_json;            ///< import sidecar / resample transform ("" none)
    std::vector<double> centers, widths;  ///< the DICOM file's own windows (import only)
    std::vector<std::vector<double>> slice_centers, slice_widths;  ///< each slice's (import)
    bool dicom = false;                                            ///< made by import_series

    /// The name the apps would put in front of a message about this volume.
    std::string what() const { return source.empty() ? std::string("<array>") : source; }
};

void bind_volume(py::module_& m);
void bind_steps(py::module_& m);
void bind_quality(py::module_& m);  ///< quality.cpp (issue 30)
void bind_options(py::module_& m);

}  // namespace planecast::python
