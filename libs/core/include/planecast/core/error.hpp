// SPDX-License-Identifier: Apache-2.0 — planecast/core/error.hpp: the one error type and the
// exit codes every app returns (listed in docs/apps.md).
#pragma once

#include <stdexcept>
#include <string>

namespace planecast {

/// Error categories; each app exits with `int(code)`.
enum class Errc : int {
    Usage = 2,          ///< bad command line or option value
    InputMissing = 3,   ///< a path does not exist or cannot be read
    BadDicom = 4,       ///< not DICOM, corrupt, truncated or missing required tags
    Unsupported = 5,    ///< valid input planecast does not handle (e.g. a transfer syntax)
    WriteFailed = 6,    ///< an output could not be written
    BadInput = 7,       ///< malformed non-DICOM input: scene JSON, volume file, presets file
    LimitExceeded = 8,  ///< refused before allocating: an extent or size beyond the limits
    Internal = 70,      ///< a bug: an invariant failed
};

/// The exception thrown for every expected failure; what() is one line naming the file.
class Error : public std::runtime_error {
public:
    Error(Errc code, const std::string& message) : std::runtime_error(message), m_code(code) {}
    Errc code() const noexcept { return m_code; }

private:
    Errc m_code;
};

}  // namespace planecast
