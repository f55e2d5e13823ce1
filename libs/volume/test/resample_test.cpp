// SPDX-License-Identifier: Apache-2.0 — libs/volume/test/resample_test.cpp: resampling tilted,
// irregular and oblique stacks onto orthogonal grids, against analytic fields and the phantom.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>

#include "resample_scenes.hpp"
#include "stack_fixture.hpp"
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <planecast/core/error.hpp>
#include <planecast/phantom/phantom.hpp>
#include <planecast/volume/resample.hpp>

using planecast::Errc;
using planecast::Error;
using planecast::core::Geometry;
using planecast::core::Vec3;
using planecast::core::Volume;
using namespace planecast::volume;
using planecast::volume::testing::Acquisition;
using planecast::volume::testing::make_stack;
using planecast::volume::testing::regular_heights;

namespace {

using namespace planecast::volume::testing;

class ResampleScenes : public ::testing::TestWithParam<Scene> {};

}  // namespace

TEST_P(ResampleScenes, ReproducesALinearFieldExactly) {
    Acquisition a = GetParam().acq;
    a.int16 = false;
    a.columns = 40, a.rows = 48;
    const Stack in = make_stack(a, linear_field);
    const ResampleResult r = resample(in, GetParam().options);
    expect_grid_covers_slices(in, r.volume.geometry());
    const Errors e = compare(in, r, linear_field, 0.0);
    EXPECT_GT(e.count, 1000);
    EXPECT_LT(e.max, 2e-3) << "rms " << e.rms;  // float32 voxels of a field up to ~±300
}

