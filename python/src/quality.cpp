// SPDX-License-Identifier: Apache-2.0 — python/src/quality.cpp: planecast._quality, the CT
// quality-control metrics of one series as JSON text (planecast.quality() parses it into a
// dict; docs/python.md, issue 30).
#include <optional>
#include <string>

#include "binding.hpp"

#include <planecast/report/quality.hpp>

namespace planecast::python {

void bind_quality(py::module_& m) {
    using namespace pybind11::literals;
    m.def(
        "_quality",
        [](const std::string& folder, std::optional<int> series, const std::string& thumbnails,
           int threads) {
            py::gil_scoped_release release;
            return report::quality_json(folder, series, thumbnails, threads);
        },
        "folder"_a, "series"_a = py::none(), "thumbnails"_a = "", "threads"_a = 0);
}

}  // namespace planecast::python
