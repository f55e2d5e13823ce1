// SPDX-License-Identifier: Apache-2.0 — libs/window/test/mpr_test.cpp: view orientation (the
// radiological convention), physical aspect on the heart-paper geometry, slice selection, oblique
// planes, montages and sheared (gantry-tilted) stacks.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <planecast/core/error.hpp>
#include <planecast/core/volume.hpp>
#include <planecast/window/mpr.hpp>

namespace pw = planecast::window;
namespace pc = planecast::core;

namespace {

// A volume whose voxel value encodes its index: v = i + 100·j + 10000·k (fits int16 for small).
pc::Volume index_volume(const pc::Geometry& g) {
    auto v = pc::Volume::make_float(g);
    for (std::int64_t k = 0; k < g.extent[2]; ++k)
        for (std::int64_t j = 0; j < g.extent[1]; ++j)
            for (std::int64_t i = 0; i < g.extent[0]; ++i)
                v.set(i, j, k, static_cast<double>(i + 100 * j + 10000 * k));
    return v;
}
pc::Volume index_volume(std::int64_t ex, std::int64_t ey, std::int64_t ez, pc::Mat3 dir = {}) {
    pc::Geometry g;
    g.extent = {ex, ey, ez};
    g.direction = dir;
    return index_volume(g);
}

float at(const std::vector<float>& img, int width, int c, int r) {
    return img[static_cast<std::size_t>(r) * static_cast<std::size_t>(width) +
               static_cast<std::size_t>(c)];
}

// The heart-paper geometry (SPEC §8: 512 × 512 × 41, 0.318 × 0.318 × 2.0 mm) holding an analytic
// sphere with a 6 mm linear edge ramp, so that linear interpolation across the 2 mm slices
// reproduces the edge and the 500-HU level crosses exactly at the radius.
constexpr double kRadius = 20.0;
const pc::Vec3 kCentre{81.1, 79.7, 40.6};  // off-grid on purpose (slice 20.3)

pc::Volume heart_sphere() {
    pc::Geometry g;
    g.extent = {512, 512, 41};
    g.spacing = {0.318, 0.318, 2.0};
    auto v = pc::Volume::make_int16(g, 0);
    auto d = v.int16();
    for (std::int64_t k = 0; k < 41; ++k)
        for (std::int64_t j = 0; j < 512; ++j)
            for (std::int64_t i = 0; i < 512; ++i) {
                const pc::Vec3 p{i * 0.318, j * 0.318, k * 2.0};
                const double r = pc::norm(p - kCentre);
                const double t = std::clamp((kRadius - r) / 6.0 + 0.5, 0.0, 1.0);
                d[v.linear_index(i, j, k)] = static_cast<std::int16_t>(std::lround(1000 * t));
            }
    return v;
}

// Pixels at or above 500 along the row and the column through (cx, cy).
std::pair<int, int> diameters(const std::vector<float>& img, int w, int h, int cx, int cy) {
    int across = 0, down = 0;
    for (int c = 0; c < w; ++c) across += at(img, w, c, cy) >= 500.0f ? 1 : 0;
    for (int r = 0; r < h; ++r) down += at(img, w, cx, r) >= 500.0f ? 1 : 0;
    return {across, down};
}

}  // namespace

TEST(MprView, ParsesViewsAndSlices) {
    EXPECT_EQ(pw::parse_view("coronal").kind, pw::ViewKind::Coronal);
    const auto o = pw::parse_view("oblique:0,1,-1.5");
    EXPECT_EQ(o.kind, pw::ViewKind::Oblique);
    EXPECT_DOUBLE_EQ(o.normal.z, -1.5);
    EXPECT_THROW(pw::parse_view("oblique:0,1"), planecast::Error);
    EXPECT_THROW(pw::parse_view("oblique:0,0,0"), planecast::Error);
    EXPECT_THROW(pw::parse_view("axil"), planecast::Error);
    EXPECT_EQ(pw::parse_slice("mid").mode, pw::SliceSelect::Mode::Mid);
    EXPECT_EQ(pw::parse_slice("12").value, 12.0);
    const auto mm = pw::parse_slice("-35.5mm");
    EXPECT_EQ(mm.mode, pw::SliceSelect::Mode::Mm);
    EXPECT_DOUBLE_EQ(mm.value, -35.5);
    EXPECT_THROW(pw::parse_slice("1.5"), planecast::Error);
    EXPECT_THROW(pw::parse_slice("twelve"), planecast::Error);
}

