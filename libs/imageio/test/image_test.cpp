// SPDX-License-Identifier: Apache-2.0 — libs/imageio/test/image_test.cpp: round trips through
// PNG, TIFF and EXR, and the error paths (unknown extension, unwritable folder).
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include <planecast/core/error.hpp>
#include <planecast/imageio/image.hpp>
#include <planecast/testing/test_dir.hpp>

namespace fs = std::filesystem;
namespace pio = planecast::imageio;

namespace {

fs::path temp_dir() { return planecast::testing::fresh_test_dir("planecast_imageio_test"); }

// A deterministic non-trivial pattern so that row/column swaps or flips are caught.
pio::Image pattern(int w, int h, int ch, pio::PixelType t) {
    pio::Image im = pio::Image::make(w, h, ch, t);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < ch; ++c) {
                const std::size_t i = (static_cast<std::size_t>(y) * w + x) * ch + c;
                const int v = (x * 7 + y * 31 + c * 101) % 256;
                if (t == pio::PixelType::U8) im.u8[i] = static_cast<std::uint8_t>(v);
                if (t == pio::PixelType::U16) im.u16[i] = static_cast<std::uint16_t>(v * 257 + x);
                if (t == pio::PixelType::F32) im.f32[i] = static_cast<float>(v) * 0.37f - 12.5f;
            }
    return im;
}

void expect_same(const pio::Image& a, const pio::Image& b) {
    ASSERT_EQ(a.width, b.width);
    ASSERT_EQ(a.height, b.height);
    ASSERT_EQ(a.channels, b.channels);
    ASSERT_EQ(a.type, b.type);
    EXPECT_EQ(a.u8, b.u8);
    EXPECT_EQ(a.u16, b.u16);
    EXPECT_EQ(a.f32, b.f32);
}

}  // namespace

TEST(ImageIo, RoundTripsPngAndTiffAt8And16BitsGreyRgbRgba) {
    const fs::path dir = temp_dir();
    for (const char* ext : {".png", ".tif", ".tiff"})
        for (const auto t : {pio::PixelType::U8, pio::PixelType::U16})
            for (const int ch : {1, 3, 4}) {
                const fs::path p = dir / ("rt_" + std::to_string(ch) + "_" +
                                          std::to_string(static_cast<int>(t)) + ext);
                const auto im = pattern(37, 23, ch, t);
                pio::write_image(p, im);
                SCOPED_TRACE(p.string());
                expect_same(pio::read_image(p), im);
            }
    fs::remove_all(dir);
}

TEST(ImageIo, RoundTripsExrFloatExactly) {
    const fs::path dir = temp_dir();
    for (const int ch : {1, 3, 4}) {
        const fs::path p = dir / ("rt_" + std::to_string(ch) + ".exr");
        const auto im = pattern(19, 11, ch, pio::PixelType::F32);
        pio::write_image(p, im);
        expect_same(pio::read_image(p), im);
    }
    fs::remove_all(dir);
}

TEST(ImageIo, KeepsTextMetadataAndLeavesNoTemporaryFiles) {
    const fs::path dir = temp_dir();
    auto im = pattern(8, 8, 1, pio::PixelType::U8);
    im.metadata.emplace_back("planecast:window", "W=80 L=40");
    pio::write_image(dir / "m.png", im);
    const auto back = pio::read_image(dir / "m.png");
    bool found = false;
    for (const auto& [k, v] : back.metadata) found = found || (v == "W=80 L=40");
    EXPECT_TRUE(found);
    int files = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
    EXPECT_EQ(files, 1);
    fs::remove_all(dir);
}

// The same pixels give the same bytes: no wall-clock time in any format (a TIFF used to carry
// TIFFTAG_DATETIME, which made planecast-window's 16-bit TIFFs differ from run to run)
TEST(ImageIo, WritesNoTimestampSoTheSameImageGivesTheSameBytes) {
    const fs::path dir = temp_dir();
    for (const char* ext : {".png", ".tif", ".exr"}) {
        const auto t = std::string(ext) == ".exr" ? pio::PixelType::F32 : pio::PixelType::U16;
        const auto im = pattern(8, 8, 3, t);
        pio::write_image(dir / (std::string("a") + ext), im);
        const auto back = pio::read_image(dir / (std::string("a") + ext));
        for (const auto& [k, v] : back.metadata) EXPECT_NE(k, "DateTime") << ext << ": " << v;
    }
    fs::remove_all(dir);
}

TEST(ImageIo, RejectsUnknownExtensionAndWrongPixelType) {
    const fs::path dir = temp_dir();
    const auto im = pattern(4, 4, 1, pio::PixelType::U8);
    try {
        pio::write_image(dir / "x.bmpx", im);
        FAIL() << "unknown extension accepted";
    } catch (const planecast::Error& e) {
        EXPECT_EQ(e.code(), planecast::Errc::Usage);
        EXPECT_NE(std::string(e.what()).find("x.bmpx"), std::string::npos) << e.what();
    }
    EXPECT_THROW(pio::write_image(dir / "x.exr", im), planecast::Error);
    EXPECT_THROW(pio::write_image(dir / "x.png", pattern(4, 4, 1, pio::PixelType::F32)),
                 planecast::Error);
    EXPECT_FALSE(fs::exists(dir / "x.exr"));
    EXPECT_FALSE(fs::exists(dir / "x.png"));
    fs::remove_all(dir);
}

TEST(ImageIo, ReportsUnwritableFolderAndMissingInput) {
    const fs::path dir = temp_dir();
    const auto im = pattern(4, 4, 1, pio::PixelType::U8);
    try {
        pio::write_image(dir / "no" / "such" / "folder" / "x.png", im);
        FAIL() << "write into a missing folder succeeded";
    } catch (const planecast::Error& e) {
        EXPECT_EQ(e.code(), planecast::Errc::WriteFailed);
        EXPECT_NE(std::string(e.what()).find("x.png"), std::string::npos) << e.what();
    }
    // A file where the folder should be is not writable either
    pio::write_image(dir / "plain.png", im);
    EXPECT_THROW(pio::write_image(dir / "plain.png" / "x.png", im), planecast::Error);
    try {
        pio::read_image(dir / "absent.png");
        FAIL() << "read of a missing file succeeded";
    } catch (const planecast::Error& e) {
        EXPECT_EQ(e.code(), planecast::Errc::InputMissing);
    }
    fs::remove_all(dir);
}
