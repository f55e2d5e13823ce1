// SPDX-License-Identifier: Apache-2.0 — libs/phantom/src/anatomy_head.cpp: the anatomical head
// ("head-ct"): scalp, skull tables and diploë, skull base, face, orbits, sinuses, jaws and teeth,
// cervical spine, folded brain, ventricles, falx, calcifications and the circle of Willis.
#include <cmath>
#include <numbers>

#include "anatomy.hpp"

namespace planecast::phantom::anatomy {

using core::Vec3;

namespace {

constexpr double kCortical = 1800.0, kInnerTable = 1700.0, kDiploe = 550.0;
constexpr double kEnamel = 2800.0, kDentin = 1700.0, kPulp = 40.0;
constexpr double kSoft = 40.0, kFat = -95.0, kMuscle = 50.0, kCsf = 8.0;
constexpr double kGrey = 38.0, kWhite = 28.0, kAir = -1000.0, kVessel = 300.0;
constexpr double kBaseZ = -40.0;  // floor of the skull-base plate (mm)

// Everything with z above `z` (a half-space as a large box).
Model::Id above(Model& m, double z) { return m.box({0, 0, z + 500.0}, {500, 500, 500}); }

// A bone: the cortical `outer` shape, then its cancellous `inner` core painted over it.
void shelled(Model& m, Model::Id outer, Model::Id inner, double cortex, double marrow,
             const std::string& name) {
    m.paint(outer, cortex, name + " cortex");
    m.paint(inner, marrow, name + " cancellous");
}

void scalp_and_neck(Model& m) {
    // Skin: cranium, face, nape and neck blended; fat and muscle the same shapes shrunk.
    auto body = [&](double in) {
        const auto cranium = m.ellipsoid({0, 2, 18}, {79 - in, 99 - in, 93 - in});
        const auto face = m.ellipsoid({0, -22, -48}, {68 - in, 82 - in, 62 - in});
        const auto nape = m.ellipsoid({0, 34, -46}, {66 - in, 52 - in, 44 - in});
        const auto neck = m.cylinder({0, 18, -95}, 58 - in, 60 - in, 45 + in);
        return m.blend(m.blend(m.blend(cranium, face, 4.0), nape, 4.0), neck, 4.0);
    };
    const auto skin = body(0.0);
    m.paint(skin, kSoft, "skin");
    // The envelope: the skin's parts united without blends (three nested 4 mm blends lower the
    // distance by at most 3 mm: the slack), the cranial cavity as the core inside it.
    const auto hull = m.unite(
        m.unite(m.ellipsoid({0, 2, 18}, {79, 99, 93}), m.ellipsoid({0, -22, -48}, {68, 82, 62})),
        m.unite(m.ellipsoid({0, 34, -46}, {66, 52, 44}), m.cylinder({0, 18, -95}, 58, 60, 45)));
    m.set_envelope(hull, 3.0, m.ellipsoid({0, 4, 18}, {62, 80, 75}));
    m.paint(body(2.5), kFat, "subcutaneous fat");
    const auto mu_face = m.ellipsoid({0, -18, -50}, {52, 64, 50});
    const auto mu_neck = m.cylinder({0, 20, -95}, 46, 48, 47);
    const auto mu_nape = m.ellipsoid({0, 34, -52}, {54, 36, 34});
    m.paint(m.blend(m.blend(mu_face, mu_neck, 4.0), mu_nape, 4.0), kMuscle, "face and neck muscle");
    m.paint(m.tube({{0, -8, -40}, {0, -6, -70}, {0, -2, -104}}, {9, 8, 8}), kAir, "pharynx");
}

// Vault: outer table, diploë, inner table, each an ellipsoid with its own centre (thickness
// varies: thin temporal squama, thick occiput), cut above the skull-base plate.
void skull(Model& m) {
    const auto occ = m.ellipsoid({0, 38, -34}, {50, 40, 22});  // posterior fossa floor
    const auto vault = m.intersect(m.ellipsoid({0, 2, 20}, {72, 92, 86}), above(m, kBaseZ));
    m.paint(m.blend(vault, occ, 4.0), kCortical, "skull outer table");
    const auto dip = m.intersect(m.ellipsoid({0, 3.5, 19}, {69.5, 88, 83}), above(m, kBaseZ + 3));
    m.paint(m.blend(dip, m.ellipsoid({0, 38, -33}, {47, 37, 19}), 4.0), kDiploe, "diploe");
    const auto inner = m.intersect(m.ellipsoid({0, 4, 18.5}, {68, 86, 81}), above(m, kBaseZ + 6));
    m.paint(m.blend(inner, m.ellipsoid({0, 38, -32}, {45.5, 35.5, 17.5}), 4.0), kInnerTable,
            "skull inner table");
    // Cranial cavity with its anterior, middle and posterior fossae.
    auto cav = m.intersect(m.ellipsoid({0, 4, 18}, {66, 84, 79}), above(m, kBaseZ + 9));
    cav = m.blend(cav, m.ellipsoid({0, 39, -30}, {43.5, 33.5, 15.5}), 4.0);
    for (double s : {-1.0, 1.0})
        cav = m.blend(cav, m.ellipsoid({38 * s, -8, -27}, {20, 26, 10}), 4.0);
    m.paint(cav, kCsf, "cerebrospinal fluid");
    // Frontal sinus in the frontal diploë; mastoid bone with air cells.
    for (double s : {-1.0, 1.0}) {
        m.paint(m.ellipsoid({9 * s, -86, 6}, {8, 4.5, 10}, rotation_zyx(18 * s)), kAir,
                "frontal sinus");
        m.paint(m.ellipsoid({50 * s, 18, -40}, {10, 12, 13}), 1300.0, "mastoid");
        for (int i = 0; i < 9; ++i) {
            const double a = 2.0 * std::numbers::pi * i / 9.0;
            const Vec3 c{(50 + 4 * std::cos(a)) * s, 18 + 6 * std::sin(a),
                         -40 + 7 * std::sin(2 * a)};
            m.paint(m.ellipsoid(c, {2.0 + 0.3 * (i % 3), 2.2, 2.0}), kAir, "mastoid air cell");
        }
    }
    m.paint(m.ellipsoid({0, -18, -36}, {12, 10, 8}), kAir, "sphenoid sinus");
    // Foramen magnum: the medulla passes through the posterior fossa floor.
    m.paint(m.cylinder({0, 30, -52}, 15, 18, 14), 35.0, "foramen magnum (medulla)");
}

void face(Model& m) {
    // Facial skeleton: a cortical block with cancellous core, then the cavities carved in it.
    const auto fb = m.superquadric({0, -52, -45}, {46, 26, 28}, 3.0);
    const auto fi = m.superquadric({0, -52, -45}, {43, 23, 25}, 3.0);
    shelled(m, fb, fi, 1500.0, 450.0, "facial bone");
    for (double s : {-1.0, 1.0}) {
        m.paint(m.ellipsoid({25 * s, -58, -50}, {13, 17, 15}), kAir, "maxillary sinus");
        const auto orbit = m.ellipsoid({30 * s, -61, -19}, {20, 23, 18}, rotation_zyx(-12 * s));
        m.paint(orbit, -80.0, "orbital fat");
        m.paint(m.ellipsoid({30 * s, -66, -20}, {11.5, 11.5, 11.5}), 15.0, "globe");
        m.paint(m.ellipsoid({30 * s, -76.5, -20}, {4.5, 2.0, 4.5}), 120.0, "lens");
        m.paint(
            m.tube({{30 * s, -56, -20}, {22 * s, -42, -19}, {12 * s, -28, -17}, {5 * s, -18, -15}},
                   {2.4, 2.2, 2.0, 1.8}),
            35.0, "optic nerve");
        for (int k = 0; k < 3; ++k)
            m.paint(
                m.ellipsoid({37 * s, -55.0 + 5.0 * k, -20}, {2.2, 10, 3}, rotation_zyx(0, 0, 10)),
                kMuscle, "rectus muscle");
    }
    m.paint(m.superquadric({0, -62, -42}, {11, 18, 18}, 3.0), kAir, "nasal cavity");
    m.paint(m.box({0, -62, -42}, {1.1, 16, 16}), 700.0, "nasal septum");
    for (double s : {-1.0, 1.0}) {
        m.paint(m.ellipsoid({8 * s, -62, -50}, {3, 15, 4}), kSoft, "inferior turbinate");
        m.paint(
            m.tube({{42 * s, -62, -28}, {52 * s, -42, -30}, {55 * s, -18, -32}, {52 * s, 2, -34}},
                   {4.0, 3.5, 3.5, 4.0}),
            1500.0, "zygomatic arch");
    }
}

// One dental arch: `n` teeth on a circle of `radius` about `c` (front half), crowns at cz.
void teeth(Model& m, Vec3 c, double radius, double crown_z, double root_dir, const char* jaw) {
    const int n = 14;
    for (int i = 0; i < n; ++i) {
        const double a = (-78.0 + 156.0 * i / (n - 1)) * std::numbers::pi / 180.0;
        const double size = i < 2 || i >= n - 2 ? 5.0 : (i < 4 || i >= n - 4 ? 4.2 : 3.4);
        const Vec3 p{c.x + radius * std::sin(a), c.y - radius * std::cos(a), crown_z};
        const Vec3 root = p + Vec3{0, 0, root_dir * 10.0};
        m.paint(m.tube({p, root}, {0.55 * size, 0.3 * size}), kDentin, std::string(jaw) + " root");
        m.paint(m.ellipsoid(p, {size, 0.8 * size, 4.0}), kEnamel, std::string(jaw) + " enamel");
        m.paint(m.ellipsoid(p + Vec3{0, 0, root_dir * 1.0}, {0.8 * size, 0.6 * size, 3.0}), kDentin,
                std::string(jaw) + " dentin");
        m.paint(m.tube({p + Vec3{0, 0, root_dir * 1.0}, root}, {0.22 * size, 0.1 * size}), kPulp,
                std::string(jaw) + " pulp");
    }
}

void jaws(Model& m) {
    const auto front = m.box({0, -100, -70}, {80, 60, 40});
    const auto maxilla = m.intersect(m.torus({0, -38, -62}, 30, 8), front);
    shelled(m, maxilla, m.intersect(m.torus({0, -38, -62}, 30, 5.5), front), 1500.0, 500.0,
            "maxilla");
    // Mandible: the body (a half torus) and the rami rising to the skull base.
    auto mand = m.intersect(m.torus({0, -30, -84}, 38, 8, rotation_zyx(0, 0, -8)),
                            m.box({0, -100, -84}, {80, 70, 20}));
    auto mand_in = m.intersect(m.torus({0, -30, -84}, 38, 5.5, rotation_zyx(0, 0, -8)),
                               m.box({0, -100, -84}, {80, 70, 20}));
    for (double s : {-1.0, 1.0}) {
        mand = m.blend(mand, m.box({40 * s, -22, -64}, {4.5, 10, 22}, rotation_zyx(0, 0, -20)), 3);
        mand_in =
            m.blend(mand_in, m.box({40 * s, -22, -64}, {2.5, 8, 20}, rotation_zyx(0, 0, -20)), 3);
    }
    shelled(m, mand, mand_in, 1700.0, 500.0, "mandible");
    teeth(m, {0, -38, 0}, 30, -69, 1.0, "upper");
    teeth(m, {0, -34, 0}, 32, -78.5, -1.0, "lower");
}

void spine(Model& m) {
    // C1 ring, then bodies with cortical shells, discs, arches and the cord.
    m.paint(m.torus({0, 24, -58}, 16, 4.5), 1300.0, "atlas (C1)");
    m.paint(m.tube({{0, 14, -48}, {0, 14, -66}}, {5.5, 5.5}), 1200.0, "dens (C2)");
    for (int i = 0; i < 3; ++i) {
        const double z = -74.0 - 14.0 * i;
        const auto body = m.cylinder({0, 14, z}, 10, 8.5, 5.5);
        shelled(m, body, m.cylinder({0, 14, z}, 8, 6.5, 4.2), 1400.0, 420.0, "vertebral body");
        m.paint(m.cylinder({0, 14, z - 7}, 9.5, 8, 1.5), 90.0, "intervertebral disc");
        m.paint(m.torus({0, 32, z}, 10, 3.5), 1300.0, "vertebral arch");
        m.paint(m.box({0, 48, z - 3}, {2.5, 8, 3}, rotation_zyx(0, 0, 20)), 1200.0,
                "spinous process");
    }
    m.paint(m.tube({{0, 30, -50}, {0, 32, -80}, {0, 32, -110}}, {7, 6.5, 6.5}), 35.0,
            "spinal cord");
}

void brain(Model& m) {
    const auto cavity = m.intersect(m.ellipsoid({0, 4, 18}, {64, 82, 77}), above(m, kBaseZ + 11));
    m.paint(m.fold(cavity, 2.5, 2.5), kGrey, "cortex (grey matter)");
    const auto white = m.ellipsoid({0, 2, 24}, {52, 68, 58});
    m.paint(m.fold(white, 3.0, 2.5), kWhite, "white matter");
    for (double s : {-1.0, 1.0}) {
        m.paint(m.fold(m.ellipsoid({38 * s, -8, -22}, {18, 24, 9}), 1.5, 3.0), kGrey,
                "temporal lobe");
        m.paint(m.ellipsoid({14 * s, 2, 8}, {9, 14, 9}), 36.0, "basal ganglia");
        m.paint(m.tube({{12 * s, -28, 28},
                        {13 * s, -8, 34},
                        {15 * s, 14, 32},
                        {20 * s, 30, 20},
                        {27 * s, 20, 2},
                        {30 * s, 0, -10}},
                       {4.0, 5.0, 5.5, 5.0, 3.0, 2.0}),
                kCsf, "lateral ventricle");
        m.paint(m.ellipsoid({19 * s, 27, 19}, {2.0, 2.0, 2.0}), 250.0, "choroid calcification");
    }
    m.paint(m.fold(m.ellipsoid({0, 42, -28}, {44, 30, 15}), 1.5, 2.5), kGrey, "cerebellum");
    m.paint(m.tube({{0, 16, -6}, {0, 24, -28}, {0, 30, -50}}, {11, 9, 8}), 32.0, "brainstem");
    m.paint(m.ellipsoid({0, 6, 10}, {2.2, 12, 7}), kCsf, "third ventricle");
    m.paint(m.intersect(m.box({0, 4, 50}, {0.9, 80, 42}), m.ellipsoid({0, 4, 18}, {66, 84, 79})),
            50.0, "falx");
    m.paint(m.ellipsoid({0, 22, 12}, {2.5, 2.5, 2.5}), 350.0, "pineal calcification");
}

void vessels(Model& m) {
    for (double s : {-1.0, 1.0}) {
        m.paint(m.tube({{20 * s, 5, -110}, {18 * s, 0, -55}, {15 * s, -2, -30}, {12 * s, -5, -14}},
                       {2.6, 2.5, 2.3, 2.1}),
                kVessel, "internal carotid");
        m.paint(m.tube({{12 * s, -5, -14}, {30 * s, -4, -11}, {45 * s, 0, -4}, {55 * s, 8, 6}},
                       {1.6, 1.5, 1.3, 1.0}),
                kVessel, "middle cerebral");
        m.paint(m.tube({{12 * s, -5, -14},
                        {4 * s, -18, -10},
                        {2.5 * s, -36, 4},
                        {2.5 * s, -45, 30},
                        {2.5 * s, -20, 55}},
                       {1.3, 1.2, 1.1, 1.0, 0.8}),
                kVessel, "anterior cerebral");
        m.paint(m.tube({{0, 12, -16}, {12 * s, 16, -14}, {24 * s, 28, -8}, {26 * s, 48, 0}},
                       {1.4, 1.3, 1.1, 0.9}),
                kVessel, "posterior cerebral");
        m.paint(m.tube({{12 * s, -5, -14}, {12 * s, 5, -15}, {11 * s, 15, -14}}, {0.8, 0.8, 0.8}),
                kVessel, "posterior communicating");
        m.paint(m.tube({{10 * s, 34, -110}, {7 * s, 30, -70}, {0, 24, -44}}, {1.8, 1.7, 1.6}),
                kVessel, "vertebral");
    }
    m.paint(m.tube({{0, 24, -44}, {0, 16, -28}, {0, 12, -16}}, {1.8, 1.8, 1.6}), kVessel,
            "basilar");
    m.paint(m.tube({{-2.5, -36, 4}, {0, -37, 4}, {2.5, -36, 4}}, {0.7, 0.7, 0.7}), kVessel,
            "anterior communicating");
    m.paint(m.tube({{0, -70, 48}, {0, -30, 90}, {0, 30, 92}, {0, 78, 50}, {0, 82, 10}},
                   {2.0, 3.0, 3.5, 4.0, 4.0}),
            kVessel, "superior sagittal sinus");
}

}  // namespace

Model make_head_ct() {
    Model m;
    scalp_and_neck(m);
    skull(m);
    brain(m);
    face(m);
    jaws(m);
    spine(m);
    vessels(m);
    m.finish();
    return m;
}

}  // namespace planecast::phantom::anatomy
