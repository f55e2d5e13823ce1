// SPDX-License-Identifier: Apache-2.0 — libs/volume/test/nifti_header_reads_test.cpp: loading a
// .nii / .nii.gz reads its header once on planecast's side (the finite check, the sheared sform,
// the zero-slope rule and the voxels' offset share it): the file's opens, counted by the kernel
// (inotify IN_OPEN), are ITK's own plus three of ours.
#include <cstdint>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <sys/inotify.h>
#include <unistd.h>

#include <planecast/testing/test_dir.hpp>
#include <planecast/volume/volume_io.hpp>

namespace fs = std::filesystem;
using planecast::core::Geometry;
using planecast::core::Volume;

namespace {

// How many times `file` is opened while `f` runs. The closes are watched too: inotify merges
// identical successive events, and an open, close, open... sequence has none.
template <class F>
int opens_of(const fs::path& file, F&& f) {
    const int fd = inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
    if (fd < 0) return -1;
    if (inotify_add_watch(fd, file.c_str(), IN_OPEN | IN_CLOSE) < 0) {
        close(fd);
        return -1;
    }
    f();
    int opens = 0;
    alignas(inotify_event) char buf[4096];
    for (ssize_t n; (n = read(fd, buf, sizeof buf)) > 0;)
        for (char* p = buf; p < buf + n;) {
            const auto* e = reinterpret_cast<const inotify_event*>(p);
            if (e->mask & IN_OPEN) ++opens;
            p += sizeof(inotify_event) + e->len;
        }
    close(fd);
    return opens;
}

}  // namespace

// ITK 5.2 (Debian 12) opens a NIfTI file 7 times while reading it: NiftiImageIO::CanReadFile
// (is_nifti_file: the header-name search, then the read), ImageFileReader's readability check
// and ReadImageInformation (is_nifti_file and nifti_image_read, two each). Ours: the readability
// check, the one header read (nifti_image_read: two) and the voxels: 11. The header read twice
// (the finite check apart from the sform's) was 13.
TEST(NiftiHeader, ReadOnceWhenANiftiVolumeIsLoaded) {
    const fs::path d = planecast::testing::fresh_test_dir("planecast_nifti_header_reads");
    Geometry g;
    g.extent = {6, 5, 4};
    g.spacing = {0.5, 0.6, 0.7};
    g.origin = {-3.0, 2.0, 10.0};
    Volume v = Volume::make_int16(g);
    for (std::size_t n = 0; n < v.size(); ++n) v.int16()[n] = static_cast<std::int16_t>(3 * n);
    for (const char* name : {"v.nii", "v.nii.gz"}) {
        const fs::path file = d / name;
        planecast::volume::write_volume(file, v);
        Volume back;
        const int opens = opens_of(file, [&] { back = planecast::volume::read_volume(file); });
        ASSERT_GE(opens, 0) << "inotify unavailable: cannot count";
        EXPECT_LE(opens, 11) << name << ": opened " << opens << " times";
        EXPECT_GE(opens, 3) << name << ": the count missed planecast's own opens";
        ASSERT_EQ(back.size(), v.size());
        for (std::size_t n = 0; n < v.size(); ++n) ASSERT_EQ(back.int16()[n], v.int16()[n]) << n;
    }
}
