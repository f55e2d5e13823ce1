// SPDX-License-Identifier: Apache-2.0 — libs/dicom/test/synthetic_fixture.hpp: tiny CT slices
// written with DCMTK into a temporary folder, for bad-input and contract tests (nothing is
// committed).
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <dcmtk/dcmdata/dcuid.h>
#include <dcmtk/dcmdata/dcxfer.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <planecast/dicom/series.hpp>

namespace planecast::dicom::test {

/// Concatenation by append (GCC 12 warns falsely, -Wrestrict, on `"x" + std::string`).
template <class... T>
std::string cat(const T&... parts) {
    std::string s;
    (s.append(parts), ...);
    return s;
}

/// One synthetic CT slice; edit the fields, or `edit` the dataset before saving.
struct Slice {
    std::string series_uid = "1.2.826.0.1.3680043.9.7433.1.1";
    int series_number = 1;
    int rows = 8, columns = 6;
    double z = 0.0;
    std::string orientation = "1\\0\\0\\0\\1\\0";
    std::string position;  ///< default "x\\y\\z" from z
    std::string spacing = "0.5\\0.75";
    int bits_stored = 12, high_bit = 11, pixel_representation = 0;
    double slope = 1.0, intercept = -1024.0;
    std::vector<std::uint16_t> pixels;  ///< default: value = 100·z + x + 10·y
    E_TransferSyntax syntax = EXS_LittleEndianExplicit;
    std::function<void(DcmDataset&)> edit;
};

inline std::uint16_t default_value(const Slice& s, int x, int y) {
    return static_cast<std::uint16_t>(100 * static_cast<int>(s.z) + x + 10 * y + 1000);
}

inline void write_slice(const std::filesystem::path& file, const Slice& s) {
    static std::atomic<int> instance{0};
    DcmFileFormat ff;
    DcmDataset& ds = *ff.getDataset();
    const std::string sop = cat("1.2.826.0.1.3680043.9.7433.2.", std::to_string(::getpid()), ".",
                                std::to_string(++instance));
    ds.putAndInsertString(DCM_SOPClassUID, UID_CTImageStorage);
    ds.putAndInsertString(DCM_SOPInstanceUID, sop.c_str());
    ds.putAndInsertString(DCM_SeriesInstanceUID, s.series_uid.c_str());
    ds.putAndInsertString(DCM_SeriesNumber, std::to_string(s.series_number).c_str());
    ds.putAndInsertString(DCM_Modality, "CT");
    ds.putAndInsertString(DCM_PatientName, "Secret^Patient");
    ds.putAndInsertString(DCM_PatientID, "PHI-12345");
    ds.putAndInsertString(DCM_SeriesDescription, "synthetic");
    ds.putAndInsertUint16(DCM_Rows, static_cast<Uint16>(s.rows));
    ds.putAndInsertUint16(DCM_Columns, static_cast<Uint16>(s.columns));
    ds.putAndInsertUint16(DCM_SamplesPerPixel, 1);
    ds.putAndInsertString(DCM_PhotometricInterpretation, "MONOCHROME2");
    ds.putAndInsertUint16(DCM_BitsAllocated, 16);
    ds.putAndInsertUint16(DCM_BitsStored, static_cast<Uint16>(s.bits_stored));
    ds.putAndInsertUint16(DCM_HighBit, static_cast<Uint16>(s.high_bit));
    ds.putAndInsertUint16(DCM_PixelRepresentation, static_cast<Uint16>(s.pixel_representation));
    ds.putAndInsertString(DCM_ImageOrientationPatient, s.orientation.c_str());
    const std::string pos =
        s.position.empty() ? cat("-10\\-20\\", std::to_string(s.z)) : s.position;
    ds.putAndInsertString(DCM_ImagePositionPatient, pos.c_str());
    ds.putAndInsertString(DCM_PixelSpacing, s.spacing.c_str());
    ds.putAndInsertString(DCM_SliceThickness, "1");
    ds.putAndInsertString(DCM_RescaleSlope, std::to_string(s.slope).c_str());
    ds.putAndInsertString(DCM_RescaleIntercept, std::to_string(s.intercept).c_str());
    std::vector<std::uint16_t> px = s.pixels;
    if (px.empty()) {
        px.resize(static_cast<std::size_t>(s.rows * s.columns));
        for (int y = 0; y < s.rows; ++y)
            for (int x = 0; x < s.columns; ++x)
                px[static_cast<std::size_t>(y * s.columns + x)] = default_value(s, x, y);
    }
    ds.putAndInsertUint16Array(DCM_PixelData, px.data(), static_cast<unsigned long>(px.size()));
    if (s.edit) s.edit(ds);
    if (s.syntax != EXS_LittleEndianExplicit && DcmXfer(s.syntax).isEncapsulated() &&
        !ds.chooseRepresentation(s.syntax, nullptr).good()) {
        // Already encapsulated by `edit` (e.g. an unsupported codec) or no encoder: save as is
    }
    const OFCondition c = ff.saveFile(file.c_str(), s.syntax);
    ASSERT_TRUE(c.good()) << file << ": " << c.text();
}

/// A fresh temporary folder, removed afterwards.
class TempDir {
public:
    TempDir() {
        static std::atomic<int> n{0};
        m_path = std::filesystem::temp_directory_path() /
                 cat("planecast-dicom-", std::to_string(::getpid()), "-", std::to_string(++n));
        std::filesystem::remove_all(m_path);
        std::filesystem::create_directories(m_path);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::permissions(m_path, std::filesystem::perms::owner_all,
                                     std::filesystem::perm_options::add, ec);
        std::filesystem::remove_all(m_path, ec);
    }
    const std::filesystem::path& path() const { return m_path; }

private:
    std::filesystem::path m_path;
};

/// `n` default slices PREFIX0.dcm, PREFIX1.dcm… at z = 0, 1, …; `edit` changes each first.
inline void write_stack(const std::filesystem::path& dir, int n,
                        const std::function<void(Slice&)>& edit = {},
                        const std::string& prefix = "s") {
    for (int k = 0; k < n; ++k) {
        Slice s;
        s.z = k;
        if (edit) edit(s);
        write_slice(dir / cat(prefix, std::to_string(k), ".dcm"), s);
    }
}

/// `root`/a holding a 4-slice stack and two symlinks that loop back (a/self → a, a/up → `root`);
/// returns `root`/a.
inline std::filesystem::path write_symlink_loop_stack(const std::filesystem::path& root) {
    const std::filesystem::path a = root / "a";
    std::filesystem::create_directories(a);
    write_stack(a, 4);
    std::filesystem::create_directory_symlink("../a", a / "self");
    std::filesystem::create_directory_symlink("..", a / "up");
    return a;
}

/// The first warning of kind `k`, or nullptr.
inline const Warning* find(const std::vector<Warning>& ws, WarningKind k) {
    for (const auto& w : ws)
        if (w.kind == k) return &w;
    return nullptr;
}

/// The number of entries in a folder.
inline std::size_t entries(const std::filesystem::path& dir) {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++n;
    return n;
}

}  // namespace planecast::dicom::test