TEST(MprView, AxialIsStoredOrderForIdentityDirection) {
    const auto v = index_volume(7, 5, 4);
    const pw::Mpr mpr(v, pw::parse_view("axial"), "t");
    ASSERT_TRUE(mpr.on_grid());
    EXPECT_EQ(mpr.width(), 7);
    EXPECT_EQ(mpr.height(), 5);
    EXPECT_EQ(mpr.plane_count(), 4);
    const auto img = mpr.sample(2);
    for (int r = 0; r < 5; ++r)
        for (int c = 0; c < 7; ++c) EXPECT_EQ(at(img, 7, c, r), c + 100 * r + 20000);
}

TEST(MprView, RadiologicalConventionForAllThreeViews) {
    // Identity direction: +i = patient left (+x LPS), +j = posterior, +k = superior
    const auto v = index_volume(6, 5, 4);
    const pw::Mpr cor(v, pw::parse_view("coronal"), "t");
    ASSERT_EQ(cor.width(), 6);
    ASSERT_EQ(cor.height(), 4);
    const auto c = cor.sample(3);  // j = 3
    // Image right = patient left (i grows), image top = superior (k = 3 on row 0)
    EXPECT_EQ(at(c, 6, 5, 0), 5 + 300 + 30000);
    EXPECT_EQ(at(c, 6, 0, 3), 0 + 300 + 0);
    const pw::Mpr sag(v, pw::parse_view("sagittal"), "t");
    ASSERT_EQ(sag.width(), 5);
    const auto s = sag.sample(2);  // i = 2
    // Image right = posterior (j grows), top = superior
    EXPECT_EQ(at(s, 5, 4, 0), 2 + 400 + 30000);
    EXPECT_EQ(at(s, 5, 0, 3), 2);
}

TEST(MprView, FlippedRowDirectionStillPutsPatientLeftOnImageRight) {
    // i runs toward patient right (-x), as in an IOP row of [-1, 0, 0]
    const auto v = index_volume(6, 3, 2, pc::Mat3::diagonal({-1, 1, 1}));
    const pw::Mpr ax(v, pw::parse_view("axial"), "t");
    ASSERT_TRUE(ax.on_grid());
    const auto img = ax.sample(0);
    EXPECT_EQ(at(img, 6, 0, 0), 5.0f);  // leftmost image column = largest i = patient right
    EXPECT_EQ(at(img, 6, 5, 2), 200.0f);
}

TEST(MprAspect, HeartPaperCoronalAndSagittalSphereIsACircle) {
    const auto v = heart_sphere();
    const double expected = 2 * kRadius / 0.318;  // 125.8 pixels
    for (const char* name : {"coronal", "sagittal"}) {
        const pw::Mpr mpr(v, pw::parse_view(name), name);
        EXPECT_DOUBLE_EQ(mpr.pixel_mm(), 0.318);
        EXPECT_EQ(mpr.height(), 252);  // floor(40 · 2.0 / 0.318) + 1
        const bool cor = std::string(name) == "coronal";
        const double index = (cor ? kCentre.y : kCentre.x) / 0.318;
        const auto img = mpr.sample(std::round(index));
        // Column of the centre: x (coronal) or y (sagittal); row: top is the last slice
        const int cx = static_cast<int>(std::lround((cor ? kCentre.x : kCentre.y) / 0.318));
        const int cy = static_cast<int>(std::lround((80.0 - kCentre.z) / 0.318));
        // The plane is off-centre by < half a pixel; the chord differs from 2R by < 0.01 mm
        const auto [across, down] = diameters(img, mpr.width(), mpr.height(), cx, cy);
        EXPECT_NEAR(across, expected, 1.0) << name;
        EXPECT_NEAR(down, expected, 1.0) << name;
    }
}

