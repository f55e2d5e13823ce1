// SPDX-License-Identifier: Apache-2.0 — libs/report/src/output_folder.cpp: safe output folders
// for the report (issue 19, points 1 and 2).
#include "output_folder.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <fstream>
#include <regex>
#include <sstream>
#include <system_error>

#include <signal.h>
#include <unistd.h>

#include <planecast/core/error.hpp>

namespace planecast::report::detail {
namespace {

namespace fs = std::filesystem;

// Absolute, symlinks resolved as far as the path exists, normalised
fs::path resolved(const fs::path& p) {
    std::error_code ec;
    fs::path a = fs::absolute(p, ec);
    if (ec) a = p;
    fs::path r = fs::weakly_canonical(a, ec);
    if (ec) r = a.lexically_normal();
    std::string s = r.string();
    while (s.size() > 1 && s.back() == '/') s.pop_back();
    return fs::path(s);
}

// `inner` is `outer` or lies below it
bool within(const fs::path& inner, const fs::path& outer) {
    auto i = inner.begin();
    for (auto o = outer.begin(); o != outer.end(); ++o, ++i)
        if (i == inner.end() || *i != *o) return false;
    return true;
}

void refuse_overlap(const std::string& out_flag, const fs::path& out, const std::string& what,
                    const fs::path& other) {
    const fs::path a = resolved(out), b = resolved(other);
    std::string relation;
    if (a == b)
        relation = "is";
    else if (within(b, a))
        relation = "contains";
    else if (within(a, b))
        relation = "lies inside";
    else
        return;
    throw Error(Errc::Usage, out_flag + " " + out.string() + ": the output folder " + relation +
                                 " " + what + " " + other.string() +
                                 "; choose a folder outside it");
}

bool process_alive(long pid) {
    if (pid <= 0) return true;  // unknown: keep
    return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

const std::regex& dicom_name() {
    static const std::regex re("(SC|DOC)_[0-9]{4}\\.dcm");
    return re;
}

// Files the HTML report writes (names relative to its folder)
bool html_name(const std::string& rel) {
    static const std::regex re(
        "report\\.html|report\\.json|report\\.pdf|\\.planecast-report|images/[A-Za-z0-9._-]+\\.png|"
        "scenes/[A-Za-z0-9._-]+\\.json");
    return std::regex_match(rel, re);
}

std::vector<std::string> manifest_files(const fs::path& dir) {
    std::ifstream in(dir / kManifest);
    std::string line;
    if (!std::getline(in, line) || line != "planecast-report html") return {};
    std::vector<std::string> files;
    while (std::getline(in, line))
        if (!line.empty()) files.push_back(line);
    return files;
}

// Every file under `dir` is one a report of `kind` writes; `need_manifest`: and an HTML folder
// carries the manifest listing each of them
bool only_report_files(const fs::path& dir, OutputKind kind, bool need_manifest) {
    std::error_code ec;
    std::vector<std::string> listed;
    if (kind == OutputKind::Html && need_manifest) {
        listed = manifest_files(dir);
        if (listed.empty()) return false;
    }
    for (auto it = fs::recursive_directory_iterator(dir, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
        const fs::path rel = it->path().lexically_relative(dir);
        const std::string name = rel.generic_string();
        if (it->is_symlink(ec)) return false;
        if (it->is_directory(ec)) {
            if (kind == OutputKind::Dicom || (name != "images" && name != "scenes")) return false;
            continue;
        }
        if (!it->is_regular_file(ec)) return false;
        if (kind == OutputKind::Dicom) {
            if (!std::regex_match(name, dicom_name())) return false;
        } else {
            if (!html_name(name)) return false;
            if (need_manifest && name != kManifest &&
                std::find(listed.begin(), listed.end(), name) == listed.end())
                return false;
        }
    }
    return !ec;
}

// The temporary sibling of `target`: .NAME.tmp-PID-N (the naming of core::AtomicDirectory)
// --- signals: a handler that only writes the signal number to a pipe; a thread does the rest

int g_pipe[2] = {-1, -1};
std::mutex g_mutex;
std::vector<fs::path> g_paths;
struct sigaction g_old[3];
constexpr int kSignals[3] = {SIGINT, SIGTERM, SIGHUP};

extern "C" void on_signal(int sig) {
    const int saved = errno;
    const unsigned char b = static_cast<unsigned char>(sig);
    [[maybe_unused]] const ssize_t n = ::write(g_pipe[1], &b, 1);
    errno = saved;
}

}  // namespace

void check_output_paths(const fs::path& input, const fs::path& out,
                        const std::optional<fs::path>& dicom_out) {
    refuse_overlap("--out", out, "the input folder", input);
    if (dicom_out) {
        refuse_overlap("--dicom-out", *dicom_out, "the input folder", input);
        refuse_overlap("--dicom-out", *dicom_out, "the --out folder", out);
        refuse_overlap("--out", out, "the --dicom-out folder", *dicom_out);
    }
}

bool is_previous_output(const fs::path& dir, OutputKind kind) {
    std::error_code ec;
    return fs::is_directory(dir, ec) && only_report_files(dir, kind, true);
}

void check_target(const fs::path& dir, OutputKind kind, bool force, const std::string& flag) {
    std::error_code ec;
    if (!fs::exists(fs::symlink_status(dir, ec))) return;
    if (!fs::is_directory(dir, ec))
        throw Error(Errc::WriteFailed, flag + " " + dir.string() + ": exists and is not a folder");
    if (force || fs::is_empty(dir, ec) || is_previous_output(dir, kind)) return;
    throw Error(Errc::WriteFailed,
                flag + " " + dir.string() + ": folder is not empty and not a previous " +
                    (kind == OutputKind::Html ? "planecast-report report"
                                              : "planecast-report DICOM output") +
                    " (use --force to write into it; its other files are kept)");
}

int sweep_stale_temporaries(const fs::path& target, OutputKind kind) {
    const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
    const std::regex re("\\." +
                        std::regex_replace(target.filename().string(),
                                           std::regex(R"([.^$|()\[\]{}*+?\\])"), R"(\$&)") +
                        "\\.tmp-([0-9]+)-[0-9]+");
    int removed = 0;
    std::error_code ec;
    std::vector<fs::path> stale;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
        std::smatch m;
        const std::string name = e.path().filename().string();
        if (!std::regex_match(name, m, re)) continue;
        if (process_alive(std::stol(m[1].str()))) continue;
        if (!e.is_directory(ec) || e.is_symlink(ec)) continue;
        if (!only_report_files(e.path(), kind, false)) continue;  // not what a report writes
        stale.push_back(e.path());
    }
    for (const auto& p : stale)
        if (fs::remove_all(p, ec) > 0 && !ec) ++removed;
    return removed;
}

int sweep_stale_scratch(const fs::path& tmp) {
    static const std::regex re("planecast-report-([0-9]+)-[A-Za-z0-9]{6}");
    int removed = 0;
    std::error_code ec;
    std::vector<fs::path> stale;
    for (const auto& e : fs::directory_iterator(tmp, ec)) {
        std::smatch m;
        const std::string name = e.path().filename().string();
        if (!std::regex_match(name, m, re) || e.is_symlink(ec) || !e.is_directory(ec)) continue;
        if (::access(e.path().c_str(), W_OK) != 0) continue;  // someone else's
        if (!process_alive(std::stol(m[1].str()))) stale.push_back(e.path());
    }
    for (const auto& p : stale)
        if (fs::remove_all(p, ec) > 0 && !ec) ++removed;
    return removed;
}

OutputFolder::OutputFolder(fs::path target, OutputKind kind, bool force)
    : m_target(std::move(target)), m_temp(m_target), m_kind(kind), m_force(force) {}

// Every branch moves the temporary away (renamed into place, or its files moved in and it
// removed), so m_temp's destructor has nothing left to remove; until then it removes it all.
void OutputFolder::commit() {
    const fs::path& temp = m_temp.temp_path();
    std::error_code ec;
    auto fail = [&](const std::string& what) {
        throw Error(Errc::WriteFailed, m_target.string() + ": " + what + ": " + ec.message());
    };
    const bool exists = fs::exists(fs::symlink_status(m_target, ec));
    if (!exists || fs::is_empty(m_target, ec)) {
        ec.clear();
        if (exists) fs::remove(m_target, ec);  // an empty folder only
        if (ec) fail("cannot replace the empty folder");
        fs::rename(temp, m_target, ec);
        if (ec) fail("cannot rename into place");
    } else if (is_previous_output(m_target, m_kind) ||
               (m_kind == OutputKind::Dicom && only_report_files(m_target, m_kind, false))) {
        // All of it written by an earlier report: moved aside, the new one in, the old removed
        const fs::path old = core::temp_sibling(m_target);
        fs::rename(m_target, old, ec);
        if (ec) fail("cannot move the previous report aside");
        fs::rename(temp, m_target, ec);
        if (ec) {
            std::error_code ec2;
            fs::rename(old, m_target, ec2);
            fail("cannot rename into place");
        }
        fs::remove_all(old, ec);
    } else {
        if (!m_force)
            throw Error(Errc::WriteFailed,
                        m_target.string() + ": folder is not empty (use --force)");
        // --force into a folder with other files: each new file moved in, nothing else touched
        std::vector<fs::path> files;
        for (auto it = fs::recursive_directory_iterator(temp, ec);
             !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
            if (it->is_regular_file()) files.push_back(it->path());
        if (ec) fail("cannot list the new report");
        for (const auto& f : files) {
            const fs::path dest = m_target / f.lexically_relative(temp);
            fs::create_directories(dest.parent_path(), ec);
            if (ec) fail("cannot create " + dest.parent_path().string());
            if (fs::is_directory(fs::symlink_status(dest, ec))) {
                ec = std::make_error_code(std::errc::is_a_directory);
                fail(dest.string() + " is a folder");
            }
            fs::rename(f, dest, ec);
            if (ec) fail("cannot move " + dest.string() + " into place");
        }
        fs::remove_all(temp, ec);
    }
}

SignalCleanup::SignalCleanup() {
    if (::pipe(g_pipe) != 0) throw Error(Errc::Internal, "signal cleanup: pipe failed");
    m_thread = std::thread([this] { watch(); });
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    for (int i = 0; i < 3; ++i) ::sigaction(kSignals[i], &sa, &g_old[i]);
}

SignalCleanup::~SignalCleanup() {
    for (int i = 0; i < 3; ++i) ::sigaction(kSignals[i], &g_old[i], nullptr);
    const unsigned char stop = 0;
    [[maybe_unused]] const ssize_t n = ::write(g_pipe[1], &stop, 1);
    m_thread.join();
    ::close(g_pipe[0]);
    ::close(g_pipe[1]);
    g_pipe[0] = g_pipe[1] = -1;
    const std::lock_guard lock(g_mutex);
    g_paths.clear();
}

void SignalCleanup::add(const fs::path& p) {
    const std::lock_guard lock(g_mutex);
    g_paths.push_back(p);
}

void SignalCleanup::watch() {
    unsigned char b = 0;
    for (;;) {
        const ssize_t n = ::read(g_pipe[0], &b, 1);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0 || b == 0) return;
        // The other threads still run: remove, wait a moment, remove what they added since
        {
            const std::lock_guard lock(g_mutex);
            for (int pass = 0; pass < 3; ++pass) {
                for (const auto& p : g_paths) {
                    std::error_code ec;
                    fs::remove_all(p, ec);
                }
                std::this_thread::sleep_for(std::chrono::milliseconds(20));
            }
        }
        // End as the signal would have: default action, delivered to this thread
        ::signal(b, SIG_DFL);
        sigset_t set;
        sigemptyset(&set);
        sigaddset(&set, b);
        ::pthread_sigmask(SIG_UNBLOCK, &set, nullptr);
        ::raise(b);
        ::_exit(128 + b);
    }
}

void write_manifest(const fs::path& dir, const std::vector<std::string>& files) {
    std::ofstream f(dir / kManifest, std::ios::binary);
    f << "planecast-report html\n";
    for (const auto& file : files) f << file << '\n';
    if (!f) throw Error(Errc::WriteFailed, (dir / kManifest).string() + ": cannot write");
}

}  // namespace planecast::report::detail