INSTANTIATE_TEST_SUITE_P(Scenes, ResampleScenes, ::testing::ValuesIn(scenes()),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(Resample, RegularAxialStackAtOwnSpacingIsBitIdentical) {
    Acquisition a;
    a.heights_mm = regular_heights(-10.0, 2.0, 8);
    Stack in = make_stack(a, head);
    in.slice_offsets_mm.clear();
    const ResampleResult r = resample(in.volume, ResampleOptions{});
    EXPECT_EQ(r.transform.engine, "copy");
    ASSERT_EQ(r.volume.type(), planecast::core::VoxelType::Int16);
    EXPECT_EQ(r.volume.geometry().extent, in.volume.geometry().extent);
    EXPECT_EQ(r.volume.geometry().origin, in.volume.geometry().origin);
    EXPECT_TRUE(
        std::equal(in.volume.int16().begin(), in.volume.int16().end(), r.volume.int16().begin()));
    // The same stack with explicit regular offsets, through the move overload
    Stack copy = make_stack(a, head);
    const ResampleResult moved = resample(std::move(copy), ResampleOptions{});
    EXPECT_TRUE(std::equal(in.volume.int16().begin(), in.volume.int16().end(),
                           moved.volume.int16().begin()));
}

TEST(Resample, ExactPathReturnsAcquiredSlicesWhereTheGridMeetsThem) {
    // A missing slice makes the stack irregular, so the general path runs; output slices that
    // coincide with acquired ones must carry their voxels unchanged.
    Acquisition a;
    a.heights_mm = {0.0, 2.0, 4.0, 8.0, 10.0};
    a.columns = 30, a.rows = 20;
    a.int16 = false;
    const Stack in = make_stack(a, head);
    const ResampleResult r = resample(in, ResampleOptions{});
    EXPECT_EQ(r.transform.engine, "planecast-linear");
    ASSERT_EQ(r.volume.geometry().extent, (std::array<std::int64_t, 3>{30, 20, 6}));
    const std::int64_t plane = 30 * 20;
    for (auto [k_in, k_out] : {std::pair{0, 0}, {1, 1}, {2, 2}, {3, 4}, {4, 5}}) {
        const auto src = in.volume.float32().subspan(std::size_t(k_in * plane), std::size_t(plane));
        const auto dst = r.volume.float32().subspan(std::size_t(k_out * plane), std::size_t(plane));
        EXPECT_TRUE(std::equal(src.begin(), src.end(), dst.begin())) << "slice " << k_in;
    }
}

TEST(Resample, NamesAGapOfAMissingSliceOrWider) {
    Acquisition a;
    a.columns = 20, a.rows = 20;
    a.heights_mm = regular_heights(0.0, 1.0, 12);
    a.heights_mm.erase(a.heights_mm.begin() + 5, a.heights_mm.begin() + 7);  // 3 mm gap after k=4
    const ResampleResult r = resample(make_stack(a, head), ResampleOptions{});
    ASSERT_EQ(r.transform.gaps.size(), 1u);
    EXPECT_EQ(r.transform.gaps[0].after_slice, 4);
    EXPECT_NEAR(r.transform.gaps[0].gap_mm, 3.0, 1e-9);
    const auto w = std::find_if(r.warnings.begin(), r.warnings.end(), [](const std::string& s) {
        return s.find("gap of 3.000 mm between slices 4 and 5") != std::string::npos;
    });
    EXPECT_NE(w, r.warnings.end());
    // A 1.4× step is irregular but not a named gap
    a.heights_mm = regular_heights(0.0, 1.0, 12);
    a.heights_mm[6] += 0.4;
    for (std::size_t k = 7; k < a.heights_mm.size(); ++k) a.heights_mm[k] += 0.4;
    const ResampleResult r2 = resample(make_stack(a, head), ResampleOptions{});
    EXPECT_TRUE(r2.transform.irregular);
    EXPECT_TRUE(r2.transform.gaps.empty());
}

TEST(Resample, PaddingNeverBleedsIntoTissue) {
    // Half the field is padding (-3024, as scanners write outside the reconstruction circle),
    // the other half 40 HU tissue; the output holds only 40 or the pad value, nothing between.
    Acquisition a;
    a.columns = 24, a.rows = 24;
    a.tilt_deg = 15.0;
    a.heights_mm = regular_heights(0.0, 2.0, 8);
    const Stack in = make_stack(a, [](Vec3 p) { return p.x < 0.3 ? -3024.0 : 40.0; });
    ResampleOptions o;
    o.padding_value = -3024.0;
    o.spacing = *parse_spacing("0.7,0.7,0.7");
    const ResampleResult r = resample(in, o);
    std::int64_t tissue = 0;
    for (std::int16_t v : r.volume.int16()) {
        ASSERT_TRUE(v == 40 || v == -1024) << v;
        tissue += v == 40;
    }
    EXPECT_GT(tissue, 1000);
}

TEST(Resample, OutsideTheFieldIsThePadValue) {
    Acquisition a;
    a.columns = 16, a.rows = 16;
    a.tilt_deg = 25.0;  // the de-sheared box has empty corners
    a.heights_mm = regular_heights(0.0, 2.0, 10);
    ResampleOptions o;
    o.pad_hu = -2000.0;
    const ResampleResult r = resample(make_stack(a, [](Vec3) { return 100.0; }), o);
    std::int64_t pad = 0, inside = 0;
    for (std::int16_t v : r.volume.int16()) {
        ASSERT_TRUE(v == 100 || v == -2000) << v;
        (v == 100 ? inside : pad)++;
    }
    EXPECT_GT(pad, 100);
    EXPECT_GT(inside, pad);
}

TEST(Resample, IsDeterministicAcrossThreadCounts) {
    Acquisition a;
    a.tilt_deg = -15.0;
    a.columns = 40, a.rows = 40;
    a.heights_mm = regular_heights(0.0, 2.5, 10);
    const Stack in = make_stack(a, head);
    ResampleOptions o;
    o.spacing.mode = Spacing::Mode::Iso;
    o.threads = 1;
    const ResampleResult one = resample(in, o);
    o.threads = 3;
    const ResampleResult three = resample(in, o);
    EXPECT_TRUE(std::equal(one.volume.int16().begin(), one.volume.int16().end(),
                           three.volume.int16().begin()));
}

TEST(Resample, BSplineAndSincRunThroughItkAsFloat) {
    Acquisition a;
    a.tilt_deg = 15.0;
    a.columns = 40, a.rows = 40;
    a.heights_mm = regular_heights(0.0, 2.0, 10);
    const Stack in = make_stack(a, linear_field);
    for (Interpolator i : {Interpolator::BSpline, Interpolator::Sinc}) {
        ResampleOptions o;
        o.interpolator = i;
        const ResampleResult r = resample(in, o);
        SCOPED_TRACE(to_string(i));
        EXPECT_EQ(r.volume.type(), planecast::core::VoxelType::Float32);
        EXPECT_TRUE(r.transform.float_output);
        EXPECT_EQ(r.transform.engine,
                  i == Interpolator::BSpline ? "itk-bspline3" : "itk-windowed-sinc");
        // ITK interpolates along the sheared index axes; a linear field is still linear there.
        // Rounded int16 input limits the agreement; sinc's window and edges do not matter inside.
        const Errors e = compare(in, r, linear_field, 0.0);
        EXPECT_GT(e.count, 100);
        EXPECT_LT(e.rms, i == Interpolator::BSpline ? 1.0 : 3.0);
    }
    // Irregular input is regularised first and says so
    Acquisition irr = a;
    irr.heights_mm[5] += 0.7;
    ResampleOptions o;
    o.interpolator = Interpolator::BSpline;
    const ResampleResult r = resample(make_stack(irr, linear_field), o);
    EXPECT_TRUE(r.transform.regularised_before_itk);
}

TEST(Resample, RefusesAnOutputOverTheSizeLimitBeforeAllocating) {
    Acquisition a;
    a.columns = 16, a.rows = 16;
    a.heights_mm = regular_heights(0.0, 2.0, 4);
    const Stack in = make_stack(a, head);
    ResampleOptions o;
    o.spacing = *parse_spacing("0.005,0.005,0.005");  // 4800 x 4800 x 1200 voxels
    try {
        (void)plan_output_geometry(in, o);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), Errc::LimitExceeded);
        EXPECT_NE(std::string(e.what()).find("2^31"), std::string::npos);
    }
    EXPECT_THROW(resample(in, o), Error);
}

