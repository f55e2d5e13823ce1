// SPDX-License-Identifier: Apache-2.0 — libs/dicom/src/write_extras.cpp: the other objects a
// mixed folder holds: a CT localizer image and a Basic Text Structured Report.
#include <algorithm>
#include <cmath>

#include "write_common.hpp"
#include <dcmtk/dcmdata/dctk.h>
#include <dcmtk/dcmsr/dsrdoc.h>

#include <planecast/core/error.hpp>

namespace planecast::dicom::detail {

WrittenSeries write_localizer(const phantom::Scene& scene, const std::filesystem::path& dir) {
    // A coronal image (row +x, column -z) covering the whole declared grid; each pixel is the
    // mean HU along an anterior-posterior line through the field (a crude projection).
    const core::Geometry& g = scene.geometry;
    core::Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    const core::Affine m = g.index_to_patient();
    for (int c = 0; c < 8; ++c) {
        const core::Vec3 p = m.apply({(c & 1) ? double(g.extent[0] - 1) : 0.0,
                                      (c & 2) ? double(g.extent[1] - 1) : 0.0,
                                      (c & 4) ? double(g.extent[2] - 1) : 0.0});
        for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], p[a]);
            hi[a] = std::max(hi[a], p[a]);
        }
    }
    constexpr int kSize = 64, kRaySamples = 32;
    const double spacing = std::max({hi.x - lo.x, hi.z - lo.z, 1.0}) / (kSize - 1);
    const core::Vec3 centre = 0.5 * (lo + hi);
    const double half = 0.5 * (kSize - 1) * spacing;
    const Plane plane = make_plane({centre.x - half, centre.y, centre.z + half}, {1, 0, 0},
                                   {0, 0, -1}, spacing, spacing, kSize, kSize);
    std::vector<std::uint16_t> pixels(kSize * kSize);
    for (int j = 0; j < kSize; ++j)
        for (int i = 0; i < kSize; ++i) {
            const core::Vec3 p = plane.position + plane.row * (i * plane.col_spacing) +
                                 plane.col * (j * plane.row_spacing);
            double sum = 0.0;
            for (int s = 0; s < kRaySamples; ++s) {
                const double y = lo.y + (hi.y - lo.y) * (s + 0.5) / kRaySamples;
                sum += phantom::hu_at(scene.anatomy, {p.x, y, p.z});
            }
            pixels[static_cast<std::size_t>(j) * kSize + i] =
                static_cast<std::uint16_t>(stored_value(scene.storage, sum / kRaySamples) & 0xffff);
        }

    const int number = scene.identity.series_number + 100;
    const SeriesIds series{derive_uid(scene, "series:" + std::to_string(number)), number,
                           "localizer"};
    DcmFileFormat file;
    DcmDataset& ds = *file.getDataset();
    put_common(ds, scene, series, UID_CTImageStorage,
               derive_uid(scene, "sop:" + std::to_string(number) + ":1"));
    put_ct_image(ds, scene, plane, 1, "ORIGINAL\\PRIMARY\\LOCALIZER", spacing, pixels);
    save(file, scene.storage.syntax, dir / image_file_name("CT", number, 1));
    return {number, "CT", "localizer", series.description, 1, 1};
}

WrittenSeries write_report(const phantom::Scene& scene, const std::filesystem::path& dir) {
    const phantom::Identity& id = scene.identity;
    const int number = scene.identity.series_number + 200;
    const std::filesystem::path path = dir / image_file_name("SR", number, 1);
    DSRDocument doc(DSRTypes::DT_BasicTextSR);
    doc.setSpecificCharacterSetType(needs_utf8(id) ? DSRTypes::CS_UTF8 : DSRTypes::CS_Latin1);
    doc.setPatientName(id.patient_name.c_str());
    doc.setPatientID(id.patient_id.c_str());
    doc.setPatientBirthDate(id.birth_date.c_str());
    doc.setPatientSex(id.sex.c_str());
    doc.setStudyDate(id.study_date.c_str());
    doc.setStudyTime(id.study_time.c_str());
    doc.setStudyID(id.study_id.c_str());
    doc.setAccessionNumber(id.accession.c_str());
    doc.setContentDate(id.study_date.c_str());
    doc.setContentTime(id.study_time.c_str());
    doc.setSeriesDescription("phantom report");
    doc.setSeriesNumber(std::to_string(number).c_str());
    doc.setInstanceNumber("1");
    doc.setManufacturer("planecast");
    require(doc.createNewSeriesInStudy(derive_uid(scene, "study").c_str()), path, "SR study");

    // Content: a titled container holding one finding
    DSRDocumentTree& tree = doc.getTree();
    tree.addContentItem(DSRTypes::RT_isRoot, DSRTypes::VT_Container);
    tree.getCurrentContentItem().setConceptName(
        DSRCodedEntryValue("18748-4", "LN", "Diagnostic Imaging Report"));
    tree.addContentItem(DSRTypes::RT_contains, DSRTypes::VT_Text, DSRTypes::AM_belowCurrent);
    tree.getCurrentContentItem().setConceptName(DSRCodedEntryValue("121071", "DCM", "Finding"));
    tree.getCurrentContentItem().setStringValue(std::string("Synthetic ")
                                                    .append(phantom::to_string(scene.anatomy))
                                                    .append(" phantom; no PHI.")
                                                    .c_str());

    DcmFileFormat file;
    DcmDataset& ds = *file.getDataset();
    require(doc.write(ds), path, "SR encoding");
    // DSRDocument draws UIDs and creation times from the clock: replace them from the scene.
    const SeriesIds series{derive_uid(scene, "series:" + std::to_string(number)), number,
                           "phantom report"};
    put(ds, DCM_SeriesInstanceUID, series.uid);
    put(ds, DCM_SOPInstanceUID, derive_uid(scene, "sop:" + std::to_string(number) + ":1"));
    put(ds, DCM_InstanceCreationDate, id.study_date);
    put(ds, DCM_InstanceCreationTime, id.study_time);
    put(ds, DCM_InstitutionName, id.institution);
    save(file, phantom::TransferSyntax::ExplicitLittle, path);
    return {number, "SR", "report", series.description, 1, 0};
}

}  // namespace planecast::dicom::detail
