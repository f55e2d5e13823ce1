// SPDX-License-Identifier: Apache-2.0 — libs/imageio/test/codec_test.cpp: OpenImageIO is mapped
// into a process only by its first image read or write (the codec module, src/codec.hpp).
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include <gtest/gtest.h>
#include <link.h>

#include <planecast/core/error.hpp>
#include <planecast/imageio/image.hpp>
#include <planecast/testing/test_dir.hpp>

namespace fs = std::filesystem;
namespace pio = planecast::imageio;

namespace {

// Whether a shared object whose path contains `name` is mapped into this process.
bool mapped(const char* name) {
    struct Query {
        const char* name;
        bool found;
    } q{name, false};
    dl_iterate_phdr(
        [](dl_phdr_info* info, std::size_t, void* data) {
            auto* query = static_cast<Query*>(data);
            if (info->dlpi_name && std::strstr(info->dlpi_name, query->name)) query->found = true;
            return 0;
        },
        &q);
    return q.found;
}

}  // namespace

// The child is a fresh process of this binary (threadsafe style re-executes it), so no other
// test of the binary has loaded the codec; each exit code names the step that failed.
TEST(ImageCodec, OpenImageIoIsMappedOnlyByTheFirstImage) {
#if PLANECAST_IMAGEIO_LINKED
    GTEST_SKIP() << "the sanitizer build links the codec in (libs/imageio/CMakeLists.txt)";
#endif
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    const fs::path dir = planecast::testing::fresh_test_dir("planecast_imageio_codec_test");
    EXPECT_EXIT(
        {
            if (mapped("libOpenImageIO")) std::_Exit(1);
            // Errors found before any pixel is encoded do not load it either
            pio::Image im = pio::Image::make(4, 3, 1, pio::PixelType::U8);
            try {
                pio::write_image(dir / "bad.jpg", im);
            } catch (const planecast::Error&) {
            }
            try {
                (void)pio::read_image(dir / "missing.png");
            } catch (const planecast::Error&) {
            }
            if (mapped("libOpenImageIO") || mapped("libplanecast_imageio_oiio")) std::_Exit(2);
            pio::write_image(dir / "a.png", im);
            if (!mapped("libOpenImageIO") || !mapped("libplanecast_imageio_oiio")) std::_Exit(3);
            if (pio::read_image(dir / "a.png").u8 != im.u8) std::_Exit(4);
            std::_Exit(0);
        },
        ::testing::ExitedWithCode(0), "");
}