TEST(Resample, RefusesDuplicateSlicePositions) {
    Acquisition a;
    a.columns = 8, a.rows = 8;
    a.heights_mm = {0.0, 1.0, 1.0, 2.0};
    try {
        resample(make_stack(a, head), ResampleOptions{});
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), Errc::BadInput);
        EXPECT_NE(std::string(e.what()).find("share the position"), std::string::npos);
    }
}

TEST(ResampleOptionsParsing, AcceptsOnlyValidValues) {
    EXPECT_EQ(parse_interpolator("bspline"), Interpolator::BSpline);
    EXPECT_FALSE(parse_interpolator("cubic"));
    EXPECT_EQ(parse_orientation("ras"), Orientation::Ras);
    EXPECT_FALSE(parse_orientation("RAS "));
    EXPECT_EQ(parse_spacing("iso")->mode, Spacing::Mode::Iso);
    const auto s = parse_spacing("0.5,0.6,1.25");
    ASSERT_TRUE(s);
    EXPECT_EQ(s->mm, (Vec3{0.5, 0.6, 1.25}));
    for (const char* bad :
         {"0,1,1", "-1,1,1", "1,1", "1,1,1,1", "a,b,c", "1,,1", "1,1,nan", "1,1,inf", ""})
        EXPECT_FALSE(parse_spacing(bad)) << bad;
}

TEST(Resample, SidecarJsonRecordsTheTransform) {
    Acquisition a;
    a.tilt_deg = 15.0;
    a.columns = 12, a.rows = 12;
    a.heights_mm = regular_heights(0.0, 2.0, 5);
    const ResampleResult r = resample(make_stack(a, head), ResampleOptions{});
    const auto j = nlohmann::json::parse(to_json(r));
    EXPECT_EQ(j["engine"], "planecast-linear");
    EXPECT_NEAR(j["tilt_deg"].get<double>(), 15.0, 1e-9);
    EXPECT_EQ(j["slice_positions_mm"].size(), 5u);
    EXPECT_EQ(j["output"]["extent"][2], r.volume.geometry().extent[2]);
    EXPECT_EQ(j["output_index_to_input_index"].size(), 3u);
}

// Issue 18 point 11: one rounding rule for every orientation. A 64x64x32 grid whose direction
// has a 2.7e-5 component (a real enhanced MR) resamples to the same extent in LPS and RAS.
TEST(Issue18, P11_GridSizeDoesNotDependOnLpsOrRas) {
    Geometry g;
    g.extent = {64, 64, 32};
    g.spacing = {4.0, 4.0, 4.0};
    g.origin = {-126.0, -110.0, -60.0};
    const double e = 2.7e-5;
    g.direction = planecast::core::Mat3{{1.0, -e, 0.0, e, 1.0, 0.0, 0.0, 0.0, 1.0}};
    Volume v = Volume::make_int16(g);
    for (std::size_t n = 0; n < v.size(); ++n) v.int16()[n] = static_cast<std::int16_t>(n % 300);
    ResampleOptions lps, ras;
    lps.orientation = Orientation::Lps;
    ras.orientation = Orientation::Ras;
    const ResampleResult a = resample(v, lps), b = resample(v, ras);
    EXPECT_EQ(a.volume.geometry().extent, b.volume.geometry().extent)
        << "lps " << a.volume.geometry().extent[0] << "x" << a.volume.geometry().extent[1] << "x"
        << a.volume.geometry().extent[2] << " vs ras " << b.volume.geometry().extent[0] << "x"
        << b.volume.geometry().extent[1] << "x" << b.volume.geometry().extent[2];
    EXPECT_EQ(b.volume.geometry().extent, g.extent);
}
