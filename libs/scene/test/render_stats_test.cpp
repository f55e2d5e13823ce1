// SPDX-License-Identifier: Apache-2.0 — libs/scene/test/render_stats_test.cpp: timed renders as
// planecast-render (and the Python module) take them: one warm-up when repeating, each timed
// render's seconds, the last render's image.
#include <gtest/gtest.h>

#include <planecast/core/volume.hpp>
#include <planecast/scene/render_stats.hpp>
#include <planecast/scene/scene.hpp>

namespace planecast::scene {
namespace {

core::Volume ball() {
    core::Geometry g;
    g.extent = {12, 12, 12};
    auto v = core::Volume::make_int16(g);
    for (int k = 0; k < 12; ++k)
        for (int j = 0; j < 12; ++j)
            for (int i = 0; i < 12; ++i) {
                const double r2 =
                    (i - 5.5) * (i - 5.5) + (j - 5.5) * (j - 5.5) + (k - 5.5) * (k - 5.5);
                v.set(i, j, k, r2 < 16.0 ? 1000.0 : -1000.0);
            }
    return v;
}

TEST(TimedRender, RepeatsAndKeepsTheLastImage) {
    const Scene sc = parse_scene(R"({"volume": "v.nrrd", "image": {"width": 16, "height": 16},
                                     "transfer_function": "CT-Bone", "threads": 1})",
                                 "s.json", "/data");
    const core::Volume v = ball();
    render::Renderer renderer(v);
    const render::Camera cam = resolve_camera(sc.camera, v.geometry());
    const render::RenderResult once = renderer.render(cam, sc.tf, sc.settings);
    for (int repeat : {1, 3}) {
        const TimedRender t = timed_render(renderer, cam, sc.tf, sc.settings, repeat);
        ASSERT_EQ(t.seconds_all.size(), static_cast<std::size_t>(repeat));
        EXPECT_EQ(t.seconds_all.back(), t.last.seconds);
        // Each render was timed: a measured, positive and plausible wall time (issue 25: >= 0
        // could not fail, a render that was never timed passed)
        for (double s : t.seconds_all) {
            EXPECT_GT(s, 0.0);
            EXPECT_LT(s, 60.0);
        }
        EXPECT_EQ(t.last.width, 16);
        EXPECT_EQ(t.last.rgba, once.rgba);       // the same view renders the same bytes
        EXPECT_EQ(t.preint_build_seconds, 0.0);  // post-classified: no table is built
    }
    // Pre-integrated: the table is built by the first render of a fresh renderer and its time
    // is reported, with and without the warm-up render
    Scene pre = sc;
    pre.settings.classification = render::Classification::Preintegrated;
    for (int repeat : {1, 3}) {
        render::Renderer fresh(v);
        const TimedRender t = timed_render(fresh, cam, pre.tf, pre.settings, repeat);
        EXPECT_GT(t.preint_build_seconds, 0.0) << "repeat " << repeat;
        EXPECT_LT(t.preint_build_seconds, 60.0);
    }
    bool opaque = false;
    for (std::size_t p = 3; p < once.rgba.size(); p += 4) opaque |= once.rgba[p] > 0.5f;
    EXPECT_TRUE(opaque);  // the ball is in the image
}

}  // namespace
}  // namespace planecast::scene