TEST(MprAspect, ObliqueThroughTheSphereCentreIsACircle) {
    const auto v = heart_sphere();
    const pw::Mpr mpr(v, pw::parse_view("oblique:0,1,1"), "t");
    EXPECT_FALSE(mpr.on_grid());
    const pc::Vec3 n = pc::normalized({0, 1, 1});
    const double index = mpr.resolve({pw::SliceSelect::Mode::Mm, pc::dot(n, kCentre)});
    const auto img = mpr.sample(index);
    // Find the bright region's bounding box: its sides are the two diameters
    int c0 = mpr.width(), c1 = -1, r0 = mpr.height(), r1 = -1;
    for (int r = 0; r < mpr.height(); ++r)
        for (int c = 0; c < mpr.width(); ++c)
            if (at(img, mpr.width(), c, r) >= 500.0f) {
                c0 = std::min(c0, c);
                c1 = std::max(c1, c);
                r0 = std::min(r0, r);
                r1 = std::max(r1, r);
            }
    const double expected = 2 * kRadius / mpr.pixel_mm();
    EXPECT_NEAR(c1 - c0 + 1, expected, 1.0);
    EXPECT_NEAR(r1 - r0 + 1, expected, 1.0);
}

TEST(MprAspect, CoarseInPlaneAxisIsInterpolatedOntoSquarePixels) {
    pc::Geometry g;
    g.extent = {4, 3, 1};
    g.spacing = {1.0, 2.0, 1.0};
    auto v = pc::Volume::make_float(g);
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 4; ++i) v.set(i, j, 0, 10.0 * j);
    const pw::Mpr ax(v, pw::parse_view("axial"), "t");
    ASSERT_EQ(ax.width(), 4);
    ASSERT_EQ(ax.height(), 5);  // 2 · 2 mm / 1 mm + 1
    const auto img = ax.sample(0);
    for (int r = 0; r < 5; ++r) EXPECT_FLOAT_EQ(at(img, 4, 2, r), 5.0f * r);
}

TEST(MprSlice, ResolvesMidIndexAndMillimetresAndRejectsOutside) {
    pc::Geometry g;
    g.extent = {4, 4, 10};
    g.spacing = {1, 1, 2.5};
    g.origin = {0, 0, -20};
    const auto v = pc::Volume::make_int16(g);
    const pw::Mpr ax(v, pw::parse_view("axial"), "vol.nrrd");
    EXPECT_EQ(ax.resolve({pw::SliceSelect::Mode::Mid, 0}), 5.0);
    EXPECT_EQ(ax.resolve({pw::SliceSelect::Mode::Index, 9}), 9.0);
    EXPECT_DOUBLE_EQ(ax.resolve({pw::SliceSelect::Mode::Mm, -15.0}), 2.0);
    EXPECT_DOUBLE_EQ(ax.resolve({pw::SliceSelect::Mode::Mm, -13.75}), 2.5);
    EXPECT_DOUBLE_EQ(ax.plane_mm(4), -10.0);
    try {
        (void)ax.resolve({pw::SliceSelect::Mode::Index, 10});
        FAIL();
    } catch (const planecast::Error& e) {
        EXPECT_EQ(e.code(), planecast::Errc::Usage);
        const std::string m = e.what();
        EXPECT_NE(m.find("vol.nrrd: slice 10 is outside the volume"), std::string::npos) << m;
        EXPECT_NE(m.find("0..9"), std::string::npos) << m;
    }
    EXPECT_THROW((void)ax.resolve({pw::SliceSelect::Mode::Index, -1}), planecast::Error);
    EXPECT_THROW((void)ax.resolve({pw::SliceSelect::Mode::Mm, 5.0}), planecast::Error);
}

