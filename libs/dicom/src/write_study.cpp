// SPDX-License-Identifier: Apache-2.0 — libs/dicom/src/write_study.cpp: a phantom scene written as
// a CT Image Storage series, one file per slice, in parallel (issue 2).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <system_error>

#include "write_common.hpp"
#include <dcmtk/dcmdata/dctk.h>

#include <planecast/core/error.hpp>
#include <planecast/core/parallel.hpp>
#include <planecast/dicom/write.hpp>

namespace planecast::dicom {
namespace detail {

std::string image_file_name(const char* prefix, int series, int instance) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%s%03d_%05d.dcm", prefix, series, instance);
    return buf;
}

void put_ct_image(DcmItem& ds, const phantom::Scene& scene, const Plane& plane, int instance,
                  const char* image_type, double thickness_mm,
                  std::span<const std::uint16_t> pixels) {
    const phantom::Identity& id = scene.identity;
    const phantom::Storage& st = scene.storage;
    // General Series (CT) and Frame of Reference (C.7.3.1, C.7.4.1)
    put(ds, DCM_Modality, "CT");
    put(ds, DCM_PatientPosition, "HFS");
    // Unpaired body parts: BodyPartExamined instead of an empty Laterality (type 2C)
    put(ds, DCM_BodyPartExamined, phantom::is_head(scene.anatomy) ? "HEAD" : "CHEST");
    put(ds, DCM_FrameOfReferenceUID, derive_uid(scene, "frame-of-reference"));
    put(ds, DCM_PositionReferenceIndicator, "");
    // General Image (C.7.6.1)
    put(ds, DCM_InstanceNumber, std::to_string(instance));
    put(ds, DCM_ContentDate, id.study_date);
    put(ds, DCM_ContentTime, id.study_time);
    put(ds, DCM_AcquisitionNumber, "1");
    put(ds, DCM_ImageType, image_type);
    // Image Plane (C.7.6.2)
    put(ds, DCM_PixelSpacing, plane.spacing_ds);
    put(ds, DCM_ImageOrientationPatient, plane.orientation_ds);
    put(ds, DCM_ImagePositionPatient, plane.position_ds);
    put(ds, DCM_SliceThickness, format_ds(thickness_mm));
    const core::Vec3 normal = core::normalized(cross(plane.row, plane.col));
    put(ds, DCM_SliceLocation, format_ds(dot(plane.position, normal)));
    // Image Pixel and CT Image (C.7.6.3, C.8.2.1)
    put_pixel_description(ds, st, plane.rows, plane.columns);
    put(ds, DCM_RescaleIntercept, format_ds(st.intercept));
    put(ds, DCM_RescaleSlope, format_ds(st.slope));
    // A localizer's values are not calibrated HU (dciodvfy): no RescaleType there
    if (std::string_view(image_type).find("LOCALIZER") == std::string_view::npos)
        put(ds, DCM_RescaleType, "HU");
    put(ds, DCM_KVP, "120");
    put(ds, DCM_ConvolutionKernel, "STANDARD");
    put(ds, DCM_ReconstructionDiameter,
        format_ds(std::max(plane.columns * plane.col_spacing, plane.rows * plane.row_spacing)));
    if (scene.acquisition.tilt_deg != 0.0)
        put(ds, DCM_GantryDetectorTilt, format_ds(scene.acquisition.tilt_deg));
    // VOI LUT (C.11.2)
    put(ds, DCM_WindowCenter, format_ds(st.window_center));
    put(ds, DCM_WindowWidth, format_ds(st.window_width));
    put(ds, DCM_WindowCenterWidthExplanation, "PHANTOM");
    // Pixel Padding Value (C.7.5.1.1.2): VR follows the pixel representation
    if (scene.acquisition.padding_fov_mm > 0.0) {
        const auto v = static_cast<std::int32_t>(scene.acquisition.padding_value);
        DcmElement* e = nullptr;
        if (st.is_signed) {
            e = new DcmSignedShort(DcmTag(DCM_PixelPaddingValue, EVR_SS));
            e->putSint16(static_cast<Sint16>(v));
        } else {
            e = new DcmUnsignedShort(DcmTag(DCM_PixelPaddingValue, EVR_US));
            e->putUint16(static_cast<Uint16>(v));
        }
        if (ds.insert(e, true).bad()) throw Error(Errc::Internal, "cannot set PixelPaddingValue");
    }
    const OFCondition c = ds.putAndInsertUint16Array(DCM_PixelData, pixels.data(),
                                                     static_cast<unsigned long>(pixels.size()));
    if (c.bad()) throw Error(Errc::Internal, std::string("cannot set PixelData: ") + c.text());
}

namespace {

// One classic series: every planned slice to its own file, slices rendered in parallel.
WrittenSeries write_series(const phantom::Scene& scene, const std::filesystem::path& dir,
                           const std::vector<phantom::Slice>& slices, const SeriesIds& series,
                           double thickness_mm, int threads) {
    const core::Geometry& g = scene.geometry;
    const core::Vec3 row = g.direction.column(0), col = g.direction.column(1);
    const int rows = static_cast<int>(g.extent[1]), columns = static_cast<int>(g.extent[0]);
    core::parallel_for(static_cast<std::int64_t>(slices.size()), threads, [&](std::int64_t s) {
        const phantom::Slice& slice = slices[static_cast<std::size_t>(s)];
        const Plane plane =
            make_plane(slice.position, row, col, g.spacing[1], g.spacing[0], rows, columns);
        std::vector<std::uint16_t> pixels(static_cast<std::size_t>(rows) * columns);
        const std::uint64_t noise_key = scene.seed * 0x100000001b3ULL +
                                        std::uint64_t(series.number) * 65537ULL +
                                        static_cast<std::uint64_t>(s);
        render_plane(scene, plane, thickness_mm, noise_key, pixels);

        DcmFileFormat file;
        DcmDataset& ds = *file.getDataset();
        const std::string sop = derive_uid(
            scene, "sop:" + std::to_string(series.number) + ":" + std::to_string(slice.instance));
        put_common(ds, scene, series, UID_CTImageStorage, sop);
        put_ct_image(ds, scene, plane, slice.instance, "ORIGINAL\\PRIMARY\\AXIAL", thickness_mm,
                     pixels);
        save(file, scene.storage.syntax,
             dir / image_file_name("CT", series.number, slice.instance));
    });
    return {series.number,
            "CT",
            "axial",
            series.description,
            static_cast<int>(slices.size()),
            static_cast<int>(slices.size())};
}

}  // namespace
}  // namespace detail

