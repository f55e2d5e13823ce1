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

// The longest file name the folder accepts (NAME_MAX, 255 on Linux file systems).
std::size_t name_max(const fs::path& dir) {
    const long n = ::pathconf(dir.c_str(), _PC_NAME_MAX);
    return n > 0 ? static_cast<std::size_t>(n) : 255;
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

// When .NAME.tmp-PID-N + `ext` exceeds the folder's NAME_MAX, the middle of NAME is dropped (its
// start and end kept, cut on UTF-8 character boundaries), so a target of any legal length has a
// legal temporary.
fs::path temp_sibling(const fs::path& final_path, const std::string& ext) {
    static std::atomic<unsigned> counter{0};
    const fs::path dir = final_path.has_parent_path() ? final_path.parent_path() : fs::path(".");
    std::string suffix(".tmp-");
    suffix.append(std::to_string(::getpid())).append("-");
    suffix.append(std::to_string(counter++)).append(ext);
    std::string base = final_path.filename().string();
    const std::size_t limit = name_max(dir.empty() ? fs::path(".") : dir);
    if (1 + base.size() + suffix.size() > limit) {
        const std::size_t keep = limit > 1 + suffix.size() + 1 ? limit - 1 - suffix.size() - 1 : 1;
        std::size_t head = keep / 2, tail = keep - head;
        auto continuation = [&](std::size_t i) {
            return (static_cast<unsigned char>(base[i]) & 0xC0) == 0x80;
        };
        while (head > 0 && continuation(head)) --head;
        std::size_t from = base.size() - tail;
        while (from < base.size() && continuation(from)) ++from;
        base = base.substr(0, head).append("~").append(base.substr(from));
    }
    // Built with append: GCC 12 warns falsely (-Wrestrict) on "." + std::string.
    std::string name(1, '.');
    name.append(base).append(suffix);
    return dir / name;
}

AtomicOutput::AtomicOutput(fs::path final_path)
    : m_final(std::move(final_path)), m_temp(temp_sibling(m_final)) {
    require_writable_dir(m_final.parent_path(), m_final);
}

AtomicOutput::AtomicOutput(fs::path final_path, const std::string& temp_extension)
    : m_final(std::move(final_path)), m_temp(temp_sibling(m_final, temp_extension)) {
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

void AtomicOutput::commit_all(const std::vector<AtomicOutput*>& outputs) {
    std::error_code ec;
    for (const AtomicOutput* o : outputs)
        if (o && fs::is_directory(o->m_final, ec))
            throw Error(Errc::WriteFailed,
                        o->m_final.string() + ": cannot rename into place: is a folder");
    struct Step {
        AtomicOutput* out;
        fs::path backup;  // the previous file, moved aside; empty if there was none
        bool renamed = false;
    };
    std::vector<Step> steps;
    auto roll_back = [&] {
        std::error_code rec;
        for (auto it = steps.rbegin(); it != steps.rend(); ++it) {
            if (it->renamed) fs::remove(it->out->m_final, rec);
            if (!it->backup.empty()) fs::rename(it->backup, it->out->m_final, rec);
        }
    };
    for (AtomicOutput* o : outputs) {
        if (!o) continue;
        Step step{o, {}, false};
        if (fs::exists(fs::symlink_status(o->m_final, ec))) {
            step.backup = temp_sibling(o->m_final, ".old");
            fs::rename(o->m_final, step.backup, ec);
            if (ec) {
                roll_back();
                throw Error(Errc::WriteFailed,
                            o->m_final.string() + ": cannot replace: " + ec.message());
            }
        }
        steps.push_back(step);
    }
    for (Step& step : steps) {
        fs::rename(step.out->m_temp, step.out->m_final, ec);
        if (ec) {
            const std::string what =
                step.out->m_final.string() + ": cannot rename into place: " + ec.message();
            roll_back();
            throw Error(Errc::WriteFailed, what);
        }
        step.renamed = true;
    }
    for (Step& step : steps) {
        step.out->m_committed = true;
        if (!step.backup.empty()) fs::remove(step.backup, ec);
    }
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
