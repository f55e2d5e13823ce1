// SPDX-License-Identifier: Apache-2.0 — planecast/dicom/uid.hpp: UIDs made from content (no
// clock, no host), shared by the derived objects and the synthetic-study writer.
#pragma once

#include <string>
#include <string_view>

namespace planecast::dicom {

/// "2.25." followed by the decimal digits of the 128-bit FNV-1a hash of `key` (PS3.5 B.2): the
/// same key always gives the same UID. At most 44 characters.
std::string uid_from_hash(std::string_view key);

}  // namespace planecast::dicom