WriteSummary write_study(const phantom::Scene& scene, const std::filesystem::path& dir,
                         int threads) {
    using namespace detail;
    core::validate(scene.geometry, scene.name);
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec))
        throw Error(Errc::WriteFailed, dir.string() + ": output folder does not exist");
    WriteSummary summary;
    const std::vector<phantom::Slice> slices = phantom::plan_slices(scene);

    // Main series: classic files or one Enhanced CT object
    const int number = scene.identity.series_number;
    if (scene.enhanced) {
        summary.series.push_back(write_enhanced(scene, dir, slices));
    } else {
        const SeriesIds main{derive_uid(scene, "series:" + std::to_string(number)), number,
                             scene.identity.series_description};
        summary.series.push_back(
            write_series(scene, dir, slices, main, scene.acquisition.slice_thickness_mm, threads));
    }
    // Extras in the same folder: thick second series, localizer, structured report
    if (scene.extras.second_series) {
        std::vector<phantom::Slice> thick;
        for (const phantom::Slice& s : slices)
            if (s.grid_index % 2 == 0) thick.push_back({s.position, s.grid_index, 0});
        for (std::size_t i = 0; i < thick.size(); ++i) thick[i].instance = int(i) + 1;
        const SeriesIds second{derive_uid(scene, "series:" + std::to_string(number + 1)),
                               number + 1, scene.identity.series_description + " thick"};
        WrittenSeries w =
            write_series(scene, dir, thick, second, 2.0 * scene.geometry.spacing[2], threads);
        w.kind = "second";
        summary.series.push_back(w);
    }
    if (scene.extras.localizer) summary.series.push_back(write_localizer(scene, dir));
    if (scene.extras.structured_report) summary.series.push_back(write_report(scene, dir));

    // What was written, sorted by name
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        const std::string name = entry.path().filename().string();
        int series = 0;
        std::sscanf(name.c_str() + std::min<std::size_t>(2, name.size()), "%d", &series);
        summary.files.push_back({name, entry.file_size(), series});
        summary.bytes += entry.file_size();
    }
    std::sort(summary.files.begin(), summary.files.end(),
              [](const WrittenFile& a, const WrittenFile& b) { return a.name < b.name; });
    return summary;
}

}  // namespace planecast::dicom