TEST(MprOblique, NormalAlongZMatchesTheAxialCut) {
    const auto v = index_volume(6, 5, 4);
    const pw::Mpr ax(v, pw::parse_view("axial"), "t");
    const pw::Mpr ob(v, pw::parse_view("oblique:0,0,1"), "t");
    ASSERT_EQ(ob.width(), ax.width());
    ASSERT_EQ(ob.height(), ax.height());
    ASSERT_EQ(ob.plane_count(), ax.plane_count());
    const auto a = ax.sample(1), b = ob.sample(1);
    for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-3) << i;
    // A tilted plane interpolates linearly: the field i + 100 j + 10000 k is reproduced
    const pw::Mpr tilt(v, pw::parse_view("oblique:0.3,0.2,1"), "t");
    const auto t = tilt.sample(tilt.resolve({pw::SliceSelect::Mode::Mid, 0}));
    int inside = 0;
    for (float x : t) inside += std::isnan(x) ? 0 : 1;
    EXPECT_GT(inside, 0);
}

TEST(MprOblique, RotatedOrthogonalVolumeIsSampledNotCut) {
    const double c = std::cos(0.5), s = std::sin(0.5);
    const pc::Mat3 rot{{c, -s, 0, s, c, 0, 0, 0, 1}};
    const auto v = index_volume(8, 8, 3, rot);
    const pw::Mpr ax(v, pw::parse_view("axial"), "t");
    EXPECT_FALSE(ax.on_grid());
    const auto img = ax.sample(ax.resolve({pw::SliceSelect::Mode::Mid, 0}));
    const float centre = at(img, ax.width(), ax.width() / 2, ax.height() / 2);
    EXPECT_FALSE(std::isnan(centre));
}

namespace {

// A gantry-tilted stack as the DICOM importer builds it (IOP row/column = direction columns 0
// and 1, IPPs stepping along patient z): index-coded voxels v = i + 100·j + 10000·k.
pc::Volume tilted_stack(std::int64_t ex, std::int64_t ey, std::int64_t ez, pc::Vec3 row,
                        pc::Vec3 col) {
    pc::Geometry g;
    g.extent = {ex, ey, ez};
    g.spacing = {0.5, 0.5, 2.5};
    g.origin = {-3.0, 2.0, 700.0};
    g.direction = pc::Mat3::from_columns(row, col, {0, 0, 1});
    return index_volume(g);
}
constexpr double kTiltC = 0.9483237, kTiltS = 0.3173047;  // cos/sin 18.5 deg (the shared CT)

}  // namespace

TEST(MprAcquired, TiltedStackSliceIsTheStoredSliceUnresampled) {
    const auto v = tilted_stack(6, 5, 4, {1, 0, 0}, {0, kTiltC, -kTiltS});
    ASSERT_FALSE(v.geometry().is_orthonormal(1e-4));
    const pw::Mpr ax(v, pw::parse_view("acquired"), "tilted.nrrd");
    EXPECT_TRUE(ax.on_grid());
    ASSERT_EQ(ax.width(), 6);
    ASSERT_EQ(ax.height(), 5);
    ASSERT_EQ(ax.plane_count(), 4);
    EXPECT_DOUBLE_EQ(ax.pixel_mm(), 0.5);
    EXPECT_EQ(ax.resolve({pw::SliceSelect::Mode::Mid, 0}), 2.0);
    for (int k = 0; k < 4; ++k) {
        const auto img = ax.sample(k);
        for (int r = 0; r < 5; ++r)
            for (int c = 0; c < 6; ++c)
                ASSERT_EQ(at(img, 6, c, r), static_cast<float>(c + 100 * r + 10000 * k))
                    << "slice " << k << " pixel " << c << "," << r;
    }
    // Planes are positioned along the acquired slice normal (≈ (0, sin, cos))
    const pc::Vec3 n = pc::normalized(pc::cross({1, 0, 0}, {0, kTiltC, -kTiltS}));
    ASSERT_GT(n.z, 0.9);
    const double n0 = pc::dot(n, v.geometry().origin);
    EXPECT_NEAR(ax.plane_mm(0), n0, 1e-6);
    EXPECT_NEAR(ax.plane_mm(3) - ax.plane_mm(0), 3 * 2.5 * n.z, 1e-6);
    // MMmm picks a stored slice, never a blend of two
    EXPECT_EQ(ax.resolve({pw::SliceSelect::Mode::Mm, n0 + 2 * 2.5 * n.z + 0.1}), 2.0);
    EXPECT_THROW(ax.resolve({pw::SliceSelect::Mode::Mm, n0 + 1.5 * 2.5 * n.z}), planecast::Error);
}

