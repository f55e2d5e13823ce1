// SPDX-License-Identifier: Apache-2.0 — net/test/uid_test.cpp: the UID grammar gates every path
// (issue 15, acceptance 3), peers parse strictly.
#include <gtest/gtest.h>

#include <planecast/core/error.hpp>
#include <planecast/net/net.hpp>

namespace net = planecast::net;

TEST(NetUid, GrammarAcceptsRealUids) {
    EXPECT_TRUE(net::valid_uid("1.2.840.10008.5.1.4.1.1.2"));
    EXPECT_TRUE(net::valid_uid("1.3.46.670589.33.1.15053592413351079234.27718218421047494460"));
    EXPECT_TRUE(net::valid_uid("2.25.0"));
    EXPECT_TRUE(net::valid_uid("0"));
}

TEST(NetUid, GrammarRefusesWhatCouldEscapeAPath) {
    for (const char* bad : {"", ".", "..", "1..2", "1.2.", ".1.2", "1.02", "1.2/3", "../1.2",
                            "1.2\\3", "1.2 3", "1.2.3a", "-1.2"})
        EXPECT_FALSE(net::valid_uid(bad)) << bad;
    EXPECT_FALSE(net::valid_uid(std::string(65, '1')));
    EXPECT_TRUE(net::valid_uid(std::string(64, '1')));
}

TEST(NetUid, InstancePathRefusesBeforeBuilding) {
    EXPECT_EQ(net::instance_path("/d", "1.2", "1.2.3", "1.2.3.4"),
              std::filesystem::path("/d/1.2/1.2.3/1.2.3.4.dcm"));
    try {
        net::instance_path("/d", "1.2", "../../etc", "1.2.3.4");
        FAIL() << "no error";
    } catch (const planecast::Error& e) {
        EXPECT_EQ(e.code(), planecast::Errc::BadDicom);
        EXPECT_NE(std::string(e.what()).find("UID grammar"), std::string::npos);
    }
}

TEST(NetPeer, ParsesAetHostPort) {
    const auto p = net::parse_peer("ORTHANC@127.0.0.1:4242");
    EXPECT_EQ(p.aet, "ORTHANC");
    EXPECT_EQ(p.host, "127.0.0.1");
    EXPECT_EQ(p.port, 4242);
    for (const char* bad : {"ORTHANC", "@h:1", "A@:1", "A@h:", "A@h:0", "A@h:70000", "A@h:12x",
                            "AETITLEMORETHAN16@h:1"})
        EXPECT_THROW(net::parse_peer(bad), planecast::Error) << bad;
}
