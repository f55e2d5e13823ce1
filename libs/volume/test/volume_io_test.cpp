// SPDX-License-Identifier: Apache-2.0 — libs/volume/test/volume_io_test.cpp: NRRD / NIfTI / MHA
// round trips of voxels and LPS geometry, sheared directions, atomic writes and error messages.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include <planecast/core/error.hpp>
#include <planecast/testing/test_dir.hpp>
#include <planecast/volume/volume_io.hpp>

namespace fs = std::filesystem;
using planecast::Errc;
using planecast::Error;
using planecast::core::Geometry;
using planecast::core::Mat3;
using planecast::core::Vec3;
using planecast::core::Volume;

namespace {

fs::path temp_dir() { return planecast::testing::fresh_test_dir("planecast_volume_io"); }

// An oblique geometry (rotation about z by 20°, then about x by 10°), anisotropic spacing.
Geometry oblique_geometry() {
    Geometry g;
    g.extent = {7, 5, 4};
    g.spacing = {0.5, 0.75, 2.5};
    g.origin = {-12.5, 30.25, -101.0};
    const double a = 20.0 * M_PI / 180.0, b = 10.0 * M_PI / 180.0;
    const Mat3 rz{{std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1}};
    const Mat3 rx{{1, 0, 0, 0, std::cos(b), -std::sin(b), 0, std::sin(b), std::cos(b)}};
    g.direction = rx * rz;
    return g;
}

// Gantry tilt: the k axis leans 15° towards y in the y-z plane (columns not orthogonal).
Geometry sheared_geometry() {
    Geometry g = oblique_geometry();
    g.direction = Mat3::identity();
    const double t = 15.0 * M_PI / 180.0;
    g.direction(1, 2) = std::sin(t);
    g.direction(2, 2) = std::cos(t);
    return g;
}

Volume ramp_int16(const Geometry& g) {
    Volume v = Volume::make_int16(g);
    auto d = v.int16();
    for (std::size_t n = 0; n < d.size(); ++n)
        d[n] = static_cast<std::int16_t>(n * 37 % 3000 - 1024);
    return v;
}

Volume ramp_float(const Geometry& g) {
    Volume v = Volume::make_float(g);
    auto d = v.float32();
    for (std::size_t n = 0; n < d.size(); ++n) d[n] = static_cast<float>(n) * 0.37f - 500.25f;
    return v;
}

void expect_same_geometry(const Geometry& a, const Geometry& b, double tol) {
    for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(a.extent[i], b.extent[i]);
        EXPECT_NEAR(a.spacing[i], b.spacing[i], tol) << "spacing " << i;
        EXPECT_NEAR(a.origin[i], b.origin[i], tol) << "origin " << i;
    }
    for (int n = 0; n < 9; ++n) EXPECT_NEAR(a.direction.e[n], b.direction.e[n], tol) << "dir " << n;
}

bool only_file_in(const fs::path& dir, const fs::path& file) {
    int count = 0;
    for (const auto& e : fs::directory_iterator(dir)) {
        ++count;
        if (e.path() != file) return false;
    }
    return count == 1;
}

}  // namespace

class VolumeIoFormats : public ::testing::TestWithParam<const char*> {};

TEST_P(VolumeIoFormats, RoundTripsInt16VoxelsAndObliqueGeometry) {
    const fs::path dir = temp_dir();
    const fs::path file = dir / (std::string("v") + GetParam());
    const Volume in = ramp_int16(oblique_geometry());
    planecast::volume::write_volume(file, in);
    EXPECT_TRUE(only_file_in(dir, file)) << "temporary left behind";
    const Volume out = planecast::volume::read_volume(file);
    ASSERT_EQ(out.type(), planecast::core::VoxelType::Int16);
    expect_same_geometry(in.geometry(), out.geometry(), 1e-5);
    ASSERT_EQ(in.size(), out.size());
    EXPECT_TRUE(std::equal(in.int16().begin(), in.int16().end(), out.int16().begin()));
    fs::remove_all(dir);
}