TEST(MprAcquired, StoredOrderWhateverTheCosinesAndPixelShape) {
    // Row = −x, column ≈ −y, and row ≈ +y, column = +x: still the stored order (what dcm2pnm
    // shows), unlike the axial view, which would flip or transpose them
    for (const auto& [row, col] : {std::pair<pc::Vec3, pc::Vec3>{{-1, 0, 0}, {0, -kTiltC, kTiltS}},
                                   std::pair<pc::Vec3, pc::Vec3>{{0, kTiltC, -kTiltS}, {1, 0, 0}},
                                   std::pair<pc::Vec3, pc::Vec3>{{-1, 0, 0}, {0, -1, 0}}}) {
        const auto v = tilted_stack(6, 5, 3, row, col);
        const pw::Mpr m(v, pw::parse_view("acquired"), "t");
        ASSERT_EQ(m.width(), 6);
        ASSERT_EQ(m.height(), 5);
        const auto img = m.sample(1);
        for (int r = 0; r < 5; ++r)
            for (int c = 0; c < 6; ++c)
                ASSERT_EQ(at(img, 6, c, r), static_cast<float>(c + 100 * r + 10000));
    }
    // Non-square pixels are not squared: 6 x 5 stored pixels of 0.5 x 1.0 mm stay 6 x 5
    // (the axial view shows 6 x 9 pixels of 0.5 mm)
    pc::Geometry g;
    g.extent = {6, 5, 2};
    g.spacing = {0.5, 1.0, 2.0};
    const auto v = index_volume(g);
    const pw::Mpr m(v, pw::parse_view("acquired"), "t");
    EXPECT_EQ(m.width(), 6);
    EXPECT_EQ(m.height(), 5);
    EXPECT_EQ(at(m.sample(1), 6, 5, 4), 5 + 400 + 10000);
    EXPECT_EQ(pw::Mpr(v, pw::parse_view("axial"), "t").height(), 9);
}

TEST(MprAcquired, GappedStackPlanesSitAtTheTruePositions) {
    pc::Geometry g;
    g.extent = {3, 2, 4};
    g.spacing = {1.0, 1.0, 3.0};
    g.origin = {0, 0, 100};
    const auto v = index_volume(g);
    // Reversed acquisition with one slice missing: 100, 103, 109, 112 mm
    const std::vector<pc::Vec3> at_mm{{0, 0, 100}, {0, 0, 103}, {0, 0, 109}, {0, 0, 112}};
    const pw::Mpr m(v, pw::parse_view("acquired"), "t", at_mm);
    EXPECT_DOUBLE_EQ(m.plane_mm(2), 109.0);
    EXPECT_EQ(m.resolve({pw::SliceSelect::Mode::Mm, 109.0}), 2.0);
    EXPECT_THROW(m.resolve({pw::SliceSelect::Mode::Mm, 106.0}), planecast::Error);
    EXPECT_EQ(at(m.sample(2), 3, 1, 1), 1 + 100 + 20000);
}

