// SPDX-License-Identifier: Apache-2.0 — python/src/volume.cpp: planecast.Volume, a core::Volume
// whose voxels numpy sees without a copy (`.array`, shape (k, j, i), C order), its LPS geometry,
// and read/write through libs/volume (the files the apps read and write).
#include <cstring>

#include "binding.hpp"

#include <planecast/core/error.hpp>
#include <planecast/volume/volume_io.hpp>

namespace planecast::python {
namespace {

py::array_t<double> mat(const core::Mat3& m) {
    py::array_t<double> a({3, 3});
    auto r = a.mutable_unchecked<2>();
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) r(i, j) = m(i, j);
    return a;
}

py::tuple vec(const core::Vec3& v) { return py::make_tuple(v.x, v.y, v.z); }

core::Vec3 to_vec(const py::sequence& s, const char* what) {
    if (py::len(s) != 3) throw Error(Errc::Usage, std::string(what) + ": expected 3 numbers");
    return {s[0].cast<double>(), s[1].cast<double>(), s[2].cast<double>()};
}

// p = origin + D·diag(spacing)·(i, j, k) as a 4×4 (LPS).
py::array_t<double> affine_lps(const core::Geometry& g) {
    py::array_t<double> a({4, 4});
    auto r = a.mutable_unchecked<2>();
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) r(i, j) = (i == j && i == 3) ? 1.0 : 0.0;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) r(i, j) = g.direction(i, j) * g.spacing[j];
        r(i, 3) = g.origin[i];
    }
    return a;
}

std::shared_ptr<PyVolume> from_array(py::array array, const py::sequence& spacing,
                                     const py::sequence& origin, py::object direction) {
    if (array.ndim() != 3)
        throw Error(Errc::Usage, "Volume.from_array: expected a 3-D array indexed [k, j, i], got " +
                                     std::to_string(array.ndim()) + "-D");
    core::Geometry g;
    g.extent = {array.shape(2), array.shape(1), array.shape(0)};
    g.spacing = to_vec(spacing, "Volume.from_array: spacing");
    g.origin = to_vec(origin, "Volume.from_array: origin");
    if (!direction.is_none()) {
        auto d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(direction);
        if (!d || d.ndim() != 2 || d.shape(0) != 3 || d.shape(1) != 3)
            throw Error(Errc::Usage,
                        "Volume.from_array: direction must be 3x3 (columns = index "
                        "axes i, j, k in LPS)");
        auto r = d.unchecked<2>();
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) g.direction(i, j) = r(i, j);
    }
    auto out = std::make_shared<PyVolume>();
    if (array.dtype().is(py::dtype::of<std::int16_t>())) {
        auto a =
            py::array_t<std::int16_t, py::array::c_style | py::array::forcecast>::ensure(array);
        out->volume = core::Volume::make_int16(g);  // validates the geometry
        std::memcpy(out->volume.int16().data(), a.data(), out->volume.bytes());
    } else {
        auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(array);
        if (!a) throw Error(Errc::Usage, "Volume.from_array: the array is not numeric");
        out->volume = core::Volume::make_float(g);
        std::memcpy(out->volume.float32().data(), a.data(), out->volume.bytes());
    }
    return out;
}

}  // namespace

