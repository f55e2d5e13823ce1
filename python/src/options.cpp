// SPDX-License-Identifier: Apache-2.0 — python/src/options.cpp: the bench and report options as
// keyword objects (planecast.SweepConfig, planecast.ReportOptions): the library's own structs
// (bench::SweepConfig, report::ReportOptions), each list item checked on assignment by the same
// parser as the app's flag (bench/options.hpp, report/options.hpp), with its one-line error.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "binding.hpp"
#include <pybind11/stl/filesystem.h>

#include <planecast/bench/options.hpp>
#include <planecast/bench/sweep.hpp>
#include <planecast/report/options.hpp>
#include <planecast/report/report.hpp>

namespace planecast::python {
namespace {

namespace fs = std::filesystem;

template <typename T>
std::vector<std::string> names(const std::vector<T>& values) {
    std::vector<std::string> out;
    for (const T& v : values) out.emplace_back(to_string(v));
    return out;
}

// A path member as a str property
template <typename S>
auto path_property(fs::path S::*member) {
    return std::pair{[member](const S& s) { return s.*member; },
                     [member](S& s, const fs::path& p) { s.*member = p; }};
}

void bind_sweep_config(py::module_& m) {
    using C = bench::SweepConfig;
    py::class_<C> c(m, "SweepConfig",
                    "planecast-bench's options (bench::SweepConfig), one attribute per flag: "
                    "samplers, plane_families, plane_strides, steps, classifications, threads, "
                    "repeat, reference_divisor, truth, truth_refine, heatmap_step, plots, "
                    "max_points, and the scene, out and cache paths. Every value is checked "
                    "on assignment with the app's message.");
    c.def(py::init<>());
    const auto [scene_get, scene_set] = path_property(&C::scene);
    const auto [out_get, out_set] = path_property(&C::out);
    const auto [cache_get, cache_set] = path_property(&C::cache);
    c.def_property("scene", scene_get, scene_set)
        .def_property("out", out_get, out_set)
        .def_property("cache", cache_get, cache_set)
        .def_property(
            "samplers", [](const C& s) { return names(s.variants); },
            [](C& s, const std::vector<std::string>& v) { s.variants = bench::parse_samplers(v); })
        .def_property(
            "plane_families", [](const C& s) { return names(s.families); },
            [](C& s, const std::vector<std::string>& v) {
                s.families = bench::parse_plane_families(v);
            })
        .def_property(
            "plane_strides", [](const C& s) { return s.plane_strides; },
            [](C& s, const std::vector<int>& v) {
                std::vector<std::string> items;
                for (const int i : v) items.push_back(std::to_string(i));
                s.plane_strides = bench::parse_plane_strides(items);
            })
        .def_property(
            "steps", [](const C& s) { return s.steps; },
            [](C& s, const std::vector<double>& v) { s.steps = bench::check_steps(v); })
        .def_readwrite("step_knots", &C::step_knots)
        .def_property(
            "classifications", [](const C& s) { return names(s.classifications); },
            [](C& s, const std::vector<std::string>& v) {
                s.classifications = bench::parse_classifications(v);
            })
        .def_property(
            "threads", [](const C& s) { return s.threads; },
            [](C& s, const std::vector<int>& v) { s.threads = bench::check_threads(v); })
        .def_readwrite("repeat", &C::repeat)
        .def_readwrite("reference_divisor", &C::reference_divisor)
        .def_property(
            "truth",
            [](const C& s) { return s.truth ? std::string(to_string(*s.truth)) : std::string(); },
            [](C& s, const std::string& v) { s.truth = bench::parse_truth(v); })
        .def_readwrite("truth_refine", &C::truth_refine)
        .def_readwrite("heatmap_step", &C::heatmap_step)
        .def_readwrite("plots", &C::plots)
        .def_readwrite("max_points", &C::max_points);
}

void bind_report_options(py::module_& m) {
    using O = report::ReportOptions;
    py::class_<O> o(m, "ReportOptions",
                    "planecast-report's options (report::ReportOptions), one attribute per "
                    "flag: dicom_dir, out_dir, dicom_out, region, series, study, pdf, show_phi, "
                    "deidentify, force, render_size, montage_planes, bench, bench_size, "
                    "bench_steps, bench_repeat, chromium, threads.");
    o.def(py::init<>());
    const auto [dir_get, dir_set] = path_property(&O::dicom_dir);
    const auto [out_get, out_set] = path_property(&O::out_dir);
    o.def_property("dicom_dir", dir_get, dir_set)
        .def_property("out_dir", out_get, out_set)
        .def_readwrite("dicom_out", &O::dicom_out)
        .def_property(
            "region", [](const O& s) { return std::string(report::to_string(s.region)); },
            [](O& s, const std::string& v) { s.region = report::region_option(v); })
        .def_readwrite("series", &O::series)
        .def_readwrite("study", &O::study)
        .def_readwrite("pdf", &O::pdf)
        .def_readwrite("show_phi", &O::show_phi)
        .def_readwrite("deidentify", &O::deidentify)
        .def_readwrite("force", &O::force)
        .def_readwrite("render_size", &O::render_size)
        .def_readwrite("montage_planes", &O::montage_planes)
        .def_readwrite("bench", &O::bench)
        .def_readwrite("bench_size", &O::bench_size)
        .def_property(
            "bench_steps", [](const O& s) { return s.bench_steps; },
            [](O& s, const std::vector<double>& v) {
                s.bench_steps = report::check_bench_steps(v);
            })
        .def_readwrite("bench_repeat", &O::bench_repeat)
        .def_readwrite("chromium", &O::chromium)
        .def_readwrite("threads", &O::threads);
}

}  // namespace

void bind_options(py::module_& m) {
    bind_sweep_config(m);
    bind_report_options(m);
}

}  // namespace planecast::python
