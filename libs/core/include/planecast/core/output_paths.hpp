// SPDX-License-Identifier: Apache-2.0 — planecast/core/output_paths.hpp: refuse, before anything is
// read or written, an output that is an input or another output of the same run (compared by
// resolved path, symlinks and hard links included), or that would replace a folder (issue 18).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace planecast::core {

/// One output of a run: its path, the flag that named it (for the message, e.g. "--sidecar")
/// and whether it is a folder (an output folder may not contain an input).
struct OutputPath {
    std::filesystem::path path;
    std::string flag;
    bool folder = false;
};

/// True when `a` and `b` name the same file: equal after std::filesystem::weakly_canonical
/// (symlinks resolved, `..` removed; works for paths that do not exist yet), or
/// std::filesystem::equivalent (hard links).
bool same_file(const std::filesystem::path& a, const std::filesystem::path& b);

/// True when `inner` resolves to `outer` or to a path below it.
bool is_within(const std::filesystem::path& inner, const std::filesystem::path& outer);

/// Checks every output against every input and against each other; throws planecast::Error on
/// the first conflict, naming the output, before the run reads anything:
///  - Errc::Usage when an output is an input file, lies (existing) inside an input folder (every
///    file under an input folder is read), is an input folder, is the same file as another
///    output, or (a folder output) contains an input;
///  - Errc::WriteFailed when a file output names an existing folder.
/// Inputs may be files or folders; empty paths (unset optional flags) are ignored.
void check_output_paths(const std::vector<std::filesystem::path>& inputs,
                        const std::vector<OutputPath>& outputs);

}  // namespace planecast::core
