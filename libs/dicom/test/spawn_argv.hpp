// SPDX-License-Identifier: Apache-2.0 — libs/dicom/test/spawn_argv.hpp: run a peer tool (dcm2niix)
// from a test through the one process runner (core::run_process: an argv vector, no shell), its
// output discarded.
#pragma once

#include <string>
#include <vector>

#include "planecast/core/error.hpp"
#include "planecast/core/process.hpp"

namespace planecast::dicom::test {

// Runs args[0] (a path or a name on PATH) with `args`, output discarded; its exit status, or -1
// when it could not be started or did not exit (a signal).
inline int spawn(const std::vector<std::string>& args) {
    try {
        const core::ProcessResult r = core::run_process(core::ProcessSpec{.argv = args});
        return r.signal == 0 && !r.timed_out ? r.exit_code : -1;
    } catch (const planecast::Error&) {
        return -1;
    }
}

}  // namespace planecast::dicom::test