void bind_volume(py::module_& m) {
    py::class_<PyVolume, std::shared_ptr<PyVolume>>(
        m, "Volume",
        "A gridded volume in HU (CT) or real-world values: the engine's own voxels. "
        "p_LPS = origin + direction @ diag(spacing) @ (i, j, k); .array is indexed [k, j, i].")
        .def_property_readonly(
            "array",
            [](py::object self) -> py::array {
                auto& v = self.cast<PyVolume&>();
                const auto& e = v.volume.geometry().extent;
                if (v.volume.type() == core::VoxelType::Int16) {
                    const py::ssize_t s = sizeof(std::int16_t);
                    return py::array_t<std::int16_t>({e[2], e[1], e[0]},
                                                     {e[1] * e[0] * s, e[0] * s, s},
                                                     v.volume.int16().data(), self);
                }
                const py::ssize_t s = sizeof(float);
                return py::array_t<float>({e[2], e[1], e[0]}, {e[1] * e[0] * s, e[0] * s, s},
                                          v.volume.float32().data(), self);
            },
            "numpy view of the voxels (no copy), shape (k, j, i), int16 or float32")
        .def_property_readonly(
            "_data_ptr",
            [](const PyVolume& v) {
                return v.volume.type() == core::VoxelType::Int16
                           ? reinterpret_cast<std::uintptr_t>(v.volume.int16().data())
                           : reinterpret_cast<std::uintptr_t>(v.volume.float32().data());
            })
        .def_property_readonly("dtype",
                               [](const PyVolume& v) { return core::to_string(v.volume.type()); })
        .def_property_readonly(
            "extent",
            [](const PyVolume& v) {
                const auto& e = v.volume.geometry().extent;
                return py::make_tuple(e[0], e[1], e[2]);
            },
            "samples along (i, j, k)")
        .def_property_readonly(
            "spacing", [](const PyVolume& v) { return vec(v.volume.geometry().spacing); },
            "mm between samples along (i, j, k)")
        .def_property_readonly(
            "origin", [](const PyVolume& v) { return vec(v.volume.geometry().origin); },
            "LPS mm of voxel (0, 0, 0)")
        .def_property_readonly(
            "direction", [](const PyVolume& v) { return mat(v.volume.geometry().direction); },
            "3x3, columns = unit index axes i, j, k in LPS")
        .def_property_readonly(
            "affine_lps", [](const PyVolume& v) { return affine_lps(v.volume.geometry()); },
            "4x4 voxel (i, j, k, 1) -> LPS mm")
        .def_property_readonly(
            "slice_positions",
            [](const PyVolume& v) {
                const auto& g = v.volume.geometry();
                const auto n = static_cast<py::ssize_t>(v.positions.empty() ? g.extent[2]
                                                                            : v.positions.size());
                py::array_t<double> a({n, py::ssize_t{3}});
                auto r = a.mutable_unchecked<2>();
                for (py::ssize_t k = 0; k < n; ++k) {
                    const core::Vec3 p =
                        v.positions.empty()
                            ? g.index_to_patient().apply({0.0, 0.0, static_cast<double>(k)})
                            : v.positions[static_cast<std::size_t>(k)];
                    for (int c = 0; c < 3; ++c) r(k, c) = p[c];
                }
                return a;
            },
            "LPS mm of each slice's voxel (0, 0): the acquired positions for an imported "
            "series, else from the grid")
        .def_property_readonly("_acquired_positions",
                               [](const PyVolume& v) { return !v.positions.empty(); })
        .def_property_readonly(
            "warnings",
            [](const PyVolume& v) {
                py::list l;
                for (const auto& w : v.warnings)
                    l.append(py::dict(py::arg("kind") = w.kind, py::arg("message") = w.message));
                return l;
            })
        .def_property_readonly("_metadata_json", [](const PyVolume& v) { return v.metadata_json; })
        .def_property_readonly("source", [](const PyVolume& v) { return v.source; })
        .def_static("from_array", &from_array, py::arg("array"),
                    py::arg("spacing") = py::make_tuple(1.0, 1.0, 1.0),
                    py::arg("origin") = py::make_tuple(0.0, 0.0, 0.0),
                    py::arg("direction") = py::none(),
                    "A Volume from a [k, j, i] array (copied once into the engine's memory; "
                    "int16 stays int16, anything else becomes float32) and its LPS geometry")
        .def(
            "write",
            [](const PyVolume& v, const std::string& path) {
                py::gil_scoped_release nogil;
                volume::write_volume(path, v.volume);
            },
            py::arg("path"), "Writes .nrrd, .nii, .nii.gz or .mha atomically (libs/volume)");

    m.def(
        "read",
        [](const std::string& path) {
            auto out = std::make_shared<PyVolume>();
            {
                py::gil_scoped_release nogil;
                out->volume = volume::read_volume(path);
            }
            out->source = path;
            return out;
        },
        py::arg("path"), "Reads a .nrrd, .nii, .nii.gz or .mha volume (libs/volume)");
}

}  // namespace planecast::python
