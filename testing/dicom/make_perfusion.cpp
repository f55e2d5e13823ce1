// SPDX-License-Identifier: Apache-2.0 — testing/dicom/make_perfusion.cpp: writes the 4-D CT
// perfusion phantom (ct_perfusion.hpp) for the import benchmark (docs/dicom.md):
// make_perfusion DIR [SIZE=512] [SLICES=16] [TIMES=20].
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>

#include "ct_perfusion.hpp"

int main(int argc, char** argv) {
    if (argc < 2 || std::string(argv[1]) == "--help") {
        std::printf("usage: make_perfusion DIR [SIZE=512] [SLICES=16] [TIMES=20]\n");
        return argc < 2 ? 2 : 0;
    }
    planecast::dicom::test::CtPerfusion p;
    p.size = argc > 2 ? std::atoi(argv[2]) : 512;
    p.slices = argc > 3 ? std::atoi(argv[3]) : 16;
    p.times = argc > 4 ? std::atoi(argv[4]) : 20;
    try {
        std::filesystem::create_directories(argv[1]);
        planecast::dicom::test::write_ct_perfusion(argv[1], p);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "make_perfusion: %s\n", e.what());
        return 6;
    }
    return 0;
}
