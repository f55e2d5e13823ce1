// SPDX-License-Identifier: Apache-2.0 — libs/report/test/html_test.cpp: escaping, base64 and the
// pseudonymous key.
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <planecast/report/html.hpp>

namespace pr = planecast::report;

TEST(EscapeHtml, EscapesMarkupAndQuotes) {
    EXPECT_EQ(pr::escape_html("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c&#39;");
    EXPECT_EQ(pr::escape_html("plain"), "plain");
}

TEST(Base64, MatchesRfc4648Vectors) {
    // RFC 4648 §10 test vectors
    const std::vector<std::pair<std::string, std::string>> cases{{"", ""},
                                                                 {"f", "Zg=="},
                                                                 {"fo", "Zm8="},
                                                                 {"foo", "Zm9v"},
                                                                 {"foob", "Zm9vYg=="},
                                                                 {"fooba", "Zm9vYmE="},
                                                                 {"foobar", "Zm9vYmFy"}};
    for (const auto& [in, out] : cases) {
        const std::vector<std::uint8_t> bytes(in.begin(), in.end());
        EXPECT_EQ(pr::base64_encode(bytes), out) << in;
    }
    const std::vector<std::uint8_t> high{0xff, 0xfe, 0x00};
    EXPECT_EQ(pr::data_uri("image/png", high), "data:image/png;base64,//4A");
}

TEST(PseudonymKey, IsStablePerStudyAndHidesTheUid) {
    const std::string uid = "1.2.826.0.1.3680043.2.1125.1";
    const std::string key = pr::pseudonym_key(uid);
    EXPECT_EQ(key, pr::pseudonym_key(uid));
    EXPECT_NE(key, pr::pseudonym_key(uid + "2"));
    EXPECT_EQ(key.size(), 15u);
    EXPECT_EQ(key.rfind("PC-", 0), 0u);
    EXPECT_EQ(key.find("1.2.826"), std::string::npos);
}
