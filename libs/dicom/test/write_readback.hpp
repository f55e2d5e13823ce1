// SPDX-License-Identifier: Apache-2.0 — libs/dicom/test/write_readback.hpp: test support for the
// phantom writer: read written files back with DCMTK (independently of libs/dicom/src) and
// compare every stored value with the analytic phantom.
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <dcmtk/dcmdata/dcrledrg.h>
#include <dcmtk/dcmdata/dctk.h>
#include <dcmtk/dcmjpeg/djdecode.h>
#include <dcmtk/dcmjpls/djdecode.h>
#include <gtest/gtest.h>

#include <planecast/phantom/phantom.hpp>
#include <planecast/phantom/scene.hpp>

namespace planecast::test {

/// One image (a slice, or a frame of a multi-frame file) as a reader sees it.
struct ReadImage {
    std::string file, sop_class, series_uid, sop_uid, image_type;
    int instance = 0, rows = 0, columns = 0, bits_stored = 16, frame = 0;
    bool is_signed = true;
    core::Vec3 position, row, col;
    double row_spacing = 0, col_spacing = 0, thickness = 0, slope = 1, intercept = 0;
    bool has_padding = false;
    std::int32_t padding = 0;
    std::vector<std::int32_t> stored;  ///< row-major, sign/bit-depth applied
};

inline void register_decoders() {
    static bool once = [] {
        DJDecoderRegistration::registerCodecs();
        DJLSDecoderRegistration::registerCodecs();
        DcmRLEDecoderRegistration::registerCodecs();
        return true;
    }();
    (void)once;
}

inline double get_f64(DcmItem& item, const DcmTagKey& tag, unsigned long pos = 0) {
    Float64 v = 0;
    EXPECT_TRUE(item.findAndGetFloat64(tag, v, pos, OFTrue).good()) << DcmTag(tag).getTagName();
    return v;
}

inline std::string get_str(DcmItem& item, const DcmTagKey& tag) {
    OFString s;
    item.findAndGetOFStringArray(tag, s, OFTrue);
    return s.c_str();
}

/// Reads every image of `file`; an object without pixel data gives none.
inline std::vector<ReadImage> read_images(const std::filesystem::path& file) {
    register_decoders();
    DcmFileFormat ff;
    EXPECT_TRUE(ff.loadFile(file.c_str()).good()) << file;
    DcmDataset& ds = *ff.getDataset();
    if (!ds.tagExists(DCM_PixelData)) return {};
    EXPECT_TRUE(ds.chooseRepresentation(EXS_LittleEndianExplicit, nullptr).good()) << file;
    ReadImage base;
    base.file = file.filename().string();
    base.sop_class = get_str(ds, DCM_SOPClassUID);
    base.series_uid = get_str(ds, DCM_SeriesInstanceUID);
    base.sop_uid = get_str(ds, DCM_SOPInstanceUID);
    base.image_type = get_str(ds, DCM_ImageType);
    Uint16 u = 0;
    ds.findAndGetUint16(DCM_Rows, u);
    base.rows = u;
    ds.findAndGetUint16(DCM_Columns, u);
    base.columns = u;
    ds.findAndGetUint16(DCM_BitsStored, u);
    base.bits_stored = u;
    ds.findAndGetUint16(DCM_PixelRepresentation, u);
    base.is_signed = u == 1;
    Sint32 instance = 0;
    ds.findAndGetSint32(DCM_InstanceNumber, instance);
    base.instance = instance;
    if (ds.tagExists(DCM_PixelPaddingValue)) {
        base.has_padding = true;
        Sint16 s = 0;
        if (base.is_signed && ds.findAndGetSint16(DCM_PixelPaddingValue, s).good())
            base.padding = s;
        else if (ds.findAndGetUint16(DCM_PixelPaddingValue, u).good())
            base.padding = u;
    }
    Sint32 frames = 1;  // DCMTK zeroes the output when the element is absent
    if (ds.findAndGetSint32(DCM_NumberOfFrames, frames).bad()) frames = 1;
    const Uint16* data = nullptr;
    unsigned long count = 0;
    EXPECT_TRUE(ds.findAndGetUint16Array(DCM_PixelData, data, &count).good());
    const std::size_t per_frame = std::size_t(base.rows) * base.columns;
    EXPECT_EQ(count, per_frame * std::size_t(frames));

    // Geometry: classic attributes, or the functional groups of an enhanced object.
    const bool enhanced = ds.tagExists(DCM_PerFrameFunctionalGroupsSequence);
    DcmItem* shared = nullptr;
    if (enhanced) ds.findAndGetSequenceItem(DCM_SharedFunctionalGroupsSequence, shared, 0);
    DcmItem& common = enhanced ? *shared : static_cast<DcmItem&>(ds);
    base.row_spacing = get_f64(common, DCM_PixelSpacing, 0);
    base.col_spacing = get_f64(common, DCM_PixelSpacing, 1);
    base.thickness = get_f64(common, DCM_SliceThickness);
    base.slope = get_f64(common, DCM_RescaleSlope);
    base.intercept = get_f64(common, DCM_RescaleIntercept);
    base.row = {get_f64(common, DCM_ImageOrientationPatient, 0),
                get_f64(common, DCM_ImageOrientationPatient, 1),
                get_f64(common, DCM_ImageOrientationPatient, 2)};
    base.col = {get_f64(common, DCM_ImageOrientationPatient, 3),
                get_f64(common, DCM_ImageOrientationPatient, 4),
                get_f64(common, DCM_ImageOrientationPatient, 5)};
    std::vector<ReadImage> out;
    for (int f = 0; f < frames; ++f) {
        ReadImage img = base;
        img.frame = f;
        DcmItem* frame_item = &ds;
        if (enhanced)
            ds.findAndGetSequenceItem(DCM_PerFrameFunctionalGroupsSequence, frame_item, f);
        img.position = {get_f64(*frame_item, DCM_ImagePositionPatient, 0),
                        get_f64(*frame_item, DCM_ImagePositionPatient, 1),
                        get_f64(*frame_item, DCM_ImagePositionPatient, 2)};
        img.stored.resize(per_frame);
        for (std::size_t n = 0; n < per_frame; ++n) {
            const Uint16 raw = data[std::size_t(f) * per_frame + n];
            const std::uint32_t mask = (1u << img.bits_stored) - 1u;
            std::int32_t v = static_cast<std::int32_t>(raw & mask);
            if (img.is_signed && (v >> (img.bits_stored - 1)) != 0) v -= 1 << img.bits_stored;
            img.stored[n] = v;
        }
        out.push_back(std::move(img));
    }
    return out;
}

/// Expects every pixel of `img` to equal the quantised phantom at its centre (slab mean when
/// the scene asks for partial volume); padding pixels must lie outside the circular FOV.
/// Returns the number of mismatches (reported up to a few).
inline int check_against_phantom(const phantom::Scene& scene, const ReadImage& img) {
    const phantom::Acquisition& acq = scene.acquisition;
    const core::Vec3 normal = core::normalized(cross(img.row, img.col));
    const double lo = img.is_signed ? -std::ldexp(1.0, img.bits_stored - 1) : 0.0;
    const double hi = img.is_signed ? std::ldexp(1.0, img.bits_stored - 1) - 1.0
                                    : std::ldexp(1.0, img.bits_stored) - 1.0;
    int bad = 0;
    for (int j = 0; j < img.rows; ++j)
        for (int i = 0; i < img.columns; ++i) {
            const std::int32_t got = img.stored[std::size_t(j) * img.columns + i];
            const double dx = (i - 0.5 * (img.columns - 1)) * img.col_spacing;
            const double dy = (j - 0.5 * (img.rows - 1)) * img.row_spacing;
            const bool outside_fov =
                acq.padding_fov_mm > 0.0 &&
                dx * dx + dy * dy > 0.25 * acq.padding_fov_mm * acq.padding_fov_mm;
            std::int32_t want = 0;
            if (outside_fov) {
                want = img.padding;
            } else {
                const core::Vec3 p = img.position + img.row * (i * img.col_spacing) +
                                     img.col * (j * img.row_spacing);
                const double hu = acq.partial_volume_points > 0
                                      ? phantom::hu_slab(scene.anatomy, p, normal, img.thickness,
                                                         acq.partial_volume_points)
                                      : phantom::hu_at(scene.anatomy, p);
                want = static_cast<std::int32_t>(
                    std::clamp(std::round((hu - img.intercept) / img.slope), lo, hi));
            }
            if (got != want && ++bad <= 3)
                ADD_FAILURE() << img.file << " frame " << img.frame << " pixel (" << i << "," << j
                              << "): stored " << got << ", phantom gives " << want;
        }
    return bad;
}

}  // namespace planecast::test
