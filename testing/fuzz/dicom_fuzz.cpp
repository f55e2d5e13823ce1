// SPDX-License-Identifier: Apache-2.0 — testing/fuzz/dicom_fuzz.cpp: libFuzzer entry for one file's
// header parse, series assembly and pixel decode. Any planecast::Error is an accepted outcome;
// crashes, sanitizer reports, hangs and other exceptions are findings.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include <unistd.h>

#include <planecast/dicom/series.hpp>

namespace {

// DCMTK reads files, so each input goes through one per-process temporary file.
const std::filesystem::path& input_path() {
    static const std::filesystem::path p =
        std::filesystem::temp_directory_path() /
        ("planecast-fuzz-" + std::to_string(::getpid()) + ".dcm");
    return p;
}

// Inputs decoding to more than this are skipped (libFuzzer's default RSS limit is 2 GB); the
// real limit (core::kMaxVoxels, refused before allocating) is covered by the unit tests.
constexpr std::int64_t kFuzzMaxVoxels = std::int64_t{1} << 24;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto& path = input_path();
    if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
        if (size > 0) std::fwrite(data, 1, size, f);
        std::fclose(f);
    } else {
        return 0;
    }
    try {
        planecast::dicom::ScanReport report;
        planecast::dicom::ScanOptions options;
        options.threads = 1;
        const auto series = planecast::dicom::scan(path, report, options);
        for (const auto& s : series) {
            if (s.geometry.voxel_count() > kFuzzMaxVoxels) continue;
            try {
                planecast::dicom::ImportOptions io;
                io.threads = 1;
                (void)planecast::dicom::import_series(s, io);
            } catch (const planecast::Error&) {
            }
        }
    } catch (const planecast::Error&) {
    }
    return 0;
}
