// SPDX-License-Identifier: Apache-2.0 — planecast/app/outputs.hpp: the output helpers the
// volume-writing apps share (issue 18): the extension a temporary needs so the writer picks the
// same format as for the final name.
#pragma once

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>

#include <planecast/core/atomic_file.hpp>
#include <planecast/core/error.hpp>

namespace planecast::app {

/// ".nrrd", ".nii", ".nii.gz" or ".mha" as the name ends (case-insensitive, returned in the
/// file's own case); Error{Unsupported} naming the file otherwise, before anything is read.
inline std::string volume_extension(const std::filesystem::path& path) {
    const std::string name = path.filename().string();
    std::string lower = name;
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    for (const char* e : {".nii.gz", ".nrrd", ".nii", ".mha"}) {
        const std::string ext(e);
        if (lower.size() > ext.size() &&
            lower.compare(lower.size() - ext.size(), ext.size(), ext) == 0)
            return name.substr(name.size() - ext.size());
    }
    throw Error(Errc::Unsupported, path.string() +
                                       ": unsupported volume extension (use .nrrd, .nii, "
                                       ".nii.gz or .mha)");
}

/// Runs `write(temporary path)`; an error naming the temporary is re-thrown naming the output.
template <class Write>
void write_temporary(const core::AtomicOutput& out, Write&& write) {
    try {
        write(out.temp_path());
    } catch (const Error& e) {
        std::string what = e.what();
        const std::string temp = out.temp_path().string();
        for (auto at = what.find(temp); at != std::string::npos; at = what.find(temp))
            what.replace(at, temp.size(), out.final_path().string());
        throw Error(e.code(), what);
    }
}

}  // namespace planecast::app
