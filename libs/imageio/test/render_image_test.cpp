// SPDX-License-Identifier: Apache-2.0 — libs/imageio/test/render_image_test.cpp: the pixel type
// of a rendered image from its file name (planecast-render and the Python module alike).
#include <string>

#include <gtest/gtest.h>

#include <planecast/core/error.hpp>
#include <planecast/imageio/render_image.hpp>

namespace pio = planecast::imageio;

TEST(RenderPixelType, PngIsSrgb8AndExrFloatInAnyCase) {
    EXPECT_EQ(pio::render_pixel_type("out/a.png"), pio::PixelType::U8);
    EXPECT_EQ(pio::render_pixel_type("A.PNG"), pio::PixelType::U8);
    EXPECT_EQ(pio::render_pixel_type("b.exr"), pio::PixelType::F32);
    EXPECT_EQ(pio::render_pixel_type("dir.png/b.Exr"), pio::PixelType::F32);
}

TEST(RenderPixelType, OtherNamesAreUsageErrorsNamingThePath) {
    for (const char* bad : {"a.tif", "a.jpg", "png", "out/", "a.png.gz"}) {
        try {
            pio::render_pixel_type(bad);
            FAIL() << bad;
        } catch (const planecast::Error& e) {
            EXPECT_EQ(e.code(), planecast::Errc::Usage) << bad;
            EXPECT_EQ(std::string(e.what()),
                      std::string(bad) + ": output must end in .png or .exr");
        }
    }
}
