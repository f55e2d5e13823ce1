// SPDX-License-Identifier: Apache-2.0 — python/src/module.cpp: planecast._planecast, the C++ half
// of the `planecast` Python module (docs/python.md): planecast::Error → planecast.Error carrying
// the app's error kind (Errc), exit code and message.
#include <exception>

#include "binding.hpp"

#include <planecast/core/error.hpp>

namespace planecast::python {
namespace {

PyObject* g_error = nullptr;

const char* kind_name(Errc c) noexcept {
    switch (c) {
        case Errc::Usage:
            return "Usage";
        case Errc::InputMissing:
            return "InputMissing";
        case Errc::BadDicom:
            return "BadDicom";
        case Errc::Unsupported:
            return "Unsupported";
        case Errc::WriteFailed:
            return "WriteFailed";
        case Errc::BadInput:
            return "BadInput";
        case Errc::LimitExceeded:
            return "LimitExceeded";
        case Errc::Internal:
            return "Internal";
    }
    return "Internal";
}

}  // namespace
}  // namespace planecast::python

PYBIND11_MODULE(_planecast, m) {
    namespace pp = planecast::python;
    m.doc() = "planecast's engine (C++): use the `planecast` package, not this module directly";
    pp::g_error = PyErr_NewExceptionWithDoc(
        "planecast.Error",
        "An expected failure of a planecast step: .kind is the app's error kind (Usage, "
        "InputMissing, BadDicom, Unsupported, WriteFailed, BadInput, LimitExceeded, Internal), "
        ".code the app's exit code, .message (= str(e)) the app's one-line message.",
        PyExc_RuntimeError, nullptr);
    m.attr("Error") = pybind11::handle(pp::g_error);
    pybind11::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const planecast::Error& e) {
            pybind11::object cls = pybind11::reinterpret_borrow<pybind11::object>(pp::g_error);
            pybind11::object inst = cls(e.what());
            inst.attr("kind") = pp::kind_name(e.code());
            inst.attr("code") = static_cast<int>(e.code());
            inst.attr("message") = e.what();
            PyErr_SetObject(pp::g_error, inst.ptr());
        }
    });
    pp::bind_volume(m);
    pp::bind_steps(m);
    pp::bind_quality(m);
    pp::bind_options(m);
}
