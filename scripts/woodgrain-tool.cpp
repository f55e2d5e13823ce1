// SPDX-License-Identifier: Apache-2.0 — scripts/woodgrain-tool.cpp: helper of
// scripts/woodgrain-crops.sh (built by it under the build tree, not part of the product):
//   woodgrain-tool REF.exr TEST.exr TEST.png CROP.png X0 Y0 W H
// prints the error of TEST.exr against REF.exr (linear RGB: RMSE, PSNR, max, p99) and writes
// the W×H crop at (X0, Y0) of TEST.png, enlarged 2× (nearest), as CROP.png.
#include <cstdio>
#include <cstdlib>

#include <planecast/imageio/image.hpp>
#include <planecast/metrics/metrics.hpp>

int main(int argc, char** argv) {
    if (argc != 9) {
        std::fprintf(stderr,
                     "usage: woodgrain-tool REF.exr TEST.exr TEST.png CROP.png X0 Y0 W H\n");
        return 2;
    }
    namespace io = planecast::imageio;
    const io::Image ref = io::read_image(argv[1]);
    const io::Image img = io::read_image(argv[2]);
    const planecast::metrics::ErrorStats e =
        planecast::metrics::compare({ref.f32, ref.width, ref.height, ref.channels},
                                    {img.f32, img.width, img.height, img.channels});
    std::printf("rmse %.5f psnr %.2f dB max %.4f p99 %.4f\n", e.rmse, e.psnr_db, e.max_abs,
                e.p99_abs);
    const io::Image png = io::read_image(argv[3]);
    const int x0 = std::atoi(argv[5]), y0 = std::atoi(argv[6]), w = std::atoi(argv[7]),
              h = std::atoi(argv[8]);
    io::Image crop = io::Image::make(2 * w, 2 * h, 3, io::PixelType::U8);
    for (int y = 0; y < 2 * h; ++y)
        for (int x = 0; x < 2 * w; ++x)
            for (int c = 0; c < 3; ++c)
                crop.u8[3 * (y * 2 * w + x) + c] =
                    png.u8[png.channels * ((y0 + y / 2) * png.width + x0 + x / 2) + c];
    io::write_image(argv[4], crop);
    return 0;
}
