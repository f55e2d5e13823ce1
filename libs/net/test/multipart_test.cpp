// SPDX-License-Identifier: Apache-2.0 — libs/net/test/multipart_test.cpp: the streaming
// multipart/related parser of WADO-RS answers (src/multipart.hpp), fed the way a socket delivers
// bytes: a boundary split at every chunk position, chunks of every size, transport padding, a
// part larger than a chunk, a missing closing boundary (issue 25 point 5).
#include "../src/multipart.hpp"

#include <chrono>
#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>

namespace pd = planecast::net::detail;

namespace {

const std::string kBoundary = "b0undary-7f3e";

// The parts as a multipart/related body: preamble, parts (each with a Content-Type header, or
// none), `padding` after every delimiter (RFC 2046 transport padding), closing delimiter,
// epilogue; `close` = false leaves the closing delimiter out
std::string body(const std::vector<std::string>& parts, const std::string& padding = "",
                 bool close = true, bool headers = true) {
    std::string b = "preamble, ignored\r\n";
    for (const auto& p : parts) {
        b += "--" + kBoundary + padding + "\r\n";
        if (headers) b += "Content-Type: application/dicom\r\nContent-Length: 0\r\n";
        b += "\r\n" + p + "\r\n";
    }
    if (close) b += "--" + kBoundary + "--" + padding + "\r\nepilogue, ignored";
    return b;
}

// Parts of awkward content: empty, CRLFs, a near-delimiter ("--b0undar" and "\r\n--b0und"),
// and one much larger than any chunk below
std::vector<std::string> awkward_parts() {
    std::string big(100000, '\0');
    for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<char>((i * 131) % 251);
    return {"DICM first part", "", "\r\n\r\nline\r\n--b0undar\r\n--" + kBoundary.substr(0, 6), big,
            "last"};
}

struct Fed {
    std::vector<std::string> parts;
    bool complete = false;
};

// Feeds `b` in the given chunk sizes (the last repeated until the end)
Fed feed(const std::string& b, const std::vector<std::size_t>& sizes) {
    Fed f;
    pd::Multipart mp;
    mp.set_boundary(kBoundary);
    mp.on_part = [&](std::string_view p) { f.parts.emplace_back(p); };
    std::size_t at = 0, i = 0;
    while (at < b.size()) {
        const std::size_t n = std::min(sizes[std::min(i++, sizes.size() - 1)], b.size() - at);
        mp.feed(b.data() + at, n);
        at += n;
    }
    f.complete = mp.complete();
    EXPECT_EQ(mp.parts(), static_cast<int>(f.parts.size()));
    return f;
}

}  // namespace

TEST(Multipart, BoundarySplitAtEveryChunkPosition) {
    const auto parts = awkward_parts();
    const std::string b = body(parts);
    // Two chunks, split at every byte of the first delimiters, the headers, the last delimiter
    // and the closing one (and everywhere else in steps of 97 bytes)
    int splits = 0;
    for (std::size_t cut = 0; cut <= b.size();
         cut += (cut < 400 || cut + 400 > b.size()) ? 1 : 97) {
        const Fed f = feed(b, {cut == 0 ? b.size() : cut, b.size()});
        ASSERT_TRUE(f.complete) << "cut at " << cut;
        ASSERT_EQ(f.parts, parts) << "cut at " << cut;
        ++splits;
    }
    EXPECT_GT(splits, 800);
}

TEST(Multipart, ChunksOfEverySizeIncludingOneByte) {
    const auto parts = awkward_parts();
    const std::string b = body(parts);
    for (std::size_t n : {std::size_t{1}, std::size_t{2}, std::size_t{3}, std::size_t{7},
                          std::size_t{16}, std::size_t{1000}, std::size_t{16384}, b.size()}) {
        const Fed f = feed(b, {n});
        EXPECT_TRUE(f.complete) << n;
        EXPECT_EQ(f.parts, parts) << n;
    }
    // A part larger than a chunk arrives whole, once, after its delimiter
    const Fed f = feed(b, {4096});
    ASSERT_EQ(f.parts.size(), parts.size());
    EXPECT_EQ(f.parts[3].size(), 100000u);
}

TEST(Multipart, SearchIsLinearInThePartSize) {
    // A 4 MB instance in 64-byte reads: each feed searches only the new bytes. Searching the
    // whole part again on every feed (the parser before issue 25) scans ~130 GB here: minutes,
    // not the milliseconds this takes
    // (line breaks and dashes everywhere: every byte is a candidate delimiter start)
    std::string big;
    while (big.size() < (std::size_t{4} << 20)) big += "\r\n-";
    const auto t0 = std::chrono::steady_clock::now();
    const Fed f = feed(body({big, "tail"}), {64});
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_TRUE(f.complete);
    ASSERT_EQ(f.parts.size(), 2u);
    EXPECT_EQ(f.parts[0].size(), big.size());
    EXPECT_LT(s, 10.0);
}

TEST(Multipart, TransportPaddingAfterDelimitersIsIgnored) {
    const auto parts = awkward_parts();
    for (const std::string padding : {" ", "\t", "  \t "}) {
        const std::string b = body(parts, padding);
        for (std::size_t n : {std::size_t{1}, std::size_t{5}, b.size()}) {
            const Fed f = feed(b, {n});
            EXPECT_TRUE(f.complete) << "padding of " << padding.size() << ", chunks " << n;
            EXPECT_EQ(f.parts, parts) << "padding of " << padding.size() << ", chunks " << n;
        }
    }
}

TEST(Multipart, PartsWithoutHeadersStartWithTheirBlankLine) {
    const std::vector<std::string> parts{"a", "bb", ""};
    const Fed f = feed(body(parts, "", true, false), {1});
    EXPECT_TRUE(f.complete);
    EXPECT_EQ(f.parts, parts);
}

TEST(Multipart, MissingClosingBoundaryIsIncompleteAndKeepsTheLastPartBack) {
    const auto parts = awkward_parts();
    const std::string b = body(parts, "", false);
    for (std::size_t n : {std::size_t{1}, std::size_t{4096}, b.size()}) {
        const Fed f = feed(b, {n});
        EXPECT_FALSE(f.complete) << n;
        // Every part followed by a delimiter arrived; the last one has no delimiter after it,
        // so it may be cut short and is not handed on
        ASSERT_EQ(f.parts.size(), parts.size() - 1) << n;
        EXPECT_EQ(f.parts, std::vector<std::string>(parts.begin(), parts.end() - 1)) << n;
    }
    // A stream cut inside the closing delimiter is incomplete too (whether "--b0undary-" ends
    // the body or starts padding is not known yet: the last part is held back)
    const std::string full = body(parts);
    const auto closing = full.rfind("--" + kBoundary + "--");
    const Fed f = feed(full.substr(0, closing + kBoundary.size() + 3), {1});
    EXPECT_FALSE(f.complete);
    EXPECT_EQ(f.parts.size(), parts.size() - 1);
    // Nothing but a preamble: no part, incomplete
    EXPECT_FALSE(feed("just text\r\n", {1}).complete);
}

TEST(Multipart, BoundaryOfAContentType) {
    EXPECT_EQ(pd::boundary_of("multipart/related; type=\"application/dicom\"; boundary=abc"),
              "abc");
    EXPECT_EQ(pd::boundary_of("multipart/related; boundary=\"a b;c\"; type=x"), "a b;c");
    EXPECT_EQ(pd::boundary_of("multipart/related; boundary=abc; type=x"), "abc");
    EXPECT_EQ(pd::boundary_of("application/dicom"), "");
}
