// SPDX-License-Identifier: Apache-2.0 — failure path of PLANECAST_CHECK.
#include <string>

#include <planecast/core/check.hpp>
#include <planecast/core/error.hpp>

namespace planecast::detail {

void check_failed(const char* condition, const char* file, int line) {
    throw Error(Errc::Internal, std::string("check failed: ") + condition + " at " + file + ":" +
                                    std::to_string(line));
}

}  // namespace planecast::detail
