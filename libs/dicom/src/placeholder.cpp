// SPDX-License-Identifier: Apache-2.0 — placeholder, replaced by the DICOM helpers.
namespace planecast::dicom {}
