// SPDX-License-Identifier: Apache-2.0 — net/test/listen_test.cpp: the storage SCP under faults
// (issue 15, acceptance 2): killed sender, concurrent senders, duplicates, full disk, garbage on
// the port, unknown AET, bad UIDs; and fetch against an archive that is down. All on 127.0.0.1.
#include <atomic>
#include <random>
#include <set>

#include "../net_test_util.hpp"
#include <gtest/gtest.h>
#include <sys/mount.h>

#include <planecast/core/error.hpp>
#include <planecast/net/net.hpp>

namespace net = planecast::net;
using namespace planecast::net::test;

namespace {

struct RunningListener {
    std::unique_ptr<net::Listener> listener;
    std::thread thread;
    int port = 0;
    explicit RunningListener(net::ListenOptions o) {
        o.port = 0;
        listener = std::make_unique<net::Listener>(o);
        port = listener->open();
        thread = std::thread([this] { listener->serve(); });
    }
    ~RunningListener() {
        listener->stop();
        thread.join();
    }
    net::Peer peer() const { return {"LISTEN", "127.0.0.1", port}; }
};

net::ListenOptions options(const fs::path& out) {
    net::ListenOptions o;
    o.aet = "LISTEN";
    o.out = out;
    o.timeout_s = 5;
    return o;
}

std::vector<fs::path> make_series(const fs::path& dir, const std::string& tag, int n,
                                  int rows = 16) {
    fs::create_directories(dir);
    std::vector<fs::path> v;
    for (int i = 0; i < n; ++i)
        v.push_back(write_instance(
            dir, "1.2.826.0.1.3680043.2.1125.1." + tag, "1.2.826.0.1.3680043.2.1125.2." + tag,
            "1.2.826.0.1.3680043.2.1125.3." + tag + "." + std::to_string(i + 1), rows));
    return v;
}

// Every file under `dir` is a complete instance named after its SOP Instance UID, and no
// temporary is left behind.
void expect_only_complete_instances(const fs::path& dir) {
    for (const auto& f : files_under(dir)) {
        ASSERT_EQ(f.extension(), ".dcm") << f;
        DcmFileFormat ff;
        ASSERT_TRUE(ff.loadFile(f.c_str()).good()) << f;
        OFString sop;
        ff.getDataset()->findAndGetOFString(DCM_SOPInstanceUID, sop);
        EXPECT_EQ(f.stem().string(), sop.c_str());
        DcmElement* px = nullptr;
        EXPECT_TRUE(ff.getDataset()->findAndGetElement(DCM_PixelData, px).good()) << f;
    }
}

}  // namespace

TEST(NetListen, ConcurrentSendersStoreEveryInstanceOnce) {
    const fs::path d = temp_dir("concurrent");
    RunningListener l(options(d / "out"));
    std::vector<std::vector<fs::path>> sets;
    for (int s = 0; s < 4; ++s)
        sets.push_back(make_series(d / ("in" + std::to_string(s)), std::to_string(s), 50));
    std::vector<std::thread> senders;
    std::atomic<int> sent{0};
    for (int s = 0; s < 4; ++s)
        senders.emplace_back([&, s] { sent += net::send_files(l.peer(), "SENDER", sets[s]).sent; });
    for (auto& t : senders) t.join();
    EXPECT_EQ(sent.load(), 200);
    EXPECT_EQ(files_under(d / "out").size(), 200u);
    expect_only_complete_instances(d / "out");
    // duplicate resend: all four sets again, concurrently: still 200 files, 200 duplicates
    senders.clear();
    for (int s = 0; s < 4; ++s)
        senders.emplace_back([&, s] { net::send_files(l.peer(), "SENDER", sets[s]); });
    for (auto& t : senders) t.join();
    EXPECT_EQ(files_under(d / "out").size(), 200u);
    EXPECT_EQ(l.listener->stats().stored, 200u);
    EXPECT_EQ(l.listener->stats().duplicates, 200u);
}