TEST_P(VolumeIoFormats, RoundTripsFloatVoxels) {
    const fs::path dir = temp_dir();
    const fs::path file = dir / (std::string("f") + GetParam());
    const Volume in = ramp_float(oblique_geometry());
    planecast::volume::write_volume(file, in);
    const Volume out = planecast::volume::read_volume(file);
    ASSERT_EQ(out.type(), planecast::core::VoxelType::Float32);
    expect_same_geometry(in.geometry(), out.geometry(), 1e-5);
    EXPECT_TRUE(std::equal(in.float32().begin(), in.float32().end(), out.float32().begin()));
    fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(AllFormats, VolumeIoFormats,
                         ::testing::Values(".nrrd", ".nii", ".nii.gz", ".mha"),
                         [](const auto& param_info) {
                             std::string s = param_info.param + 1;
                             for (char& c : s)
                                 if (c == '.') c = '_';
                             return s;
                         });

TEST(VolumeIo, KeepsShearedDirectionInNrrdAndMha) {
    const fs::path dir = temp_dir();
    for (const char* ext : {".nrrd", ".mha"}) {
        const fs::path file = dir / (std::string("s") + ext);
        const Volume in = ramp_int16(sheared_geometry());
        planecast::volume::write_volume(file, in);
        const Volume out = planecast::volume::read_volume(file);
        SCOPED_TRACE(ext);
        expect_same_geometry(in.geometry(), out.geometry(), 1e-6);
    }
    fs::remove_all(dir);
}

TEST(VolumeIo, RefusesUnknownExtensionWithoutWriting) {
    const fs::path dir = temp_dir();
    try {
        planecast::volume::write_volume(dir / "v.png", ramp_int16(oblique_geometry()));
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), Errc::Unsupported);
        EXPECT_NE(std::string(e.what()).find("v.png"), std::string::npos);
    }
    EXPECT_TRUE(fs::is_empty(dir));
    fs::remove_all(dir);
}

TEST(VolumeIo, NamesMissingAndCorruptFiles) {
    const fs::path dir = temp_dir();
    try {
        planecast::volume::read_volume(dir / "absent.nrrd");
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), Errc::InputMissing);
        EXPECT_NE(std::string(e.what()).find("absent.nrrd"), std::string::npos);
    }
    const fs::path junk = dir / "junk.nrrd";
    std::ofstream(junk) << "this is not a volume\n";
    try {
        planecast::volume::read_volume(junk);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), Errc::BadInput);
        EXPECT_NE(std::string(e.what()).find("junk.nrrd"), std::string::npos);
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    }
    // A truncated file: a valid header whose data is cut short
    const fs::path good = dir / "good.nrrd";
    planecast::volume::write_volume(good, ramp_int16(oblique_geometry()));
    const fs::path cut = dir / "cut.nrrd";
    fs::copy_file(good, cut);
    fs::resize_file(cut, fs::file_size(good) - 100);
    EXPECT_THROW(planecast::volume::read_volume(cut), Error);
    fs::remove_all(dir);
}

TEST(VolumeIo, FailedWriteLeavesNoFile) {
    const fs::path dir = temp_dir();
    EXPECT_THROW(planecast::volume::write_volume(dir / "no_such_folder" / "v.nrrd",
                                                 ramp_int16(oblique_geometry())),
                 Error);
    EXPECT_TRUE(fs::is_empty(dir));
    fs::remove_all(dir);
}

