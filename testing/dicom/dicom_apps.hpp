// SPDX-License-Identifier: Apache-2.0 — testing/dicom/dicom_apps.hpp: what the end-to-end tests
// of planecast-scan / planecast-import share: the synthetic DICOM fixtures, the apps run as
// processes, and the apps' paths.
#pragma once

#include <string>

#include "synthetic_fixture.hpp"

#include <planecast/testing/process.hpp>

namespace planecast::dicom::test {

inline const std::string kImport = PLANECAST_IMPORT_EXE;
inline const std::string kScan = PLANECAST_SCAN_EXE;

}  // namespace planecast::dicom::test
