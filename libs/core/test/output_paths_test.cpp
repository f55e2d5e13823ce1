// SPDX-License-Identifier: Apache-2.0 — issue 18 points 1, 3, 5 in libs/core: outputs never
// overwrite inputs or each other (resolved paths, symlinks included), outputs of one run are
// committed together, temporary names fit NAME_MAX.
#include <fstream>

#include <gtest/gtest.h>
#include <unistd.h>

#include <planecast/core/atomic_file.hpp>
#include <planecast/core/error.hpp>
#include <planecast/core/output_paths.hpp>

namespace planecast::core {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
    const fs::path d = fs::temp_directory_path() /
                       ("planecast_core_outpaths_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

Errc code_of(const std::vector<fs::path>& in, const std::vector<OutputPath>& out) {
    try {
        check_output_paths(in, out);
    } catch (const Error& e) {
        return e.code();
    }
    return Errc::Internal;  // "no error"
}

TEST(Issue18, P01_OutputPathsRefuseInputsAndEachOther) {
    const fs::path d = fresh_dir("p01");
    fs::create_directories(d / "dicom");
    std::ofstream(d / "dicom" / "s0.dcm") << "x";
    std::ofstream(d / "in.nrrd") << "x";
    fs::create_symlink(d / "in.nrrd", d / "link.nrrd");
    fs::create_symlink(d / "dicom", d / "dlink");
    // A volume input named again as the sidecar, directly and through a symlink or "..".
    EXPECT_EQ(code_of({d / "in.nrrd"}, {{d / "r.nrrd", "--out"}, {d / "in.nrrd", "--sidecar"}}),
              Errc::Usage);
    EXPECT_EQ(code_of({d / "in.nrrd"}, {{d / "link.nrrd", "--out"}}), Errc::Usage);
    EXPECT_EQ(code_of({d / "link.nrrd"}, {{d / "dicom" / ".." / "in.nrrd", "--out"}}), Errc::Usage);
    // A file of an input folder (reached through a symlinked folder) as an output.
    EXPECT_EQ(code_of({d / "dicom"}, {{d / "dlink" / "s0.dcm", "--sidecar"}}), Errc::Usage);
    // Two outputs on one path.
    EXPECT_EQ(code_of({d / "dicom"}, {{d / "v.nrrd", "--out"}, {d / "v.nrrd", "--sidecar"}}),
              Errc::Usage);
    // A file output naming an existing folder; an output folder holding an input.
    EXPECT_EQ(code_of({d / "in.nrrd"}, {{d / "dicom", "--out"}}), Errc::WriteFailed);
    EXPECT_EQ(code_of({d / "dicom" / "s0.dcm"}, {{d / "dicom", "--out", true}}), Errc::Usage);
    // Legitimate runs pass: a new file next to the inputs, a new file inside the input folder.
    EXPECT_NO_THROW(check_output_paths(
        {d / "dicom"}, {{d / "v.nrrd", "--out"}, {d / "v.json", "--sidecar"}, {"", "--unset"}}));
    EXPECT_NO_THROW(check_output_paths({d / "dicom"}, {{d / "dicom" / "new.nrrd", "--out"}}));
    fs::remove_all(d);
}

TEST(Issue18, P03_CommitAllIsAllOrNothing) {
    const fs::path d = fresh_dir("p03");
    fs::create_directories(d / "side.json");  // a folder where the second output should go
    std::ofstream(d / "v.nrrd") << "old";
    {
        AtomicOutput a(d / "v.nrrd"), b(d / "side.json");
        std::ofstream(a.temp_path()) << "new";
        std::ofstream(b.temp_path()) << "{}";
        EXPECT_THROW(AtomicOutput::commit_all({&a, &b}), Error);
    }
    std::ifstream f(d / "v.nrrd");
    std::string text;
    f >> text;
    EXPECT_EQ(text, "old") << "the first output must not appear when the second fails";
    EXPECT_EQ(std::distance(fs::directory_iterator(d), fs::directory_iterator()), 2)
        << "no temporary left";
    {
        AtomicOutput a(d / "v.nrrd"), b(d / "w.json");
        std::ofstream(a.temp_path()) << "new";
        std::ofstream(b.temp_path()) << "{}";
        AtomicOutput::commit_all({&a, nullptr, &b});
    }
    std::ifstream g(d / "v.nrrd");
    g >> text;
    EXPECT_EQ(text, "new");
    EXPECT_TRUE(fs::exists(d / "w.json"));
    EXPECT_EQ(std::distance(fs::directory_iterator(d), fs::directory_iterator()), 3);
    fs::remove_all(d);
}

TEST(Issue18, P05_TemporaryNamesFitNameMax) {
    const fs::path d = fresh_dir("p05");
    const long max = ::pathconf(d.c_str(), _PC_NAME_MAX);
    ASSERT_GT(max, 20);
    for (std::size_t len : {std::size_t(240), std::size_t(max)}) {
        const std::string name = std::string(len - 4, 'a') + ".nrrd";
        const std::string target = name.substr(name.size() - len);
        AtomicOutput out(d / target, ".nrrd");
        EXPECT_LE(out.temp_path().filename().string().size(), static_cast<std::size_t>(max));
        EXPECT_EQ(out.temp_path().extension(), ".nrrd");
        {
            std::ofstream f(out.temp_path());
            f << "x";
            ASSERT_TRUE(f.good()) << "temporary " << out.temp_path() << " could not be created";
        }
        out.commit();
        EXPECT_TRUE(fs::exists(d / target));
        AtomicDirectory dir(d / (target + "d").substr(1));
        dir.commit();
    }
    fs::remove_all(d);
}

}  // namespace
}  // namespace planecast::core