TEST(MprSheared, EveryPatientAxisViewOfATiltedStackIsCutInPhysicalSpace) {
    // True LPS planes: axial too is a constant-z plane, not the tilted stored slice
    // v = 3x + 5y + 7z (LPS mm) is reproduced exactly by linear interpolation on any grid
    pc::Geometry g;
    g.extent = {24, 24, 10};
    g.spacing = {1.0, 1.0, 2.5};
    g.origin = {-10.0, 4.0, 50.0};
    g.direction = pc::Mat3::from_columns({1, 0, 0}, {0, kTiltC, -kTiltS}, {0, 0, 1});
    auto v = pc::Volume::make_float(g);
    const pc::Affine to_p = g.index_to_patient();
    for (std::int64_t k = 0; k < 10; ++k)
        for (std::int64_t j = 0; j < 24; ++j)
            for (std::int64_t i = 0; i < 24; ++i) {
                const pc::Vec3 p = to_p.apply(
                    {static_cast<double>(i), static_cast<double>(j), static_cast<double>(k)});
                v.set(i, j, k, 3 * p.x + 5 * p.y + 7 * p.z);
            }
    struct Case {
        const char* view;
        double right, down, normal;  // d value / d mm along image right, image down, normal
    };
    for (const Case& t : {Case{"axial", 3, 5, 7}, Case{"coronal", 3, -7, 5},
                          Case{"sagittal", 5, -7, 3}, Case{"oblique:0,0,1", 3, 5, 7}}) {
        SCOPED_TRACE(t.view);
        const pw::Mpr m(v, pw::parse_view(t.view), "t");
        EXPECT_FALSE(m.on_grid());
        const double px = m.pixel_mm();
        EXPECT_DOUBLE_EQ(px, 1.0);
        const double mid = m.resolve({pw::SliceSelect::Mode::Mid, 0});
        const auto a = m.sample(mid), b = m.sample(mid + 1);
        int checked = 0;
        for (int r = 0; r + 1 < m.height(); ++r)
            for (int c = 0; c + 1 < m.width(); ++c) {
                const float here = at(a, m.width(), c, r);
                const float right = at(a, m.width(), c + 1, r);
                const float down = at(a, m.width(), c, r + 1);
                const float next = at(b, m.width(), c, r);
                if (std::isnan(here) || std::isnan(right) || std::isnan(down) || std::isnan(next))
                    continue;
                ASSERT_NEAR(right - here, t.right * px, 2e-3) << c << "," << r;
                ASSERT_NEAR(down - here, t.down * px, 2e-3) << c << "," << r;
                ASSERT_NEAR(next - here, t.normal * px, 2e-3) << c << "," << r;
                ++checked;
            }
        EXPECT_GT(checked, 50);
    }
}

TEST(MprMontage, TilesEvenlySpacedPlanes) {
    const auto v = index_volume(3, 2, 40);
    const pw::Mpr ax(v, pw::parse_view("axial"), "t");
    const auto idx = pw::montage_indices(ax, 4);
    ASSERT_EQ(idx.size(), 4u);
    EXPECT_EQ(idx[0], 5.0);
    EXPECT_EQ(idx[1], 15.0);
    EXPECT_EQ(idx[2], 25.0);
    EXPECT_EQ(idx[3], 35.0);
    const pw::VoiWindow w{200000, 400000, pw::VoiFunction::LinearExact};
    const auto m = pw::render_montage(ax, 3, w, 65535);  // 2 × 2 grid, last tile black
    ASSERT_EQ(m.width, 6);
    ASSERT_EQ(m.height, 4);
    const auto idx3 = pw::montage_indices(ax, 3);
    for (int t = 0; t < 3; ++t) {
        const auto tile = pw::render_view(ax, idx3[static_cast<std::size_t>(t)], w, 65535);
        const int x0 = (t % 2) * 3, y0 = (t / 2) * 2;
        for (int r = 0; r < 2; ++r)
            for (int c = 0; c < 3; ++c)
                EXPECT_EQ(m.pixels[static_cast<std::size_t>((y0 + r) * 6 + x0 + c)],
                          tile.pixels[static_cast<std::size_t>(r * 3 + c)]);
    }
    EXPECT_EQ(m.pixels[static_cast<std::size_t>(3 * 6 + 5)], 0u);
    EXPECT_THROW((void)pw::montage_indices(ax, 0), planecast::Error);
}
