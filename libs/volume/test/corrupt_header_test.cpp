// SPDX-License-Identifier: Apache-2.0 — libs/volume/test/corrupt_header_test.cpp: regression tests
// for what the corrupt-data corpus (testing/dicom/corrupt_corpus_test.cpp, docs/reliability.md)
// found in the volume readers, each named after its finding.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

#include <planecast/core/error.hpp>
#include <planecast/volume/volume_io.hpp>

namespace {

namespace fs = std::filesystem;

fs::path small_nifti(const std::string& name) {
    const fs::path d =
        fs::temp_directory_path() / ("planecast_corrupt_header_" + std::to_string(::getpid()));
    fs::create_directories(d);
    planecast::core::Geometry g;
    g.extent = {4, 3, 2};
    g.spacing = {0.5, 0.5, 2.0};
    planecast::core::Volume v = planecast::core::Volume::make_int16(g);
    const fs::path p = d / name;
    planecast::volume::write_volume(p, v);
    return p;
}

// Pokes a float into the NIfTI-1 header (uncompressed .nii).
void poke_float(const fs::path& p, std::size_t offset, float value) {
    std::fstream f(p, std::ios::binary | std::ios::in | std::ios::out);
    f.seekp(static_cast<std::streamoff>(offset));
    f.write(reinterpret_cast<const char*>(&value), sizeof value);
}

void expect_bad_input(const fs::path& p) {
    try {
        (void)planecast::volume::read_volume(p);
        ADD_FAILURE() << p << " was read";
    } catch (const planecast::Error& e) {
        EXPECT_EQ(e.code(), planecast::Errc::BadInput) << e.what();
        EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("non-finite"), std::string::npos) << e.what();
    }
}

// Finding: a NaN in srow_x made ITK's NiftiImageIO pass a non-finite matrix to VNL, which called
// abort(): planecast-resample died of SIGABRT instead of exiting 7 naming the file.
TEST(CorruptHeaderFindings, NonFiniteNiftiSformIsBadInputNotAbort) {
    const fs::path p = small_nifti("sform_nan.nii");
    poke_float(p, 280, std::numeric_limits<float>::quiet_NaN());  // srow_x[0]
    expect_bad_input(p);
    fs::remove_all(p.parent_path());
}

}  // namespace
