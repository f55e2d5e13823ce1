// SPDX-License-Identifier: Apache-2.0 — libs/dicom/src/write_common.hpp: internals shared by the
// phantom-study writers (modules common to every object, pixel rendering, saving).
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include <dcmtk/dcmdata/dctk.h>

#include <planecast/dicom/write.hpp>
#include <planecast/phantom/scene.hpp>

namespace planecast::dicom::detail {

/// An image plane as written: DS strings, and the doubles parsed back from them, so every
/// pixel position is computed from exactly what a reader of the file sees.
struct Plane {
    std::string position_ds, orientation_ds, spacing_ds;
    core::Vec3 position, row, col;  ///< IPP, IOP row and column cosines (parsed back)
    double row_spacing = 1.0;       ///< PixelSpacing[0]: between rows (along col), mm
    double col_spacing = 1.0;       ///< PixelSpacing[1]: between columns (along row), mm
    int rows = 1, columns = 1;
};
Plane make_plane(core::Vec3 position, core::Vec3 row, core::Vec3 col, double row_spacing,
                 double col_spacing, int rows, int columns);

/// Identifiers of one series in the study.
struct SeriesIds {
    std::string uid;
    int number = 1;
    std::string description;
};

/// "a\b\c" of DS values.
std::string ds_list(std::initializer_list<double> values);

/// Throws Error{WriteFailed} "<file>: <what>: <condition text>" when `c` is bad.
void require(const OFCondition& c, const std::filesystem::path& file, const char* what);

/// Puts a string element; throws on failure (a programming error in the writer).
void put(DcmItem& item, const DcmTagKey& tag, const std::string& value);
void put_u16(DcmItem& item, const DcmTagKey& tag, std::uint16_t value);

/// True when a text of the identity holds non-ASCII (UTF-8) bytes: written as ISO_IR 192.
bool needs_utf8(const phantom::Identity& id);
/// Patient, General Study, General Series (Modality CT), Frame of Reference, General Equipment
/// and SOP Common attributes shared by every object of the study.
void put_common(DcmItem& ds, const phantom::Scene& scene, const SeriesIds& series,
                const char* sop_class_uid, const std::string& sop_instance_uid);

/// Image Pixel attributes (monochrome, 16 allocated, BitsStored and sign from the scene).
void put_pixel_description(DcmItem& ds, const phantom::Storage& s, int rows, int columns);

/// Renders one plane's stored values: the phantom at each pixel centre (or its slab mean),
/// plus seeded noise keyed by `noise_key`, padding outside the circular FOV, quantised.
void render_plane(const phantom::Scene& scene, const Plane& plane, double thickness_mm,
                  std::uint64_t noise_key, std::span<std::uint16_t> out);

/// Saves `file` with the scene's transfer syntax (compressing first if needed).
void save(DcmFileFormat& file, phantom::TransferSyntax syntax, const std::filesystem::path& path);

/// Registers the DCMTK encoders once per process.
void register_codecs();

/// File name of an image: CT<series>_<instance>.dcm (lexical order = instance order).
std::string image_file_name(const char* prefix, int series, int instance);

/// The image-level attributes of CT Image Storage for one plane: Frame of Reference, General
/// Image, Image Plane, Image Pixel, CT Image and VOI LUT, then the pixel data.
void put_ct_image(DcmItem& ds, const phantom::Scene& scene, const Plane& plane, int instance,
                  const char* image_type, double thickness_mm,
                  std::span<const std::uint16_t> pixels);

/// Writers of the other objects (write_enhanced.cpp, write_extras.cpp); each returns the
/// series it wrote after writing its files into `dir`.
WrittenSeries write_enhanced(const phantom::Scene& scene, const std::filesystem::path& dir,
                             const std::vector<phantom::Slice>& slices);
WrittenSeries write_localizer(const phantom::Scene& scene, const std::filesystem::path& dir);
WrittenSeries write_report(const phantom::Scene& scene, const std::filesystem::path& dir);

}  // namespace planecast::dicom::detail
