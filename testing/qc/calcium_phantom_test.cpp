// SPDX-License-Identifier: Apache-2.0 — testing/qc/calcium_phantom_test.cpp: coronary calcium
// scoring on the non-contrast anatomical chest phantom (chest-ct) written as a DICOM study and
// read back: per calcified plaque, Agatston, volume and mass against the declared truth, the
// truth's continuous >= 130 HU volume and an independent scoring of the truth sampled at the
// same voxel centres; a whole-chest 3 mm study where ribs, sternum and spine are excluded.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include <planecast/dicom/series.hpp>
#include <planecast/dicom/write.hpp>
#include <planecast/imageio/image.hpp>
#include <planecast/phantom/phantom.hpp>
#include <planecast/phantom/scene.hpp>
#include <planecast/qc/body_mask.hpp>
#include <planecast/qc/calcium.hpp>

namespace {

namespace fs = std::filesystem;
using namespace planecast;
using phantom::Anatomy;

// Writes chest-ct on `g` as a DICOM study under the build tree and imports it back
core::Volume acquire(const std::string& name, const core::Geometry& g, double thickness_mm,
                     int pv_points, Anatomy anatomy = Anatomy::ChestCt) {
    phantom::Scene scene;
    scene.name = name;
    scene.anatomy = anatomy;
    scene.geometry = g;
    scene.identity.series_description = "Calcium score " + name;
    scene.identity.study_description = "Cardiac calcium phantom";
    scene.acquisition.slice_thickness_mm = thickness_mm;
    scene.acquisition.partial_volume_points = pv_points;
    scene.canonical_json = "{\"calcium-phantom\":\"" + name + "\"}";
    const fs::path dir = fs::path(PLANECAST_BINARY_DIR) / "testing-qc" / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    dicom::write_study(scene, dir, 0);
    dicom::ScanReport report;
    const auto all = dicom::scan(dir, report);
    return dicom::import_series(dicom::select_series(all, report, dir.string(), "")).volume;
}

core::Geometry axial(core::Vec3 first, std::int64_t nx, std::int64_t ny, std::int64_t nz, double px,
                     double dz) {
    core::Geometry g;
    g.extent = {nx, ny, nz};
    g.spacing = {px, px, dz};
    g.origin = first;
    g.direction = core::Mat3::from_columns({1, 0, 0}, {0, 1, 0}, {0, 0, 1});
    return g;
}

struct Scores {
    double agatston = 0.0, volume = 0.0, mass = 0.0;
};

// Independent of libs/qc: per slice, every voxel >= 130 HU is the slice's lesion (one plaque per
// field of view), kept when its area is >= 1 mm², weighted by the slice's peak
Scores independent(const core::Volume& v) {
    const auto& g = v.geometry();
    const double px = g.spacing.x * g.spacing.y, vox = px * g.spacing.z;
    Scores s;
    for (std::int64_t k = 0; k < g.extent[2]; ++k) {
        std::int64_t n = 0;
        double peak = 0.0, sum = 0.0;
        for (std::int64_t j = 0; j < g.extent[1]; ++j)
            for (std::int64_t i = 0; i < g.extent[0]; ++i) {
                const double hu = v.at(i, j, k);
                if (hu < 130.0) continue;
                ++n, sum += hu, peak = std::max(peak, hu);
            }
        if (n * px < 1.0) continue;
        const int w = peak >= 400 ? 4 : peak >= 300 ? 3 : peak >= 200 ? 2 : 1;
        s.agatston += n * px * w * g.spacing.z / 3.0;
        s.volume += n * vox;
        s.mass += 0.8 * sum * vox / 1000.0;
    }
    return s;
}

// The truth's volume >= 130 HU around a plaque, on a 0.1 mm grid (no sampling grid involved)
double continuous_volume(const phantom::Plaque& p) {
    const double h = 0.1, reach = p.radius_mm + 1.5;
    double v = 0.0;
    for (double z = -reach; z <= reach; z += h)
        for (double y = -reach; y <= reach; y += h)
            for (double x = -reach; x <= reach; x += h)
                if (phantom::hu_at(Anatomy::ChestCt, p.centre + core::Vec3{x, y, z}) >= 130.0)
                    v += h * h * h;
    return v;
}

TEST(CalciumPhantom, EachCalcifiedPlaqueAgainstTheTruth) {
    int n = 0;
    for (const auto& p : phantom::plaques(Anatomy::ChestCt)) {
        if (!p.calcified) continue;
        const double px = 0.3, dz = 0.5, half = p.radius_mm + 4.0;
        const auto nx = static_cast<std::int64_t>(std::ceil(2 * half / px));
        const auto nz = static_cast<std::int64_t>(std::ceil(2 * half / dz));
        const core::Vec3 first =
            p.centre - core::Vec3{0.5 * px * (nx - 1), 0.5 * px * (nx - 1), 0.5 * dz * (nz - 1)};
        const core::Volume acq =
            acquire("plaque-" + std::to_string(n++), axial(first, nx, nx, nz, px, dz), 0.0, 0);
        const qc::CalciumScore s = qc::score_calcium(acq);
        const Scores ind = independent(phantom::sample(Anatomy::ChestCt, acq.geometry()));
        const double cont = continuous_volume(p);
        const double truth_ag = qc::agatston_weight(p.hu) * p.volume_mm3 / 3.0;
        std::printf(
            "%-9s r %.1f mm %4.0f HU | volume %.2f mm3 (declared %.2f, >=130 HU %.2f, "
            "independent %.2f) | mass %.3f mg (declared %.3f, independent %.3f) | Agatston "
            "%.2f (declared-volume %.2f, independent %.2f) | lesions %zu\n",
            p.vessel.c_str(), p.radius_mm, p.hu, s.volume_mm3, p.volume_mm3, cont, ind.volume,
            s.mass_mg, p.calcium_mass_mg, ind.mass, s.agatston, truth_ag, ind.agatston,
            s.lesions.size());
        ASSERT_EQ(s.lesions.size(), 1u) << p.vessel;
        EXPECT_TRUE(s.lesions[0].excluded.empty());
        // The acquired study against the truth sampled at its voxel centres (int16 rounding)
        EXPECT_NEAR(s.volume_mm3, ind.volume, 0.01 * ind.volume) << p.vessel;
        EXPECT_NEAR(s.mass_mg, ind.mass, 0.01 * ind.mass) << p.vessel;
        EXPECT_NEAR(s.agatston, ind.agatston, 0.01 * ind.agatston) << p.vessel;
        // Volume: the truth's >= 130 HU region (the smooth edge counts), within 12 %: lower, as
        // the 1 mm² rule drops the polar caps' slices; mass: the declared calcium mass (the
        // edge's HU integrates to it) within 5 %; Agatston: weight 4 (every plaque >= 400 HU)
        // times that volume / 3 mm within 12 %, lower where an end slice's peak is < 400 HU
        EXPECT_NEAR(s.volume_mm3, cont, 0.12 * cont) << p.vessel;
        EXPECT_NEAR(s.mass_mg, p.calcium_mass_mg, 0.05 * p.calcium_mass_mg) << p.vessel;
        EXPECT_NEAR(s.agatston, truth_ag * cont / p.volume_mm3,
                    0.12 * truth_ag * cont / p.volume_mm3)
            << p.vessel;
        // Against the declared (edge-weighted) volume the score is 1.3-2 times larger: the edge
        // band of +-0.75 mm is above 130 HU over most of its width and counts as whole voxels
        EXPECT_GT(s.volume_mm3, 1.3 * p.volume_mm3) << p.vessel;
        EXPECT_LT(s.volume_mm3, 2.0 * p.volume_mm3) << p.vessel;
    }
    EXPECT_EQ(n, 4);
}

// A whole-chest non-contrast scan as scored clinically (3 mm slices with their partial volume):
// the plaques are the counted lesions, and ribs, sternum and spine (>= 130 HU) are excluded by
// the heart region and the bone-size rule
TEST(CalciumPhantom, WholeChestScoresThePlaquesAndExcludesBone) {
    double z0 = 1e9, z1 = -1e9, declared_mass = 0.0;
    for (const auto& p : phantom::plaques(Anatomy::ChestCt))
        z0 = std::min(z0, p.centre.z), z1 = std::max(z1, p.centre.z),
        declared_mass += p.calcium_mass_mg;
    const double px = 0.75, dz = 3.0;
    const auto nz = static_cast<std::int64_t>(std::ceil((z1 - z0 + 12.0) / dz));
    const core::Volume acq =
        acquire("whole-chest", axial({-170.0, -120.0, z0 - 6.0}, 454, 347, nz, px, dz), dz, 3);
    const qc::BodyMask mask = qc::body_mask(acq);
    qc::CalciumOptions o;
    o.heart_box = qc::heart_region(acq, mask);
    const qc::CalciumScore s = qc::score_calcium(acq, o);
    const auto& g = acq.geometry();
    int counted = 0, excluded = 0;
    for (const auto& l : s.lesions) {
        const core::Vec3 c =
            g.origin + core::Vec3{l.centroid_index[0] * px, l.centroid_index[1] * px,
                                  l.centroid_index[2] * dz};
        double nearest = 1e9;
        for (const auto& p : phantom::plaques(Anatomy::ChestCt))
            if (p.calcified) nearest = std::min(nearest, core::norm(c - p.centre));
        std::printf(
            "lesion at (%.1f, %.1f, %.1f) mm: Agatston %.2f, %.2f mm3, %.3f mg, %d "
            "slices, nearest plaque %.1f mm%s%s\n",
            c.x, c.y, c.z, l.agatston, l.volume_mm3, l.mass_mg, l.slices, nearest,
            l.excluded.empty() ? "" : " | excluded: ", l.excluded.c_str());
        if (l.excluded.empty()) {
            ++counted;
            EXPECT_LT(nearest, 3.0) << "a counted lesion that is no plaque";
        } else {
            ++excluded;
            EXPECT_GT(nearest, 10.0) << "a plaque excluded: " << l.excluded;
        }
    }
    std::printf(
        "total: Agatston %.2f, volume %.2f mm3, mass %.3f mg (declared %.3f mg); "
        "%d counted, %d excluded\n",
        s.agatston, s.volume_mm3, s.mass_mg, declared_mass, counted, excluded);
    EXPECT_EQ(counted, 4);   // the four calcified plaques, the soft ones below 130 HU
    EXPECT_GE(excluded, 3);  // ribs, sternum, spine
    EXPECT_NEAR(s.mass_mg, declared_mass, 0.10 * declared_mass);
    const auto outside = std::count_if(s.lesions.begin(), s.lesions.end(), [](const auto& l) {
        return l.excluded == "outside the heart region";
    });
    EXPECT_GE(outside, 1);             // a small vertebral-arch piece: the heart region's rule
    EXPECT_GE(excluded - outside, 3);  // ribs, sternum, spine: the bone-size rule
    // The scored lesions drawn (the report's calcium figure), for a look
    const qc::CalciumImage im = qc::draw_calcium(acq, s, o);
    imageio::Image png = imageio::Image::make(im.width, im.height, 3, imageio::PixelType::U8);
    png.u8 = im.rgb;
    imageio::write_image(fs::path(PLANECAST_BINARY_DIR) / "testing-qc" / "whole-chest.png", png);
    // Without the rules the bone is scored: the exclusion is what keeps the score coronary
    qc::CalciumOptions none;
    none.max_lesion_mm3 = 1e12;
    EXPECT_GT(qc::score_calcium(acq, none).agatston, 10.0 * s.agatston);
}

// The contrast level decides: the same chest, non-contrast (chest-ct) scored, with contrast
// (chest-cta: chambers 300-450 HU, myocardium 100 HU) not, on the heart region of its body mask
// and with headers that name a calcium scan and no ContrastBolusAgent: the whole chest, and the
// 163 mm field of view of data-synthetic/scenes/heart-small.json (the body cut by it)
TEST(CalciumPhantom, ContrastEnhancedChestIsNotScored) {
    const double sp = 1.2734375;
    for (const Anatomy a : {Anatomy::ChestCt, Anatomy::ChestCta})
        for (const core::Geometry& g :
             {axial({-170.0, -120.0, -60.0}, 227, 174, 40, 1.5, 4.0),
              axial({-63.5 * sp, -63.5 * sp, -38.0}, 128, 128, 20, sp, 4.0)}) {
            const core::Volume acq = acquire(
                std::string("decide-") + phantom::to_string(a) + "-" + std::to_string(g.extent[0]),
                g, 4.0, 0, a);
            const auto box = qc::heart_region(acq, qc::body_mask(acq));
            const qc::CalciumInputs in{"CT", "HEART", "Calcium score",
                                       "",   4.0,     qc::blood_pool_hu(acq, box)};
            const qc::CalciumDecision d = qc::decide_calcium(in);
            std::printf("%s: %s\n", phantom::to_string(a), d.reason.c_str());
            EXPECT_EQ(d.score, a == Anatomy::ChestCt) << d.reason;
        }
}

}  // namespace
