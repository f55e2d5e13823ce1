// SPDX-License-Identifier: Apache-2.0 — libs/volume/test/volume_io_memory_test.cpp: reading a
// volume file lands its voxels in core::Volume's buffer once (issue 13 point 9): the peak
// resident memory a read adds stays near one volume, in every format (ITK's reader image plus a
// copy, or the NIfTI library's own buffer plus ITK's, were two or three).
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <malloc.h>
#include <unistd.h>

#include <planecast/testing/test_dir.hpp>
#include <planecast/volume/volume_io.hpp>

namespace fs = std::filesystem;
using planecast::core::Geometry;
using planecast::core::Volume;

namespace {

fs::path temp_dir() { return planecast::testing::fresh_test_dir("planecast_volume_io_memory"); }

// kB of a /proc/self/status field (VmRSS, VmHWM).
std::int64_t status_kb(const std::string& field) {
    std::ifstream f("/proc/self/status");
    std::string line;
    while (std::getline(f, line))
        if (line.rfind(field + ":", 0) == 0) return std::atoll(line.c_str() + field.size() + 1);
    return -1;
}

// Resets the peak RSS (VmHWM) to the current RSS (Linux >= 4.0, proc(5) clear_refs "5").
bool reset_peak() {
    std::ofstream f("/proc/self/clear_refs");
    f << "5";
    f.close();
    return static_cast<bool>(f);
}

// 14.7 MB as int16 (29.5 MB as float): one extra copy stands well out of the allowance below.
Geometry test_geometry() {
    Geometry g;
    g.extent = {192, 192, 200};
    g.spacing = {0.5, 0.5, 0.8};
    g.origin = {-64.0, -60.0, 10.0};
    return g;
}

Volume pattern(bool as_float) {
    const Geometry g = test_geometry();
    Volume v = as_float ? Volume::make_float(g) : Volume::make_int16(g);
    for (std::size_t n = 0; n < v.size(); ++n) {
        const auto x = static_cast<std::int16_t>((n * 2654435761u) >> 20);  // all 16 bits used
        if (as_float)
            v.float32()[n] = static_cast<float>(x) * 0.25f;
        else
            v.int16()[n] = x;
    }
    return v;
}

// Writes the pattern as `name`, then reads it back measuring the peak RSS the read adds.
void expect_one_buffer(const std::string& name, bool as_float) {
    ASSERT_TRUE(reset_peak()) << "/proc/self/clear_refs is not writable: cannot measure";
    const fs::path d = temp_dir();
    const fs::path file = d / name;
    std::size_t bytes = 0;
    {
        const Volume v = pattern(as_float);
        bytes = v.bytes();
        planecast::volume::write_volume(file, v);
    }
    ::malloc_trim(0);
    ASSERT_TRUE(reset_peak());
    const std::int64_t before_kb = status_kb("VmRSS");
    const Volume r = planecast::volume::read_volume(file);
    const std::int64_t peak_kb = status_kb("VmHWM");
    ASSERT_GT(before_kb, 0);
    const double added_mb = double(peak_kb - before_kb) * 1024.0 / 1e6;
    const double volume_mb = double(bytes) / 1e6;
    std::printf("[ memory ] %s: read added %.1f MB peak for a %.1f MB volume (%.2fx)\n",
                name.c_str(), added_mb, volume_mb, added_mb / volume_mb);
    // One buffer plus the IO libraries' small state; a second copy would add volume_mb more
    EXPECT_LE(added_mb, 1.15 * volume_mb + 4.0) << name << ": the voxels were copied on reading";
    // And they are the voxels written
    const Volume expect = pattern(as_float);
    ASSERT_EQ(r.type(), expect.type());
    ASSERT_EQ(r.geometry().extent, expect.geometry().extent);
    if (as_float)
        EXPECT_TRUE(std::equal(r.float32().begin(), r.float32().end(), expect.float32().begin()));
    else
        EXPECT_TRUE(std::equal(r.int16().begin(), r.int16().end(), expect.int16().begin()));
    fs::remove_all(d);
}

}  // namespace

TEST(VolumeIoMemory, NrrdReadLandsInOneBuffer) { expect_one_buffer("v.nrrd", false); }
TEST(VolumeIoMemory, NiftiReadLandsInOneBuffer) { expect_one_buffer("v.nii", false); }
TEST(VolumeIoMemory, NiftiGzReadLandsInOneBuffer) { expect_one_buffer("v.nii.gz", false); }
TEST(VolumeIoMemory, MetaImageReadLandsInOneBuffer) { expect_one_buffer("v.mha", false); }
TEST(VolumeIoMemory, FloatNiftiReadLandsInOneBuffer) { expect_one_buffer("f.nii", true); }
TEST(VolumeIoMemory, FloatNrrdReadLandsInOneBuffer) { expect_one_buffer("f.nrrd", true); }
