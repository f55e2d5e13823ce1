// SPDX-License-Identifier: Apache-2.0 — libs/report/src/output_folder.hpp: the report's output
// folders (issue 19): never an input or each other, never a stranger's non-empty folder without
// --force, nothing deleted the report did not write, temporaries removed on signals and swept
// when a dead process left them.
#pragma once

#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <planecast/core/atomic_file.hpp>

namespace planecast::report::detail {

/// What a folder holds: the HTML report (report.html, images/, scenes/, listed in the manifest
/// `.planecast-report`) or the DICOM outputs (SC_NNNN.dcm, DOC_NNNN.dcm).
enum class OutputKind { Html, Dicom };

/// The manifest file name in an HTML report folder (its first line names the kind).
inline constexpr const char* kManifest = ".planecast-report";

/// Throws Error{Usage} when an output folder is, contains or lies inside the input folder or
/// the other output (paths compared resolved, symlinks included).
void check_output_paths(const std::filesystem::path& input, const std::filesystem::path& out,
                        const std::optional<std::filesystem::path>& dicom_out);

/// True when `dir` holds only what a previous report of `kind` wrote.
bool is_previous_output(const std::filesystem::path& dir, OutputKind kind);

/// Throws Error{WriteFailed} when `dir` exists and is not a folder, or is a non-empty folder that
/// is not a previous output of `kind` and `force` is false. `flag` names the option.
void check_target(const std::filesystem::path& dir, OutputKind kind, bool force,
                  const std::string& flag);

/// Removes `.NAME.tmp-PID-N` siblings of `target` whose process is gone and that hold only
/// what a report of `kind` writes. Returns how many were removed.
int sweep_stale_temporaries(const std::filesystem::path& target, OutputKind kind);

/// Removes `planecast-report-PID-*` scratch folders of dead processes in `tmp`.
int sweep_stale_scratch(const std::filesystem::path& tmp);

/// An output folder built under `.NAME.tmp-PID-N` beside the target. commit() puts it in
/// place: renamed when the target is absent, empty or a previous output of the same kind (then
/// the old one is removed, all of it written by a report); with `force` into a folder holding
/// other files, each written file is moved in (same names replaced) and nothing else is touched.
/// Uncommitted, the temporary is removed.
class OutputFolder {
public:
    OutputFolder(std::filesystem::path target, OutputKind kind, bool force);
    const std::filesystem::path& temp_path() const noexcept { return m_temp.temp_path(); }
    void commit();

private:
    std::filesystem::path m_target;
    core::AtomicDirectory m_temp;  ///< created beside the target; removed unless moved away
    OutputKind m_kind;
    bool m_force = false;
};

/// While alive, SIGINT, SIGTERM and SIGHUP remove the registered paths (the temporaries) and
/// then end the process with that signal, as it would have ended without the handler.
class SignalCleanup {
public:
    SignalCleanup();
    ~SignalCleanup();
    SignalCleanup(const SignalCleanup&) = delete;
    SignalCleanup& operator=(const SignalCleanup&) = delete;
    void add(const std::filesystem::path& p);

private:
    void watch();
    std::thread m_thread;
};

/// Writes the HTML report's manifest listing `files` (relative to the folder) into `dir`.
void write_manifest(const std::filesystem::path& dir, const std::vector<std::string>& files);

}  // namespace planecast::report::detail
