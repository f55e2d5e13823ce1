// SPDX-License-Identifier: Apache-2.0 — libs/render/test/span_kernel_test.cpp: the span loads of
// the AVX2 packet kernels (simd.hpp packet_fold_i16, tri_packet_fold_i16; issue 12 point 4). The
// kernels are called directly on an exactly sized int16 buffer (so that an ASan build sees any
// read past its end) with packets built to take the span path (lanes within 16 words of one
// row, up to the last base the buffer allows) and the fallback (lanes on two rows, spread wider,
// one word past that base, inactive lanes): with and without span loads the folded values are
// the same to the bit, and equal to a scalar reference with the same float operations. A render
// whose packets mostly take the span path gives the scalar path's pixels.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "../src/simd.hpp"
#include "test_util.hpp"
#include <gtest/gtest.h>

#include <planecast/render/camera.hpp>

namespace planecast::render::test {
namespace {

#if PLANECAST_RENDER_X86

namespace simd = detail::simd;

// Extents of the raw buffer: x fastest; E_x = 40 so that a row is wider than a span
constexpr int kEx = 40, kEy = 6, kEz = 5, kN = kEx * kEy * kEz;

std::vector<std::int16_t> buffer() {
    std::vector<std::int16_t> v(kN);  // exactly sized: the span guard must keep reads inside
    for (int i = 0; i < kN; ++i)
        v[static_cast<std::size_t>(i)] = static_cast<std::int16_t>((i * 7919) % 4001 - 2000);
    return v;
}

float lerp(float a, float b, float w) { return a + w * (b - a); }
int cell(float x, int cmax) { return std::clamp(static_cast<int>(x), 0, cmax); }

// One lane of a z-family packet (u = x, v = y: x_role 1) or an x_role 2 packet (u = y, v = x)
struct Lane {
    float p0u, du, p0v, dv;
    int klo, khi;
};

simd::PacketParams packet(const Lane (&lanes)[8], int x_role) {
    simd::PacketParams q;
    for (int l = 0; l < 8; ++l) {
        q.p0a[l] = -0.5f, q.inv_da[l] = 0.25f;
        q.p0u[l] = lanes[l].p0u, q.du[l] = lanes[l].du;
        q.p0v[l] = lanes[l].p0v, q.dv[l] = lanes[l].dv;
        q.klo[l] = lanes[l].klo, q.khi[l] = lanes[l].khi;
    }
    q.n = 1, q.st_a = kEx * kEy, q.x_role = x_role;
    q.st_u = x_role == 1 ? 1 : kEx, q.st_v = x_role == 1 ? kEx : 1;
    q.off_u = q.st_u, q.off_v = q.st_v;
    q.cmax_u = x_role == 1 ? kEx - 2 : kEy - 2, q.cmax_v = x_role == 1 ? kEy - 2 : kEx - 2;
    q.n_vox = kN;
    return q;
}

// The scalar crossing value (PlaneLine's, bilinear or eq. 10) and the cell corner b
template <bool kPaper>
float crossing(const std::int16_t* p, const simd::PacketParams& q, int l, int k, int& b) {
    const int j = k * q.n;
    const float tau = (static_cast<float>(j) - q.p0a[l]) * q.inv_da[l];
    const float u = q.p0u[l] + tau * q.du[l], v = q.p0v[l] + tau * q.dv[l];
    const int iu = cell(u, q.cmax_u), iv = cell(v, q.cmax_v);
    const float fu = u - static_cast<float>(iu), fv = v - static_cast<float>(iv);
    b = j * q.st_a + iu * q.st_u + iv * q.st_v;
    const float i0 = p[b], i1 = p[b + q.off_u], i3 = p[b + q.off_v];
    const float i2 = kPaper ? i3 : p[b + q.off_u + q.off_v];
    if constexpr (kPaper) return i0 + fu * (i1 - i0) + fv * (i3 - i0);
    return lerp(lerp(i0, i1, fu), lerp(i3, i2, fu), fv);
}

// The kernel's rule: planes k0 .. k1 whose 8 corners (inactive lanes as copies of their
// neighbour, simd::lane_sources) fit one span below the buffer's guard
int span_planes(const simd::PacketParams& q, int k0, int k1) {
    const std::vector<std::int16_t> v = buffer();
    int src[8], from = -1;
    for (int l = 0; l < 8; ++l)
        if (q.klo[l] <= q.khi[l] && from < 0) from = l;
    for (int l = 0; l < 8; ++l) {
        if (q.klo[l] <= q.khi[l]) from = l;
        src[l] = std::max(from, 0);
    }
    const int far = q.x_role == 1 ? q.off_v : q.off_u;
    const int last = simd::span_last(q.n_vox, far);
    int n = 0;
    for (int k = k0; k <= k1; ++k) {
        int b[8];
        for (int l = 0; l < 8; ++l) crossing<false>(v.data(), q, src[l], k, b[l]);
        const int base = std::min(b[0], b[7]);
        bool fits = base <= last;
        for (int l = 0; l < 8; ++l) fits = fits && b[l] - base >= 0 && b[l] - base <= 15;
        n += fits;
    }
    return n;
}

template <bool kPaper>
void expect_packet(const simd::PacketParams& q, int k0, int k1, const char* what) {
    const std::vector<std::int16_t> v = buffer();
    alignas(32) float span[8], plain[8];
    for (int l = 0; l < 8; ++l) span[l] = plain[l] = -1e30f;
    simd::packet_fold_i16<kPaper, 0, true, 4, true>(v.data(), q, k0, k1, span);
    simd::packet_fold_i16<kPaper, 0, true, 4, false>(v.data(), q, k0, k1, plain);
    for (int l = 0; l < 8; ++l) {
        float m = -1e30f;
        for (int k = std::max(k0, q.klo[l]); k <= std::min(k1, q.khi[l]); ++k) {
            int b = 0;
            const float x = crossing<kPaper>(v.data(), q, l, k, b);
            m = x > m ? x : m;
        }
        EXPECT_EQ(std::memcmp(&span[l], &plain[l], 4), 0)
            << what << " lane " << l << ": " << span[l] << " vs " << plain[l];
        EXPECT_EQ(std::memcmp(&span[l], &m, 4), 0)
            << what << " lane " << l << ": " << span[l] << " vs scalar " << m;
    }
}

template <bool kPaper>
void packet_cases(int x_role) {
    const auto lanes = [](float u0, float du_lane, float v0, float dv_lane, float du, float dv) {
        Lane r[8];
        for (int l = 0; l < 8; ++l)
            r[l] = {u0 + du_lane * static_cast<float>(l),
                    du,
                    v0 + dv_lane * static_cast<float>(l),
                    dv,
                    0,
                    kEz - 1};
        return std::to_array(r);
    };
    const auto make = [&](std::array<Lane, 8> a) {
        Lane r[8];
        std::copy(a.begin(), a.end(), r);
        // x_role 2 swaps the roles: x (the pair axis) is v
        if (x_role == 2)
            for (Lane& l : r) std::swap(l.p0u, l.p0v), std::swap(l.du, l.dv);
        return packet(r, x_role);
    };
    // x positions of the 8 lanes 1.1 voxel apart on one row, drifting slowly: span
    const simd::PacketParams one_row = make(lanes(3.3f, 1.1f, 2.4f, 0.0f, 0.7f, 0.1f));
    EXPECT_EQ(span_planes(one_row, 0, kEz - 1), kEz);
    expect_packet<kPaper>(one_row, 0, kEz - 1, "one row");
    // the same lanes on two rows (v 2.9 .. 3.25): fallback
    const simd::PacketParams two_rows = make(lanes(3.3f, 1.1f, 2.9f, 0.05f, 0.7f, 0.0f));
    EXPECT_EQ(span_planes(two_rows, 0, kEz - 1), 0);
    expect_packet<kPaper>(two_rows, 0, kEz - 1, "two rows");
    // 2.5 voxels apart (17.5 words from lane 0 to 7): fallback
    const simd::PacketParams wide = make(lanes(1.2f, 2.5f, 1.5f, 0.0f, 0.0f, 0.3f));
    EXPECT_EQ(span_planes(wide, 0, kEz - 1), 0);
    expect_packet<kPaper>(wide, 0, kEz - 1, "wide");
    // decreasing x (the camera's row runs against x), still one span
    const simd::PacketParams reversed = make(lanes(20.9f, -1.3f, 3.5f, 0.0f, -0.4f, -0.2f));
    EXPECT_EQ(span_planes(reversed, 0, kEz - 1), kEz);
    expect_packet<kPaper>(reversed, 0, kEz - 1, "reversed");
    // lanes 0, 3 and 7 without knots, lane 5 with one: inactive lanes do not break the span
    simd::PacketParams holes = one_row;
    for (int l : {0, 3, 7}) holes.klo[l] = 1, holes.khi[l] = 0;
    holes.klo[5] = holes.khi[5] = 2;
    EXPECT_EQ(span_planes(holes, 0, kEz - 1), kEz);
    expect_packet<kPaper>(holes, 0, kEz - 1, "holes");
}

TEST(SpanKernel, PacketsGiveTheSameBitsWithAndWithoutSpanLoads) {
    if (!simd::cpu_has_avx2()) GTEST_SKIP() << "no AVX2";
    packet_cases<false>(1);
    packet_cases<true>(1);
    packet_cases<false>(2);
    packet_cases<true>(2);
}

TEST(SpanKernel, TheLastPlanesSpanUpToTheBufferEndAndNoFurther) {
    if (!simd::cpu_has_avx2()) GTEST_SKIP() << "no AVX2";
    // z family, x in the plane (x_role 1); the last plane (k = 4), the last row (y = 4): the
    // span's last word is base + E_x + 16, so base <= N − 17 − E_x (= 1143) still spans
    const int last = simd::span_last(kN, kEx);
    ASSERT_EQ(last, kN - 17 - kEx);
    const int row = (kEz - 1) * kEx * kEy + (kEy - 2) * kEx;
    for (const int x0 : {last - row, last - row + 1, kEx - 10}) {
        Lane r[8];
        for (int l = 0; l < 8; ++l)
            r[l] = {static_cast<float>(x0) + 0.25f + 0.4f * static_cast<float>(l),
                    0.0f,
                    4.5f,
                    0.0f,
                    kEz - 1,
                    kEz - 1};
        const simd::PacketParams q = packet(r, 1);
        const bool spans = x0 + row <= last;
        EXPECT_EQ(span_planes(q, kEz - 1, kEz - 1), spans ? 1 : 0) << "x0 " << x0;
        expect_packet<false>(q, kEz - 1, kEz - 1, spans ? "at the guard" : "past the guard");
        expect_packet<true>(q, kEz - 1, kEz - 1, spans ? "at the guard" : "past the guard");
    }
    // a buffer too small for any span
    Lane r[8];
    for (int l = 0; l < 8; ++l) r[l] = {1.0f, 0.0f, 1.0f, 0.0f, 0, kEz - 1};
    simd::PacketParams q = packet(r, 1);
    q.n_vox = 16 + kEx;
    EXPECT_EQ(simd::span_last(q.n_vox, kEx), -1);
    EXPECT_EQ(span_planes(q, 0, kEz - 1), 0);
    expect_packet<false>(q, 0, kEz - 1, "small buffer");
}

// Trilinear packets: 8 rays, samples at tau = off + s·step
float trilinear(const std::int16_t* p, const simd::TriParams& g, float x, float y, float z) {
    const int i = cell(x, g.cmax[0]), j = cell(y, g.cmax[1]), k = cell(z, g.cmax[2]);
    const float fx = x - static_cast<float>(i), fy = y - static_cast<float>(j);
    const float fz = z - static_cast<float>(k);
    const int b = i + j * g.st1 + k * g.st2;
    const auto v = [&](int o) { return static_cast<float>(p[b + o]); };
    const float c00 = lerp(v(0), v(1), fx), c10 = lerp(v(g.oy), v(g.oy + 1), fx);
    const float c01 = lerp(v(g.oz), v(g.oz + 1), fx);
    const float c11 = lerp(v(g.oz + g.oy), v(g.oz + g.oy + 1), fx);
    return lerp(lerp(c00, c10, fy), lerp(c01, c11, fy), fz);
}

simd::TriPacket tri_packet(float x0, float dx_lane, float y0, float dy_lane, float z0,
                           const float (&d)[3], int count) {
    simd::TriPacket q;
    for (int l = 0; l < 8; ++l) {
        q.p0x[l] = x0 + dx_lane * static_cast<float>(l);
        q.p0y[l] = y0 + dy_lane * static_cast<float>(l), q.p0z[l] = z0;
        q.dx[l] = d[0], q.dy[l] = d[1], q.dz[l] = d[2];
        q.off[l] = 0.1f * static_cast<float>(l % 3);
        q.count[l] = count;
    }
    q.step = 0.37f;
    q.geo.cmax[0] = kEx - 2, q.geo.cmax[1] = kEy - 2, q.geo.cmax[2] = kEz - 2;
    q.geo.st1 = kEx, q.geo.st2 = kEx * kEy, q.geo.oy = kEx, q.geo.oz = kEx * kEy;
    q.n_vox = kN;
    return q;
}

void expect_tri(const simd::TriPacket& q, int s1, const char* what) {
    const std::vector<std::int16_t> v = buffer();
    alignas(32) float span[8], plain[8];
    for (int l = 0; l < 8; ++l) span[l] = plain[l] = 1e30f;
    simd::tri_packet_fold_i16<1, true, true>(v.data(), q, s1, span);  // MinIP
    simd::tri_packet_fold_i16<1, true, false>(v.data(), q, s1, plain);
    for (int l = 0; l < 8; ++l) {
        float m = 1e30f;
        for (int s = 0; s < std::min(s1, q.count[l]); ++s) {
            const float tau = q.off[l] + static_cast<float>(s) * q.step;
            const float x = trilinear(v.data(), q.geo, q.p0x[l] + tau * q.dx[l],
                                      q.p0y[l] + tau * q.dy[l], q.p0z[l] + tau * q.dz[l]);
            m = x < m ? x : m;
        }
        EXPECT_EQ(std::memcmp(&span[l], &plain[l], 4), 0) << what << " lane " << l;
        EXPECT_EQ(std::memcmp(&span[l], &m, 4), 0)
            << what << " lane " << l << ": " << span[l] << " vs scalar " << m;
    }
}

TEST(SpanKernel, TrilinearPacketsGiveTheSameBitsWithAndWithoutSpanLoads) {
    if (!simd::cpu_has_avx2()) GTEST_SKIP() << "no AVX2";
    const float along_z[3] = {0.05f, 0.0f, 1.0f};
    // rays along z, lanes 1.2 voxels apart in x on one y row: span on every sample
    expect_tri(tri_packet(2.2f, 1.2f, 2.5f, 0.0f, 0.0f, along_z, 10), 10, "one row");
    // lanes on two y rows, or 3 voxels apart: fallback
    expect_tri(tri_packet(2.2f, 1.2f, 2.8f, 0.05f, 0.0f, along_z, 10), 10, "two rows");
    expect_tri(tri_packet(0.5f, 3.0f, 2.5f, 0.0f, 0.0f, along_z, 10), 10, "wide");
    // rays along y in the last z cell up to the last y cell: the span's end (base + E_x·E_y +
    // E_x + 16) reaches the buffer's last word at x = 23 and falls back beyond
    const float along_y_x[3] = {0.5f, 1.0f, 0.02f};
    expect_tri(tri_packet(22.5f, 0.3f, 0.0f, 0.0f, 3.6f, along_y_x, 13), 13, "buffer end");
    // lanes without samples (count 0) and short lanes
    simd::TriPacket q = tri_packet(2.2f, 1.2f, 2.5f, 0.0f, 0.0f, along_z, 10);
    q.count[0] = 0, q.count[6] = 0, q.count[3] = 4;
    expect_tri(q, 10, "holes");
}

#endif  // PLANECAST_RENDER_X86

// A render whose packets mostly take the span path (orthographic, no elevation, about one
// voxel per pixel: a packet's lanes on one x-row of each plane) and the scalar path
TEST(SpanKernel, RendersWithSpanPacketsGiveTheScalarPixels) {
    const core::Volume vol = int16_blob({64, 40, 36});
    Renderer r(vol);
    const window::TransferFunction tf = ramp_tf(-1500, 1500, 1.0);
    using K = SamplerKind;
    using F = PlaneFamily;
    using I = PlaneInterp;
    const auto P = Classification::Post;
    const SamplerConfig configs[] = {
        {"trilinear", K::Trilinear},
        {"knots", K::Plane, I::Bilinear, F::Most, false, 1, P, true},
        {"knots_paper", K::Plane, I::Paper, F::Most, false, 1, P, true},
        {"knots_z_stride2", K::Plane, I::Bilinear, F::Z, false, 2, P, true},
        {"crossings", K::Plane, I::Bilinear, F::Most, true},
        {"crossings_paper", K::Plane, I::Paper, F::Most, true}};
    for (const double elevation : {0.0, 7.0}) {
        const Camera cam = patient_view_camera(vol.geometry(), PatientView::Anterior, 3, elevation,
                                               Projection::Orthographic);
        for (const SamplerConfig& c : configs) {
            for (Mode m : {Mode::Mip, Mode::Minip}) {
                RenderSettings s = c.settings(0.41);
                s.width = 61, s.height = 37;
                s.mode = m;
                s.simd = true;
                const RenderResult a = r.render(cam, tf, s);
                s.simd = false;
                const RenderResult b = r.render(cam, tf, s);
                EXPECT_TRUE(same_bits(a, b)) << c.name << " " << to_string(m) << " " << elevation;
                EXPECT_EQ(a.samples, b.samples) << c.name;
            }
        }
    }
}

}  // namespace
}  // namespace planecast::render::test