TEST(NetListen, KilledSenderLeavesNoPartialInstanceAndResendCompletes) {
    const fs::path d = temp_dir("killed");
    RunningListener l(options(d / "out"));
    // 512 x 512 instances make each C-STORE long enough to be cut in the middle.
    const auto files = make_series(d / "in", "9", 40, 512);
    std::vector<std::string> argv = {
        "/usr/bin/storescu",   "-aet", "SENDER", "-aec", "LISTEN", "127.0.0.1",
        std::to_string(l.port)};
    for (const auto& f : files) argv.push_back(f.string());
    {
        Child sender(argv, d / "storescu");
        ASSERT_TRUE(wait_until([&] { return files_under(d / "out").size() >= 3; }, 30));
        sender.signal(SIGKILL);
        sender.wait();
    }
    const auto after_kill = files_under(d / "out").size();
    ASSERT_LT(after_kill, files.size()) << "sender finished before it was killed";
    // the association thread notices the dead peer; nothing partial may remain
    ASSERT_TRUE(wait_until([&] { return l.listener->stats().associations >= 1; }, 5));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    expect_only_complete_instances(d / "out");
    const auto r = net::send_files(l.peer(), "SENDER", files);
    EXPECT_EQ(r.sent, static_cast<int>(files.size()));
    EXPECT_EQ(files_under(d / "out").size(), files.size());
    expect_only_complete_instances(d / "out");
}

TEST(NetListen, FullDiskGivesFailureStatusNeverFalseSuccess) {
    const fs::path d = temp_dir("fulldisk");
    const fs::path out = d / "tmpfs";
    fs::create_directories(out);
    if (::mount("tmpfs", out.c_str(), "tmpfs", 0, "size=1m") != 0)
        GTEST_SKIP() << "cannot mount a tmpfs here (" << std::strerror(errno) << ")";
    {
        RunningListener l(options(out));
        const auto files =
            make_series(d / "in", "7", 8, 256);  // 128 KiB each: 1 MiB does not hold 8
        try {
            net::send_files(l.peer(), "SENDER", files);
            ADD_FAILURE() << "every instance claimed stored on a 1 MiB disk";
        } catch (const planecast::Error& e) {
            EXPECT_EQ(e.code(), planecast::Errc::WriteFailed) << e.what();
            EXPECT_NE(std::string(e.what()).find("refused"), std::string::npos) << e.what();
        }
        const auto st = l.listener->stats();
        EXPECT_GT(st.failed, 0u);
        EXPECT_EQ(files_under(out).size(), st.stored);  // what was acknowledged is what is there
        expect_only_complete_instances(out);
    }
    ::umount(out.c_str());
}

TEST(NetListen, GarbageOnThePortDoesNotStopIt) {
    const fs::path d = temp_dir("garbage");
    RunningListener l(options(d / "out"));
    std::mt19937 rng(15);
    // A valid A-ASSOCIATE-RQ header (type 1, long length) whose body never comes, then noise.
    const std::string truncated("\x01\x00\x00\x00\x01\x00\x00\x01", 8);
    for (int i = 0; i < 40; ++i) {
        const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_port = htons(static_cast<uint16_t>(l.port));
        a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
        std::string bytes = i % 2 ? truncated : std::string();
        const std::size_t n = rng() % 3000;
        for (std::size_t k = 0; k < n; ++k) bytes += static_cast<char>(rng());
        (void)!::send(fd, bytes.data(), bytes.size(), MSG_NOSIGNAL);
        ::close(fd);
    }
    EXPECT_TRUE(net::echo(l.peer(), "SENDER", 5));
    const auto files = make_series(d / "in", "8", 3);
    EXPECT_EQ(net::send_files(l.peer(), "SENDER", files).sent, 3);
}

TEST(NetListen, UnknownCallingAetIsRejected) {
    const fs::path d = temp_dir("allow");
    auto o = options(d / "out");
    o.allow = {"GOOD"};
    RunningListener l(o);
    const auto files = make_series(d / "in", "6", 2);
    EXPECT_FALSE(net::echo(l.peer(), "EVIL", 5));
    try {
        net::send_files(l.peer(), "EVIL", files);
        ADD_FAILURE() << "association from EVIL accepted";
    } catch (const planecast::Error& e) {
        EXPECT_EQ(e.code(), planecast::Errc::InputMissing);
        EXPECT_NE(std::string(e.what()).find("LISTEN@127.0.0.1"), std::string::npos) << e.what();
    }
    EXPECT_TRUE(files_under(d / "out").empty());
    EXPECT_GE(l.listener->stats().refused, 2u);
    EXPECT_EQ(net::send_files(l.peer(), "GOOD", files).sent, 2);
}

TEST(NetListen, UidFailingTheGrammarIsRefusedBeforeAnyPath) {
    const fs::path d = temp_dir("baduid");
    RunningListener l(options(d / "out"));
    fs::create_directories(d / "in");
    const auto f = write_instance(d / "in", "1.2.3/../../escaped", "1.2.4", "1.2.5");
    EXPECT_THROW(net::send_files(l.peer(), "SENDER", {f}), planecast::Error);
    EXPECT_TRUE(files_under(d / "out").empty());
    EXPECT_FALSE(fs::exists(d / "escaped"));
    EXPECT_EQ(l.listener->stats().failed, 1u);
}

