// SPDX-License-Identifier: Apache-2.0 — libs/dicom/src/write_enhanced.cpp: a phantom scene as one
// Enhanced CT Image Storage object with shared and per-frame functional groups (PS3.3 A.38).
#include "write_common.hpp"
#include <dcmtk/dcmdata/dctk.h>

#include <planecast/core/error.hpp>
#include <planecast/core/parallel.hpp>

namespace planecast::dicom::detail {
namespace {

// A new item in sequence `tag` of `parent` (creating the sequence).
DcmItem& new_item(DcmItem& parent, const DcmTagKey& tag) {
    DcmItem* item = nullptr;
    if (parent.findOrCreateSequenceItem(tag, item, -2).bad() || item == nullptr)
        throw Error(Errc::Internal, std::string("cannot add item to ") + DcmTag(tag).getTagName());
    return *item;
}

void put_tag_pointer(DcmItem& item, const DcmTagKey& tag, const DcmTagKey& value) {
    if (item.putAndInsertTagKey(tag, value).bad())
        throw Error(Errc::Internal, std::string("cannot set ") + DcmTag(tag).getTagName());
}

// Frames in instance order (frame n = the slice whose InstanceNumber is n), rendered in
// parallel into one pixel buffer, with their planes
struct Frames {
    std::vector<std::uint16_t> pixels;
    std::vector<Plane> planes;
};

Frames render_frames(const phantom::Scene& scene, const std::vector<phantom::Slice>& slices,
                     int rows, int columns, double thickness, int number) {
    const core::Geometry& g = scene.geometry;
    std::vector<const phantom::Slice*> frames(slices.size());
    for (const phantom::Slice& s : slices) frames[static_cast<std::size_t>(s.instance - 1)] = &s;
    const std::size_t frame_pixels = static_cast<std::size_t>(rows) * columns;
    Frames out{std::vector<std::uint16_t>(frame_pixels * frames.size()),
               std::vector<Plane>(frames.size())};
    std::vector<std::uint16_t>& pixels = out.pixels;
    std::vector<Plane>& planes = out.planes;
    core::parallel_for(static_cast<std::int64_t>(frames.size()), 0, [&](std::int64_t f) {
        const auto fi = static_cast<std::size_t>(f);
        planes[fi] = make_plane(frames[fi]->position, g.direction.column(0), g.direction.column(1),
                                g.spacing[1], g.spacing[0], rows, columns);
        render_plane(scene, planes[fi], thickness,
                     scene.seed * 0x100000001b3ULL + std::uint64_t(number) * 65537ULL +
                         static_cast<std::uint64_t>(f),
                     std::span<std::uint16_t>(pixels).subspan(fi * frame_pixels, frame_pixels));
    });
    return out;
}

// Enhanced CT Image (C.8.15.2), Image Pixel, Multi-frame Functional Groups (C.7.6.16) and
// Acquisition Context (C.7.6.14)
void put_enhanced_image(DcmDataset& ds, const phantom::Scene& scene, int rows, int columns,
                        std::size_t frames) {
    const phantom::Identity& id = scene.identity;
    const std::string datetime = id.study_date + id.study_time;
    put(ds, DCM_ImageType, "DERIVED\\PRIMARY\\VOLUME\\NONE");
    put(ds, DCM_PixelPresentation, "MONOCHROME");
    put(ds, DCM_VolumetricProperties, "VOLUME");
    put(ds, DCM_VolumeBasedCalculationTechnique, "NONE");
    put(ds, DCM_AcquisitionNumber, "1");
    put(ds, DCM_AcquisitionDateTime, datetime);
    put(ds, DCM_AcquisitionDuration, "1");
    put(ds, DCM_ContentQualification, "RESEARCH");
    put(ds, DCM_BurnedInAnnotation, "NO");
    put(ds, DCM_RecognizableVisualFeatures, "NO");
    put(ds, DCM_LossyImageCompression, "00");
    put(ds, DCM_PresentationLUTShape, "IDENTITY");
    put(ds, DCM_ImageComments, "planecast synthetic phantom");
    put_pixel_description(ds, scene.storage, rows, columns);
    put(ds, DCM_InstanceNumber, "1");
    put(ds, DCM_ContentDate, id.study_date);
    put(ds, DCM_ContentTime, id.study_time);
    put(ds, DCM_NumberOfFrames, std::to_string(frames));
    if (ds.insertEmptyElement(DCM_AcquisitionContextSequence).bad())
        throw Error(Errc::Internal, "cannot add AcquisitionContextSequence");
}

// Multi-frame Dimension (C.7.6.17): frames are indexed by their position in the stack.
void put_dimensions(DcmDataset& ds, const phantom::Scene& scene) {
    const std::string dim_uid = derive_uid(scene, "dimension-organization");
    put(new_item(ds, DCM_DimensionOrganizationSequence), DCM_DimensionOrganizationUID, dim_uid);
    DcmItem& dim = new_item(ds, DCM_DimensionIndexSequence);
    put(dim, DCM_DimensionOrganizationUID, dim_uid);
    put_tag_pointer(dim, DCM_DimensionIndexPointer, DCM_ImagePositionPatient);
    put_tag_pointer(dim, DCM_FunctionalGroupPointer, DCM_PlanePositionSequence);
    put(dim, DCM_DimensionDescriptionLabel, "position");
}

// Shared functional groups: measures, orientation, value transformation, VOI, frame type
void put_shared_groups(DcmDataset& ds, const phantom::Scene& scene, const Plane& plane,
                       double thickness) {
    const phantom::Storage& st = scene.storage;
    DcmItem& shared = new_item(ds, DCM_SharedFunctionalGroupsSequence);
    DcmItem& measures = new_item(shared, DCM_PixelMeasuresSequence);
    put(measures, DCM_PixelSpacing, plane.spacing_ds);
    put(measures, DCM_SliceThickness, format_ds(thickness));
    put(new_item(shared, DCM_PlaneOrientationSequence), DCM_ImageOrientationPatient,
        plane.orientation_ds);
    DcmItem& transform = new_item(shared, DCM_PixelValueTransformationSequence);
    put(transform, DCM_RescaleIntercept, format_ds(st.intercept));
    put(transform, DCM_RescaleSlope, format_ds(st.slope));
    put(transform, DCM_RescaleType, "HU");
    DcmItem& voi = new_item(shared, DCM_FrameVOILUTSequence);
    put(voi, DCM_WindowCenter, format_ds(st.window_center));
    put(voi, DCM_WindowWidth, format_ds(st.window_width));
    DcmItem& type = new_item(shared, DCM_CTImageFrameTypeSequence);
    put(type, DCM_FrameType, "DERIVED\\PRIMARY\\VOLUME\\NONE");
    put(type, DCM_PixelPresentation, "MONOCHROME");
    put(type, DCM_VolumetricProperties, "VOLUME");
    put(type, DCM_VolumeBasedCalculationTechnique, "NONE");
    DcmItem& anatomy = new_item(shared, DCM_FrameAnatomySequence);
    put(anatomy, DCM_FrameLaterality, "U");
    DcmItem& region = new_item(anatomy, DCM_AnatomicRegionSequence);
    const bool head = phantom::is_head(scene.anatomy);
    put(region, DCM_CodeValue, head ? "69536005" : "51185008");
    put(region, DCM_CodingSchemeDesignator, "SCT");
    put(region, DCM_CodeMeaning, head ? "Head" : "Thorax");
    put(new_item(shared, DCM_IrradiationEventIdentificationSequence), DCM_IrradiationEventUID,
        derive_uid(scene, "irradiation-event"));
}

// Per-frame functional groups: frame content and plane position
void put_per_frame_groups(DcmDataset& ds, const std::vector<Plane>& planes,
                          const std::string& datetime) {
    for (std::size_t f = 0; f < planes.size(); ++f) {
        DcmItem& frame = new_item(ds, DCM_PerFrameFunctionalGroupsSequence);
        DcmItem& content = new_item(frame, DCM_FrameContentSequence);
        const auto index = static_cast<Uint32>(f + 1);
        if (content.putAndInsertUint32(DCM_DimensionIndexValues, index).bad())
            throw Error(Errc::Internal, "cannot set DimensionIndexValues");
        put(content, DCM_FrameAcquisitionDateTime, datetime);
        put(content, DCM_FrameReferenceDateTime, datetime);
        put(content, DCM_FrameAcquisitionDuration, "1");
        put(new_item(frame, DCM_PlanePositionSequence), DCM_ImagePositionPatient,
            planes[f].position_ds);
    }
}

}  // namespace

WrittenSeries write_enhanced(const phantom::Scene& scene, const std::filesystem::path& dir,
                             const std::vector<phantom::Slice>& slices) {
    const phantom::Storage& st = scene.storage;
    const phantom::Identity& id = scene.identity;
    const int rows = static_cast<int>(scene.geometry.extent[1]);
    const int columns = static_cast<int>(scene.geometry.extent[0]);
    const int number = id.series_number;
    const SeriesIds series{derive_uid(scene, "series:" + std::to_string(number)), number,
                           id.series_description};
    const double thickness = scene.acquisition.slice_thickness_mm;
    const Frames frames = render_frames(scene, slices, rows, columns, thickness, number);
    const std::vector<Plane>& planes = frames.planes;
    const std::vector<std::uint16_t>& pixels = frames.pixels;

    DcmFileFormat file;
    DcmDataset& ds = *file.getDataset();
    put_common(ds, scene, series, UID_EnhancedCTImageStorage, derive_uid(scene, "sop:enhanced"));
    put(ds, DCM_Modality, "CT");
    put(ds, DCM_PatientPosition, "HFS");
    put(ds, DCM_BodyPartExamined, phantom::is_head(scene.anatomy) ? "HEAD" : "CHEST");
    put(ds, DCM_FrameOfReferenceUID, derive_uid(scene, "frame-of-reference"));
    put(ds, DCM_PositionReferenceIndicator, "");
    put_enhanced_image(ds, scene, rows, columns, planes.size());
    put_dimensions(ds, scene);
    put_shared_groups(ds, scene, planes.front(), thickness);
    put_per_frame_groups(ds, planes, id.study_date + id.study_time);
    if (ds.putAndInsertUint16Array(DCM_PixelData, pixels.data(),
                                   static_cast<unsigned long>(pixels.size()))
            .bad())
        throw Error(Errc::Internal, "cannot set PixelData");
    save(file, st.syntax, dir / image_file_name("CT", number, 1));
    return {number, "CT", "enhanced", series.description, 1, static_cast<int>(planes.size())};
}

}  // namespace planecast::dicom::detail
