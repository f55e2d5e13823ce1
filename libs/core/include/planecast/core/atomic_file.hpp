// SPDX-License-Identifier: Apache-2.0 — planecast/core/atomic_file.hpp: outputs are written to a
// temporary name beside the target and renamed on commit, so a failed run leaves nothing (SPEC
// §10).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace planecast::core {

/// A sibling name for a temporary of `final_path`, unique within this process and among
/// processes: `.NAME.tmp-PID-N` + `ext`, shortened to the folder's NAME_MAX (below).
std::filesystem::path temp_sibling(const std::filesystem::path& final_path,
                                   const std::string& ext = {});

/// One output file. Write to temp_path(); commit() renames it to the final path. If commit()
/// is never called (an exception unwinds), the destructor removes the temporary. The temporary
/// name is shortened (the end of the name and the extension kept) so it never exceeds the
/// folder's NAME_MAX: every name legal for the target is legal for its temporary.
class AtomicOutput {
public:
    explicit AtomicOutput(std::filesystem::path final_path);
    /// As above, with `temp_extension` (e.g. ".nii.gz") appended to the temporary name, for
    /// writers that pick the format by extension: `.NAME.tmp-PID-N.nii.gz`.
    AtomicOutput(std::filesystem::path final_path, const std::string& temp_extension);
    ~AtomicOutput();
    AtomicOutput(const AtomicOutput&) = delete;
    AtomicOutput& operator=(const AtomicOutput&) = delete;

    const std::filesystem::path& temp_path() const noexcept { return m_temp; }
    const std::filesystem::path& final_path() const noexcept { return m_final; }
    /// Renames temp → final; throws Error{WriteFailed} naming the file on failure.
    void commit();
    /// Commits several outputs of one run so they appear together or not at all: every target is
    /// checked first (an existing folder refuses them all), existing targets are moved aside,
    /// then each temporary is renamed; if one rename fails, the ones already renamed are removed
    /// and the previous files restored. Null entries (unset optional outputs) are skipped.
    /// Throws Error{WriteFailed} naming the file.
    static void commit_all(const std::vector<AtomicOutput*>& outputs);

private:
    std::filesystem::path m_final;
    std::filesystem::path m_temp;
    bool m_committed = false;
};

/// An output directory built under a temporary sibling name and renamed into place on commit;
/// refuses (Errc::WriteFailed) when the parent is not writable. An existing non-empty target is
/// replaced only on commit.
class AtomicDirectory {
public:
    explicit AtomicDirectory(std::filesystem::path final_path);
    ~AtomicDirectory();
    AtomicDirectory(const AtomicDirectory&) = delete;
    AtomicDirectory& operator=(const AtomicDirectory&) = delete;

    const std::filesystem::path& temp_path() const noexcept { return m_temp; }
    void commit();

private:
    std::filesystem::path m_final;
    std::filesystem::path m_temp;
    bool m_committed = false;
};

}  // namespace planecast::core
