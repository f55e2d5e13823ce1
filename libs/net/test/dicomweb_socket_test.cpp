// SPDX-License-Identifier: Apache-2.0 — libs/net/test/dicomweb_socket_test.cpp: net::fetch over
// DICOMweb against a real socket on 127.0.0.1 that misbehaves (issue 25 point 5): the WADO-RS
// answer written in tiny pieces with transport padding, an HTTP error, a missing closing
// boundary, a stall mid-stream. Each case is bounded in time; none leaves a partial instance.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "net_test_util.hpp"
#include <gtest/gtest.h>
#include <poll.h>

#include <planecast/core/error.hpp>
#include <planecast/net/net.hpp>

namespace pn = planecast::net;
namespace nt = planecast::net::test;
namespace fs = std::filesystem;

namespace {

const std::string kStudy = "1.2.826.0.1.3680043.8.498.1", kSeries = "1.2.826.0.1.3680043.8.498.2";
const std::string kBoundary = "wado-boundary-5c1d";

enum class Wado { Fine, HttpError, NoClosingBoundary, Stall };

// An HTTP/1.1 server on an ephemeral loopback port answering QIDO-RS with the study, its series
// and `instances`, and WADO-RS as `mode` says; one request per connection (Connection: close)
class MisbehavingServer {
public:
    MisbehavingServer(Wado mode, std::vector<std::string> instances, std::size_t piece)
        : m_mode(mode), m_instances(std::move(instances)), m_piece(piece) {
        m_fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        EXPECT_EQ(::bind(m_fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
        socklen_t len = sizeof a;
        ::getsockname(m_fd, reinterpret_cast<sockaddr*>(&a), &len);
        m_port = ntohs(a.sin_port);
        ::listen(m_fd, 8);
        m_thread = std::thread([this] { serve(); });
    }
    ~MisbehavingServer() {
        m_stop = true;
        m_thread.join();
        ::close(m_fd);
    }
    MisbehavingServer(const MisbehavingServer&) = delete;
    MisbehavingServer& operator=(const MisbehavingServer&) = delete;
    std::string url() const { return "http://127.0.0.1:" + std::to_string(m_port); }
    int wado_requests() const { return m_wado; }

private:
    void serve() {
        while (!m_stop) {
            pollfd p{m_fd, POLLIN, 0};
            if (::poll(&p, 1, 50) <= 0) continue;
            const int c = ::accept4(m_fd, nullptr, nullptr, SOCK_CLOEXEC);
            if (c < 0) continue;
            answer(c);
            ::close(c);
        }
    }
    // Waits (bounded) until the client hangs up, or the test ends
    void wait_for_hangup(int c) const {
        for (int i = 0; i < 200 && !m_stop; ++i) {
            pollfd p{c, POLLIN, 0};
            char b[256];
            if (::poll(&p, 1, 50) > 0 && ::recv(c, b, sizeof b, 0) <= 0) return;
        }
    }
    bool send_all(int c, const std::string& s, std::size_t piece) const {
        for (std::size_t at = 0; at < s.size();) {
            const ssize_t n =
                ::send(c, s.data() + at, std::min(piece, s.size() - at), MSG_NOSIGNAL);
            if (n <= 0) return false;
            at += static_cast<std::size_t>(n);
        }
        return true;
    }
    static std::string qido(const char* tag, const std::vector<std::string>& uids) {
        std::string j = "[";
        for (const auto& u : uids) {
            j += std::string(j.size() > 1 ? "," : "") + "{\"" + tag +
                 "\":{\"vr\":\"UI\",\"Value\":[\"" + u +
                 "\"]},\"00080060\":{\"vr\":\"CS\",\"Value\":[\"CT\"]}}";
        }
        return j + "]";
    }
    void answer(int c) {
        std::string req;
        char b[4096];
        while (req.find("\r\n\r\n") == std::string::npos) {
            const ssize_t n = ::recv(c, b, sizeof b, 0);
            if (n <= 0) return;
            req.append(b, static_cast<std::size_t>(n));
        }
        const std::string path = req.substr(4, req.find(' ', 4) - 4);
        const auto json = [&](const std::string& body) {
            send_all(c,
                     "HTTP/1.1 200 OK\r\nContent-Type: application/dicom+json\r\nContent-Length: " +
                         std::to_string(body.size()) + "\r\nConnection: close\r\n\r\n" + body,
                     1 << 16);
        };
        if (path.rfind("/studies?", 0) == 0) return json(qido("0020000D", {kStudy}));
        if (path == "/studies/" + kStudy + "/series") return json(qido("0020000E", {kSeries}));
        std::vector<std::string> sops;
        for (const auto& f : m_instances) sops.push_back(fs::path(f).stem().string());
        if (path == "/studies/" + kStudy + "/series/" + kSeries + "/instances")
            return json(qido("00080018", sops));
        ++m_wado;
        if (m_mode == Wado::HttpError) {
            send_all(c, "HTTP/1.1 503 Service Unavailable\r\nContent-Length: 4\r\n\r\nbusy", 64);
            return;
        }
        // multipart/related with transport padding after every delimiter, in `piece` writes
        std::string body = "preamble\r\n";
        for (std::size_t i = 0; i < m_instances.size(); ++i) {
            body += "--" + kBoundary + " \t\r\nContent-Type: application/dicom\r\n\r\n";
            body += nt::slurp(m_instances[i]) + "\r\n";
            if (m_mode == Wado::Stall && i == 0) {
                body += "--" + kBoundary + "\r\nContent-Type: application/dicom\r\n\r\nDICM";
                break;
            }
        }
        if (m_mode == Wado::Fine) body += "--" + kBoundary + "-- \r\nepilogue";
        send_all(c,
                 "HTTP/1.1 200 OK\r\nContent-Type: multipart/related; type=\"application/dicom\"; "
                 "boundary=" +
                     kBoundary + "\r\nConnection: close\r\n\r\n",
                 64);
        send_all(c, body, m_piece);
        if (m_mode == Wado::Stall) wait_for_hangup(c);  // the rest never comes
    }

    Wado m_mode;
    std::vector<std::string> m_instances;
    std::size_t m_piece;
    int m_fd = -1, m_port = 0;
    std::atomic<bool> m_stop{false};
    std::atomic<int> m_wado{0};
    std::thread m_thread;
};

// Three instances of about 320 KB each (larger than any read of the stream)
std::vector<std::string> instances(const fs::path& dir) {
    std::vector<std::string> v;
    fs::create_directories(dir);
    for (int i = 1; i <= 3; ++i)
        v.push_back(nt::write_instance(dir, kStudy, kSeries, kSeries + "." + std::to_string(i), 400)
                        .string());
    return v;
}

pn::FetchOptions options(const MisbehavingServer& s, const fs::path& out) {
    pn::FetchOptions o;
    o.dicomweb = s.url();
    o.study_uid = kStudy;
    o.out = out;
    o.timeout_s = 1;
    o.progress = false;
    return o;
}

double seconds_since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

TEST(DicomwebSocket, StreamInTinyPiecesWithPaddingIsStoredWholeThenSkipped) {
    const fs::path dir = nt::temp_dir("wado-fine");
    const auto files = instances(dir / "src");
    for (const std::size_t piece : {std::size_t{7}, std::size_t{1000}}) {
        MisbehavingServer server(Wado::Fine, files, piece);
        const fs::path out = dir / ("out" + std::to_string(piece));
        const pn::FetchSummary s = pn::fetch(options(server, out));
        EXPECT_EQ(s.instances_received, 3) << piece;
        EXPECT_EQ(s.failures, 0) << piece;
        EXPECT_EQ(nt::files_under(out).size(), 3u) << piece;
        // A rerun finds everything on disk and asks for nothing
        const pn::FetchSummary again = pn::fetch(options(server, out));
        EXPECT_EQ(again.instances_skipped, 3);
        EXPECT_EQ(again.instances_received, 0);
        EXPECT_EQ(server.wado_requests(), 1);
    }
    fs::remove_all(dir);
}

TEST(DicomwebSocket, HttpErrorIsOneLineAndStoresNothing) {
    const fs::path dir = nt::temp_dir("wado-503");
    MisbehavingServer server(Wado::HttpError, instances(dir / "src"), 4096);
    try {
        pn::fetch(options(server, dir / "out"));
        FAIL() << "an HTTP 503 was taken as success";
    } catch (const planecast::Error& e) {
        EXPECT_EQ(e.code(), planecast::Errc::InputMissing);
        EXPECT_NE(std::string(e.what()).find("HTTP 503"), std::string::npos) << e.what();
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    }
    EXPECT_TRUE(nt::files_under(dir / "out").empty());
    fs::remove_all(dir);
}

TEST(DicomwebSocket, MissingClosingBoundaryFailsAndLeavesNoPartialInstance) {
    const fs::path dir = nt::temp_dir("wado-unclosed");
    MisbehavingServer server(Wado::NoClosingBoundary, instances(dir / "src"), 4096);
    try {
        pn::fetch(options(server, dir / "out"));
        FAIL() << "a stream without its closing boundary was taken as complete";
    } catch (const planecast::Error& e) {
        EXPECT_NE(std::string(e.what()).find("ended before its closing boundary"),
                  std::string::npos)
            << e.what();
        // One line naming what arrived (issue 25 point 5)
        EXPECT_NE(std::string(e.what()).find("series 1/1: 0 of 3 missing instances arrived whole "
                                             "and were kept (0 already on disk); a rerun"),
                  std::string::npos)
            << e.what();
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    }
    // Nothing is put in place (no temporary left either): a rerun fetches the series again
    EXPECT_TRUE(nt::files_under(dir / "out").empty());
    fs::remove_all(dir);
}

TEST(DicomwebSocket, StallMidStreamTimesOutWithinBoundsAndLeavesNoPartialInstance) {
    const fs::path dir = nt::temp_dir("wado-stall");
    MisbehavingServer server(Wado::Stall, instances(dir / "src"), 4096);
    const auto t0 = std::chrono::steady_clock::now();
    std::string what;
    try {
        pn::fetch(options(server, dir / "out"));
    } catch (const planecast::Error& e) {
        what = e.what();
    }
    const double waited = seconds_since(t0);
    std::printf("[ stall ] gave up after %.2f s: %s\n", waited, what.c_str());
    EXPECT_FALSE(what.empty()) << "a stalled stream was taken as complete";
    EXPECT_NE(what.find("0 of 3 missing instances arrived whole"), std::string::npos) << what;
    // timeout_s = 1: curl's low-speed check (1 byte/s over 1 s) gives up within seconds (7 s
    // seen: its rate is averaged since the transfer began)
    EXPECT_LT(waited, 15.0);
    EXPECT_TRUE(nt::files_under(dir / "out").empty());
    fs::remove_all(dir);
}
