// SPDX-License-Identifier: Apache-2.0 — net/test/net_test_util.hpp: what the network tests
// share: child processes with their output in files, free loopback ports, bounded waits and
// small synthetic CT instances written with DCMTK.
#pragma once

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <arpa/inet.h>
#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dctk.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

namespace planecast::net::test {

namespace fs = std::filesystem;

inline fs::path app(const std::string& name) {
    return fs::path(PLANECAST_BINARY_DIR) / "bin" / name;
}

inline fs::path temp_dir(const std::string& name) {
    const fs::path d = fs::path(PLANECAST_BINARY_DIR) / "test-tmp" / "net" /
                       (name + "-" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

/// A free TCP port on 127.0.0.1 (bound, read, closed: another process could take it, which
/// the caller would see as a failed bind).
inline int free_port() {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
    socklen_t len = sizeof a;
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
    ::close(fd);
    return ntohs(a.sin_port);
}

/// Polls `done` every 20 ms for at most `seconds`.
inline bool wait_until(const std::function<bool()>& done, double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
        if (done()) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return done();
}

inline std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

/// A child process; stdout and stderr go to files.
struct Child {
    pid_t pid = -1;
    fs::path out, err;
    Child(const std::vector<std::string>& argv, const fs::path& log_stem) {
        out = log_stem.string() + ".out";
        err = log_stem.string() + ".err";
        pid = ::fork();
        if (pid == 0) {
            const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
            const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
            ::dup2(o, 1);
            ::dup2(e, 2);
            std::vector<char*> args;
            for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
            args.push_back(nullptr);
            ::execv(args[0], args.data());
            ::_exit(127);
        }
    }
    ~Child() {
        if (pid > 0) {
            ::kill(pid, SIGKILL);
            wait();
        }
    }
    Child(const Child&) = delete;
    Child& operator=(const Child&) = delete;
    int wait() {
        int status = 0;
        if (pid <= 0) return -1;
        ::waitpid(pid, &status, 0);
        pid = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    /// Waits at most `seconds`; kills and returns -1 on timeout.
    int wait_for(double seconds) {
        int status = 0;
        const bool done = wait_until(
            [&] {
                const pid_t r = ::waitpid(pid, &status, WNOHANG);
                return r == pid;
            },
            seconds);
        if (!done) {
            ::kill(pid, SIGKILL);
            ::waitpid(pid, &status, 0);
            pid = -1;
            return -1;
        }
        pid = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    void signal(int sig) const { ::kill(pid, sig); }
    std::string stdout_text() const { return slurp(out); }
    std::string stderr_text() const { return slurp(err); }
};

/// Runs argv to completion (bounded), returns the exit code; output in log_stem.{out,err}.
inline int run(const std::vector<std::string>& argv, const fs::path& log_stem,
               double seconds = 120) {
    Child c(argv, log_stem);
    return c.wait_for(seconds);
}

inline constexpr const char* kPhiName = "SECRET^PATIENTNAME";
inline constexpr const char* kPhiId = "PHI-ID-314159";

/// A small CT Image Storage file (rows x cols, explicit little endian) with the given UIDs and
/// the PHI markers above as patient name and ID.
inline fs::path write_instance(const fs::path& dir, const std::string& study,
                               const std::string& series, const std::string& sop, int rows = 16) {
    DcmFileFormat ff;
    DcmDataset* ds = ff.getDataset();
    ds->putAndInsertString(DCM_SOPClassUID, UID_CTImageStorage);
    ds->putAndInsertString(DCM_SOPInstanceUID, sop.c_str());
    ds->putAndInsertString(DCM_StudyInstanceUID, study.c_str());
    ds->putAndInsertString(DCM_SeriesInstanceUID, series.c_str());
    ds->putAndInsertString(DCM_PatientName, kPhiName);
    ds->putAndInsertString(DCM_PatientID, kPhiId);
    ds->putAndInsertString(DCM_Modality, "CT");
    ds->putAndInsertUint16(DCM_Rows, static_cast<Uint16>(rows));
    ds->putAndInsertUint16(DCM_Columns, static_cast<Uint16>(rows));
    ds->putAndInsertUint16(DCM_BitsAllocated, 16);
    ds->putAndInsertUint16(DCM_BitsStored, 16);
    ds->putAndInsertUint16(DCM_HighBit, 15);
    ds->putAndInsertUint16(DCM_PixelRepresentation, 1);
    ds->putAndInsertUint16(DCM_SamplesPerPixel, 1);
    ds->putAndInsertString(DCM_PhotometricInterpretation, "MONOCHROME2");
    std::vector<Uint16> px(static_cast<std::size_t>(rows * rows));
    for (std::size_t i = 0; i < px.size(); ++i) px[i] = static_cast<Uint16>(i * 7 + sop.size());
    ds->putAndInsertUint16Array(DCM_PixelData, px.data(), static_cast<unsigned long>(px.size()));
    const fs::path p = dir / (sop + ".dcm");
    ff.saveFile(p.c_str(), EXS_LittleEndianExplicit);
    return p;
}

/// Every regular file under `dir` (recursively).
inline std::vector<fs::path> files_under(const fs::path& dir) {
    std::vector<fs::path> v;
    std::error_code ec;
    if (!fs::exists(dir, ec)) return v;
    for (const auto& e : fs::recursive_directory_iterator(dir))
        if (e.is_regular_file()) v.push_back(e.path());
    return v;
}

}  // namespace planecast::net::test