TEST(NetListen, LogsCarryNoPhi) {
    const fs::path d = temp_dir("phi");
    const int port = free_port();
    Child listen(
        {app("planecast-listen").string(), "--aet", "LISTEN", "--port", std::to_string(port),
         "--out", (d / "out").string(), "--idle", "0.2", "--on-study", "true"},
        d / "listen");
    ASSERT_TRUE(wait_until(
        [&] {
            return net::echo({"LISTEN", "127.0.0.1", port}, "SENDER", 2);
        },
        20));
    const auto files = make_series(d / "in", "5", 5);
    EXPECT_EQ(net::send_files({"LISTEN", "127.0.0.1", port}, "SENDER", files).sent, 5);
    std::this_thread::sleep_for(std::chrono::milliseconds(600));
    listen.signal(SIGTERM);
    EXPECT_EQ(listen.wait_for(20), 0);
    const std::string log = listen.stdout_text() + listen.stderr_text();
    EXPECT_NE(log.find("5 stored"), std::string::npos) << log;
    EXPECT_EQ(log.find(kPhiName), std::string::npos) << log;
    EXPECT_EQ(log.find(kPhiId), std::string::npos) << log;
}

TEST(NetFetch, ArchiveDownExitsNonZeroWithOneLine) {
    const fs::path d = temp_dir("down");
    const int port = free_port();  // nothing listens there
    const int rc =
        run({app("planecast-fetch").string(), "--from", "ORTHANC@127.0.0.1:" + std::to_string(port),
             "--study", "1.2.3", "--out", (d / "out").string(), "--timeout", "5"},
            d / "fetch", 30);
    EXPECT_EQ(rc, static_cast<int>(planecast::Errc::InputMissing));
    const std::string err = slurp(d / "fetch.err");
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_NE(err.find("cannot open an association with ORTHANC@127.0.0.1"), std::string::npos)
        << err;
}

TEST(NetTls, SelfSignedRoundTripWithStorescuAndStorescp) {
    const fs::path d = temp_dir("tls");
    const std::string key = (d / "key.pem").string(), cert = (d / "cert.pem").string();
    ASSERT_EQ(run({"/usr/bin/openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout",
                   key, "-out", cert, "-days", "2", "-subj", "/CN=127.0.0.1"},
                  d / "openssl", 60),
              0)
        << slurp(d / "openssl.err");
    const net::Tls tls{cert, key, cert};  // the self-signed certificate is its own CA
    const auto files = make_series(d / "in", "4", 3);
    // 1. DCMTK's storescu over TLS into our TLS listener
    auto o = options(d / "out");
    o.tls = tls;
    {
        RunningListener l(o);
        std::vector<std::string> argv = {"/usr/bin/storescu",
                                         "+tls",
                                         key,
                                         cert,
                                         "+cf",
                                         cert,
                                         "-aet",
                                         "SENDER",
                                         "-aec",
                                         "LISTEN",
                                         "127.0.0.1",
                                         std::to_string(l.port)};
        for (const auto& f : files) argv.push_back(f.string());
        EXPECT_EQ(run(argv, d / "storescu", 60), 0) << slurp(d / "storescu.err");
        EXPECT_EQ(files_under(d / "out").size(), 3u);
        // a plain-TCP peer does not get in, and the listener keeps serving TLS
        EXPECT_FALSE(net::echo(l.peer(), "PLAIN", 3));
        EXPECT_TRUE(net::echo(l.peer(), "SENDER", 5, tls));
    }
    // 2. our sender over TLS into DCMTK's storescp with TLS
    const int port = free_port();
    Child scp({"/usr/bin/storescp", "+tls", key, cert, "+cf", cert, "-od", (d / "scp").string(),
               std::to_string(port)},
              d / "storescp");
    fs::create_directories(d / "scp");
    const net::Peer peer{"ANY-SCP", "127.0.0.1", port};
    ASSERT_TRUE(wait_until([&] { return net::echo(peer, "SENDER", 2, tls); }, 20))
        << slurp(d / "storescp.err");
    EXPECT_EQ(net::send_files(peer, "SENDER", files, 10, tls).sent, 3);
    EXPECT_EQ(files_under(d / "scp").size(), 3u);
}