TEST(VolumeIo, KeepsShearedGridInNiftiAsSformWithClosestOrthogonalQform) {
    // Issue 11 point 4: NIfTI's sform holds the sheared affine (RAS), the qform the closest
    // orthogonal frame; read_volume reads the sform back (ITK alone would read the qform)
    const fs::path dir = temp_dir();
    for (const char* ext : {".nii", ".nii.gz"}) {
        SCOPED_TRACE(ext);
        const fs::path file = dir / (std::string("s") + ext);
        const Volume in = ramp_int16(sheared_geometry());
        planecast::volume::write_volume(file, in);
        const Volume out = planecast::volume::read_volume(file);
        expect_same_geometry(in.geometry(), out.geometry(), 1e-5);
        EXPECT_FALSE(out.geometry().is_orthonormal(1e-3));
        ASSERT_EQ(out.int16().size(), in.int16().size());
        EXPECT_TRUE(std::equal(in.int16().begin(), in.int16().end(), out.int16().begin()));
        if (std::string(ext) != ".nii") continue;
        // Header bytes: qform_code 252, sform_code 254 (shorts); quatern_b/c/d 256..264;
        // srow_x/y/z 280..(float[4] each)
        std::ifstream f(file, std::ios::binary);
        char h[348];
        f.read(h, sizeof h);
        ASSERT_TRUE(f.good());
        short qcode = 0, scode = 0;
        float srow[12], quat[3];
        std::memcpy(&qcode, h + 252, 2);
        std::memcpy(&scode, h + 254, 2);
        std::memcpy(quat, h + 256, sizeof quat);
        std::memcpy(srow, h + 280, sizeof srow);
        EXPECT_EQ(qcode, 1);
        EXPECT_EQ(scode, 1);
        const auto& g = in.geometry();
        const double ras[3] = {-1, -1, 1};
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(srow[4 * r + c], ras[r] * g.direction(r, c) * g.spacing[c], 1e-5);
        // The qform is the closest orthogonal frame: its k axis bisects the sheared k axis
        // and the slice normal (7.5° from each for a 15° shear)
        float qfac = 1.0f;
        std::memcpy(&qfac, h + 76, 4);  // pixdim[0]
        const double b = quat[0], c = quat[1], d = quat[2];
        const double a = std::sqrt(std::max(0.0, 1.0 - b * b - c * c - d * d));
        const double q = qfac < 0 ? -1.0 : 1.0;
        const double k[3] = {q * 2 * (b * d + a * c), q * 2 * (c * d - a * b),
                             q * (a * a + d * d - c * c - b * b)};
        double col[3][3];
        for (int r = 0; r < 3; ++r)
            for (int cc = 0; cc < 3; ++cc) col[cc][r] = srow[4 * r + cc];
        const auto unit = [](const double* v) {
            const double l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
            return std::array<double, 3>{v[0] / l, v[1] / l, v[2] / l};
        };
        const auto k2 = unit(col[2]);
        const double nrm[3] = {col[0][1] * col[1][2] - col[0][2] * col[1][1],
                               col[0][2] * col[1][0] - col[0][0] * col[1][2],
                               col[0][0] * col[1][1] - col[0][1] * col[1][0]};
        const auto nn = unit(nrm);
        const auto deg = [&](const std::array<double, 3>& u) {
            return std::acos(std::min(1.0, std::abs(u[0] * k[0] + u[1] * k[1] + u[2] * k[2]))) *
                   180.0 / M_PI;
        };
        EXPECT_NEAR(deg(k2), 7.5, 0.05);
        EXPECT_NEAR(deg(nn), 7.5, 0.05);
    }
    fs::remove_all(dir);
}

TEST(VolumeIo, WritesNiftiSformInRas) {
    // NIfTI-1 header: srow_x/y/z are float[4] at bytes 280, 296, 312; [3] is the translation
    const fs::path dir = temp_dir();
    const fs::path file = dir / "o.nii";
    const Volume in = ramp_int16(oblique_geometry());
    planecast::volume::write_volume(file, in);
    std::ifstream f(file, std::ios::binary);
    float srow[12];
    f.seekg(280);
    f.read(reinterpret_cast<char*>(srow), sizeof srow);
    ASSERT_TRUE(f.good());
    const Vec3 o = in.geometry().origin;
    EXPECT_NEAR(srow[3], -o.x, 1e-4);
    EXPECT_NEAR(srow[7], -o.y, 1e-4);
    EXPECT_NEAR(srow[11], o.z, 1e-4);
    // Column 0 of the sform is spacing[0] · direction column 0, with x and y negated
    const Vec3 c0 = in.geometry().direction.column(0) * in.geometry().spacing[0];
    EXPECT_NEAR(srow[0], -c0.x, 1e-5);
    EXPECT_NEAR(srow[4], -c0.y, 1e-5);
    EXPECT_NEAR(srow[8], c0.z, 1e-5);
    fs::remove_all(dir);
}

// Issue 18 point 9: nifti1.h applies scl_slope/scl_inter only when scl_slope is nonzero; a
// header with scl_slope 0 and scl_inter 5 reads as the stored int16 values, unscaled.
TEST(Issue18, P09_NiftiZeroSlopeIgnoresIntercept) {
    const fs::path d = temp_dir();
    Geometry g;
    g.extent = {4, 3, 2};
    Volume v = Volume::make_int16(g);
    for (std::size_t n = 0; n < v.size(); ++n) v.int16()[n] = static_cast<std::int16_t>(n * 7);
    planecast::volume::write_volume(d / "z.nii", v);
    {
        // NIfTI-1: scl_slope (float32) at byte 112, scl_inter at 116
        std::fstream f(d / "z.nii", std::ios::in | std::ios::out | std::ios::binary);
        const float slope = 0.0f, inter = 5.0f;
        f.seekp(112);
        f.write(reinterpret_cast<const char*>(&slope), 4);
        f.write(reinterpret_cast<const char*>(&inter), 4);
    }
    const Volume r = planecast::volume::read_volume(d / "z.nii");
    ASSERT_EQ(r.type(), planecast::core::VoxelType::Int16) << "no promotion to float";
    for (std::size_t n = 0; n < v.size(); ++n) ASSERT_EQ(r.int16()[n], v.int16()[n]) << n;
    fs::remove_all(d);
}
