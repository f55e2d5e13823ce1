// SPDX-License-Identifier: Apache-2.0 — temporary-name-then-rename outputs.
#include <atomic>
#include <string>
#include <system_error>

#include <unistd.h>

#include <planecast/core/atomic_file.hpp>
#include <planecast/core/error.hpp>

namespace planecast::core {
namespace {

namespace fs = std::filesystem;

// A sibling name unique within this process and among processes: .NAME.tmp-PID-N.
fs::path temp_sibling(const fs::path& final_path) {
    static std::atomic<unsigned> counter{0};
    const fs::path dir = final_path.has_parent_path() ? final_path.parent_path() : fs::path(".");
    // Built with append: GCC 12 warns falsely (-Wrestrict) on "." + std::string.
    std::string name(1, '.');
    name.append(final_path.filename().string());
    name.append(".tmp-").append(std::to_string(::getpid())).append("-");
    name.append(std::to_string(counter++));
    return dir / name;
}

void require_writable_dir(const fs::path& dir, const fs::path& target) {
    const fs::path d = dir.empty() ? fs::path(".") : dir;
    std::error_code ec;
    if (!fs::is_directory(d, ec))
        throw Error(Errc::WriteFailed,
                    target.string() + ": folder " + d.string() + " does not exist");
    if (::access(d.c_str(), W_OK | X_OK) != 0)
        throw Error(Errc::WriteFailed,
                    target.string() + ": folder " + d.string() + " is not writable");
}

}  // namespace

AtomicOutput::AtomicOutput(fs::path final_path)
    : m_final(std::move(final_path)), m_temp(temp_sibling(m_final)) {
    require_writable_dir(m_final.parent_path(), m_final);
}

AtomicOutput::AtomicOutput(fs::path final_path, const std::string& temp_extension)
    : m_final(std::move(final_path)), m_temp(temp_sibling(m_final)) {
    m_temp += temp_extension;
    require_writable_dir(m_final.parent_path(), m_final);
}

AtomicOutput::~AtomicOutput() {
    if (!m_committed) {
        std::error_code ec;
        fs::remove(m_temp, ec);
    }
}

void AtomicOutput::commit() {
    std::error_code ec;
    fs::rename(m_temp, m_final, ec);
    if (ec)
        throw Error(Errc::WriteFailed,
                    m_final.string() + ": cannot rename into place: " + ec.message());
    m_committed = true;
}

AtomicDirectory::AtomicDirectory(fs::path final_path)
    : m_final(std::move(final_path)), m_temp(temp_sibling(m_final)) {
    require_writable_dir(m_final.parent_path(), m_final);
    std::error_code ec;
    fs::create_directory(m_temp, ec);
    if (ec) throw Error(Errc::WriteFailed, m_final.string() + ": cannot create: " + ec.message());
}

AtomicDirectory::~AtomicDirectory() {
    if (!m_committed) {
        std::error_code ec;
        fs::remove_all(m_temp, ec);
    }
}

void AtomicDirectory::commit() {
    std::error_code ec;
    if (fs::exists(m_final, ec)) fs::remove_all(m_final, ec);
    if (ec) throw Error(Errc::WriteFailed, m_final.string() + ": cannot replace: " + ec.message());
    fs::rename(m_temp, m_final, ec);
    if (ec)
        throw Error(Errc::WriteFailed,
                    m_final.string() + ": cannot rename into place: " + ec.message());
    m_committed = true;
}

}  // namespace planecast::core
