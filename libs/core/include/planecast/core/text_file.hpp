// SPDX-License-Identifier: Apache-2.0 — planecast/core/text_file.hpp: a whole (small) text file
// read into a string, for the parsers that take strings (presets, scenes, sidecars).
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <planecast/core/error.hpp>

namespace planecast::core {

/// The bytes of `path`; Error{InputMissing} "PATH: cannot read" when it cannot be opened.
inline std::string read_text_file(const std::filesystem::path& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw Error(Errc::InputMissing, path.string() + ": cannot read");
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

}  // namespace planecast::core
