// SPDX-License-Identifier: Apache-2.0 — testing/dicom/ct_perfusion.hpp: a 4-D CT perfusion
// phantom written with DCMTK (issue 31): a head-sized disc of tissue with an artery, both
// enhancing along gamma-variate curves, as one series of N time points at the same positions,
// files named in shuffled order, the time in AcquisitionTime and TemporalPositionIdentifier.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <dcmtk/dcmdata/dcuid.h>

#include <planecast/core/error.hpp>
#include <planecast/phantom/time_curves.hpp>

namespace planecast::dicom::test {

struct CtPerfusion {
    int size = 64, slices = 16, times = 20;
    double interval_s = 1.5, slice_mm = 5.0;
    double tissue_hu = 30.0, artery_hu = 40.0;
    phantom::GammaVariate artery{4.0, 3.0, 1.2, 400.0};
    phantom::GammaVariate tissue{6.0, 3.0, 2.5, 30.0};

    /// HU of pixel (x, y) at time `t_s`: air, tissue disc, artery disc (radius size/16)
    double hu(int x, int y, double t_s) const {
        const double c = 0.5 * (size - 1), dx = x - c, dy = y - c;
        const double r2 = dx * dx + dy * dy, head = 0.45 * size, vessel = size / 16.0;
        if (r2 > head * head) return -1000.0;
        if (r2 <= vessel * vessel) return artery_hu + artery(t_s);
        return tissue_hu + tissue(t_s);
    }
    /// True when (x, y) is in the artery
    bool in_artery(int x, int y) const {
        const double c = 0.5 * (size - 1), dx = x - c, dy = y - c, vessel = size / 16.0;
        return dx * dx + dy * dy <= vessel * vessel;
    }
};

inline void put(DcmDataset& ds, const DcmTagKey& tag, const std::string& v) {
    if (!ds.putAndInsertString(tag, v.c_str()).good())
        throw Error(Errc::WriteFailed, "ct_perfusion: cannot set a tag to " + v);
}

/// Writes the series into the existing folder `dir`; throws Error{WriteFailed}.
inline void write_ct_perfusion(const std::filesystem::path& dir, const CtPerfusion& p) {
    const int count = p.times * p.slices;
    std::vector<int> names(static_cast<std::size_t>(count));
    for (int i = 0; i < count; ++i) names[static_cast<std::size_t>(i)] = i;
    std::mt19937 rng(2031);
    std::shuffle(names.begin(), names.end(), rng);
    const std::string root = "1.2.826.0.1.3680043.9.7433.31.";
    std::vector<Uint16> px(static_cast<std::size_t>(p.size * p.size));
    for (int t = 0; t < p.times; ++t) {
        const double ts = p.interval_s * t;
        for (int y = 0; y < p.size; ++y)
            for (int x = 0; x < p.size; ++x)
                px[static_cast<std::size_t>(y * p.size + x)] =
                    static_cast<Uint16>(std::lround(p.hu(x, y, ts) + 1024.0));
        for (int k = 0; k < p.slices; ++k) {
            DcmFileFormat ff;
            DcmDataset& ds = *ff.getDataset();
            const int n = t * p.slices + k;
            put(ds, DCM_SOPClassUID, UID_CTImageStorage);
            put(ds, DCM_SOPInstanceUID, root + "3." + std::to_string(n + 1));
            put(ds, DCM_StudyInstanceUID, root + "1");
            put(ds, DCM_SeriesInstanceUID, root + "2");
            put(ds, DCM_FrameOfReferenceUID, root + "4");
            put(ds, DCM_Modality, "CT");
            put(ds, DCM_SeriesNumber, "31");
            put(ds, DCM_InstanceNumber, std::to_string(n + 1));
            put(ds, DCM_SeriesDescription, "perfusion phantom");
            put(ds, DCM_ImageType, "ORIGINAL\\PRIMARY\\AXIAL");
            char tm[32];
            std::snprintf(tm, sizeof tm, "1200%05.2f", 10.0 + ts);
            put(ds, DCM_AcquisitionTime, tm);
            put(ds, DCM_TemporalPositionIdentifier, std::to_string(t + 1));
            put(ds, DCM_NumberOfTemporalPositions, std::to_string(p.times));
            put(ds, DCM_ImageOrientationPatient, "1\\0\\0\\0\\1\\0");
            char ipp[64];
            std::snprintf(ipp, sizeof ipp, "-100\\-100\\%g", p.slice_mm * k);
            put(ds, DCM_ImagePositionPatient, ipp);
            put(ds, DCM_PixelSpacing, "0.5\\0.5");
            put(ds, DCM_SliceThickness, std::to_string(p.slice_mm));
            put(ds, DCM_RescaleSlope, "1");
            put(ds, DCM_RescaleIntercept, "-1024");
            ds.putAndInsertUint16(DCM_Rows, static_cast<Uint16>(p.size));
            ds.putAndInsertUint16(DCM_Columns, static_cast<Uint16>(p.size));
            ds.putAndInsertUint16(DCM_SamplesPerPixel, 1);
            put(ds, DCM_PhotometricInterpretation, "MONOCHROME2");
            ds.putAndInsertUint16(DCM_BitsAllocated, 16);
            ds.putAndInsertUint16(DCM_BitsStored, 12);
            ds.putAndInsertUint16(DCM_HighBit, 11);
            ds.putAndInsertUint16(DCM_PixelRepresentation, 0);
            ds.putAndInsertUint16Array(DCM_PixelData, px.data(),
                                       static_cast<unsigned long>(px.size()));
            char name[32];
            std::snprintf(name, sizeof name, "IM%05d", names[static_cast<std::size_t>(n)]);
            const std::string file = (dir / name).string();
            if (!ff.saveFile(file.c_str(), EXS_LittleEndianExplicit).good())
                throw Error(Errc::WriteFailed, file + ": cannot be written");
        }
    }
}

}  // namespace planecast::dicom::test
