// The 18-body human: regular numbering, the Hanavan-Kwon solids and masses,
// and the `pdtrack model` command.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "model/solid.hpp"
#include "pdtrack/human.hpp"
#include "dynamics/kinematics.hpp"
#include "test_support.hpp"
#include "math/rotation.hpp"

namespace pdtrack {
namespace {

TEST(Topology, RegularNumberingAndThePapersIndexArrays) {
  const Model m = test::default_human();
  ASSERT_EQ(m.body_count(), 18);
  EXPECT_EQ(m.dof(), 57);
  EXPECT_EQ(m.parent(0), -1);
  for (int i = 1; i < m.body_count(); ++i) EXPECT_LT(m.parent(i), i) << m.body(i).name;
  const std::set<std::string> leaves_expected = {"head", "left_hand", "right_hand", "left_foot", "right_foot"};
  std::set<std::string> leaves;
  for (int i : m.leaves()) leaves.insert(m.body(i).name);
  EXPECT_EQ(leaves, leaves_expected);
  for (int i = 0; i < m.body_count(); ++i) {
    // kappa(i): the path from the root, ending at i, each the parent of the next.
    const auto k = m.supporting_joints(i);
    ASSERT_FALSE(k.empty());
    EXPECT_EQ(k.front(), 0);
    EXPECT_EQ(k.back(), i);
    for (size_t a = 1; a < k.size(); ++a) EXPECT_EQ(m.parent(k[a]), k[a - 1]);
    // mu(i) are the children; nu(i) all j whose kappa(j) contains i, j != i.
    for (int c : m.children(i)) EXPECT_EQ(m.parent(c), i);
    std::set<int> nu(m.supported_joints(i).begin(), m.supported_joints(i).end());
    for (int j = 0; j < m.body_count(); ++j) {
      const auto kj = m.supporting_joints(j);
      const bool supported = j != i && std::find(kj.begin(), kj.end(), i) != kj.end();
      EXPECT_EQ(nu.count(j) == 1, supported) << i << " " << j;
    }
    for (int c : m.children(i)) EXPECT_EQ(nu.count(c), 1u);
    EXPECT_EQ(m.is_leaf(i), m.children(i).empty() && nu.empty());
  }
}

TEST(Topology, BodyFramesPointTheirZAxisAtThePrimaryChild) {
  const Model m = test::default_human();
  for (int i = 0; i < m.body_count(); ++i) {
    if (m.is_leaf(i)) continue;
    const int c = m.primary_child(i);
    const Vec3 o = m.body(c).origin_in_parent_m;
    EXPECT_NEAR(glm::length(o - Vec3(0, 0, m.body(i).length_m)), 0.0, 1e-12) << m.body(i).name;
  }
  EXPECT_EQ(m.body(m.primary_child(pelvis)).name, "abdomen");
  EXPECT_EQ(m.body(m.primary_child(thorax)).name, "head");
}

TEST(Topology, BadTreesAreRefusedWithTheBodyNamed) {
  std::vector<Body> bodies(2);
  bodies[0] = {"root", -1, Vec3(0), 1, 1, Vec3(0), Vec3(1), {}};
  bodies[1] = {"child", 1, Vec3(0), 1, 1, Vec3(0), Vec3(1), {}};  // its own parent: not regular
  try {
    Model m(bodies);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'child'"), std::string::npos) << e.what();
  }
  bodies[1].parent = 0;
  bodies[1].inertia_com_kgm2 = Vec3(1, 1, 3);  // violates the triangle inequality
  EXPECT_THROW(Model{bodies}, std::invalid_argument);
}

// Midpoint-rule integration over each solid's bounding box: an independent
// check of the closed forms (volume, centroid, second moments).
SolidMoments integrate(const Solid& s) {
  const double amax = std::max(s.a0_m, s.a1_m), bmax = std::max(s.b0_m, s.b1_m), L = s.length_m;
  const int n = 160;
  SolidMoments m;
  const double dx = 2 * amax / n, dy = 2 * bmax / n, dz = L / n, dv = dx * dy * dz;
  for (int k = 0; k < n; ++k) {
    const double z = (k + 0.5) * dz, t = z / L;
    for (int j = 0; j < n; ++j) {
      const double y = -bmax + (j + 0.5) * dy;
      for (int i = 0; i < n; ++i) {
        const double x = -amax + (i + 0.5) * dx;
        bool inside = false;
        switch (s.kind) {
          case SolidKind::elliptical_frustum:
          case SolidKind::elliptical_cylinder_cap:
          case SolidKind::elliptical_cylinder_core: {
            const double a = s.a0_m + (s.a1_m - s.a0_m) * t, b = s.b0_m + (s.b1_m - s.b0_m) * t;
            inside = (x * x) / (a * a) + (y * y) / (b * b) <= 1;
            if (s.kind == SolidKind::elliptical_cylinder_cap) inside = inside && x >= s.cut * a;
            if (s.kind == SolidKind::elliptical_cylinder_core) inside = inside && std::abs(x) < s.cut * a;
            break;
          }
          case SolidKind::ellipsoid: {
            const double c = L / 2, zc = z - c;
            inside = x * x / (s.a0_m * s.a0_m) + y * y / (s.b0_m * s.b0_m) + zc * zc / (c * c) <= 1;
            break;
          }
        }
        if (!inside) continue;
        m.volume_m3 += dv;
        m.centroid_m += dv * Vec3(x, y, z);
        m.second_moment_m5 += dv * Vec3(x * x, y * y, z * z);
      }
    }
  }
  m.centroid_m /= m.volume_m3;
  return m;
}

TEST(Solids, ClosedFormsMatchNumericalIntegration) {
  const Model m = test::default_human();
  for (int i = 0; i < m.body_count(); ++i) {
    const Solid& s = m.body(i).solid;
    const SolidMoments exact = solid_moments(s);
    const SolidMoments num = integrate(s);
    const double size = std::max({s.a0_m, s.a1_m, s.b0_m, s.b1_m, s.length_m});
    EXPECT_NEAR(num.volume_m3 / exact.volume_m3, 1.0, 0.01) << m.body(i).name;
    EXPECT_NEAR(glm::length(num.centroid_m - exact.centroid_m) / size, 0.0, 0.005) << m.body(i).name;
    for (int k = 0; k < 3; ++k) {
      const double scale = std::max({exact.second_moment_m5.x, exact.second_moment_m5.y, exact.second_moment_m5.z});
      EXPECT_NEAR(num.second_moment_m5[k] / scale, exact.second_moment_m5[k] / scale, 0.01)
          << m.body(i).name << " axis " << k;
    }
  }
}

TEST(Solids, TruncatedConeMatchesItsTextbookClosedForm) {
  // body-model.md section 3: Izz = 9/(10 pi) m^2/(rho L) (1+mu+...+mu^4)/(1+mu+mu^2)^2.
  Solid s;
  s.a0_m = s.b0_m = 0.05;
  s.a1_m = s.b1_m = 0.035;
  s.length_m = 0.3;
  const double rho = 1070, mu = 0.7;
  const MassProperties p = mass_properties(s, rho);
  const double m = rho * std::numbers::pi * 0.3 * 0.05 * 0.05 * (1 + mu + mu * mu) / 3;
  const double den = (1 + mu + mu * mu) * (1 + mu + mu * mu);
  const double izz = 9 / (10 * std::numbers::pi) * m * m / (rho * 0.3) * (1 + mu + mu * mu + mu * mu * mu + mu * mu * mu * mu) / den;
  const double ixx = izz / 2 + 3.0 / 80 * m * 0.09 * (1 + 4 * mu + 10 * mu * mu + 4 * mu * mu * mu + mu * mu * mu * mu) / den;
  EXPECT_NEAR(p.mass_kg, m, 1e-12 * m);
  EXPECT_NEAR(p.com_m.z, 0.3 * (1 + 2 * mu + 3 * mu * mu) / (4 * (1 + mu + mu * mu)), 1e-12);
  EXPECT_NEAR(p.inertia_com_kgm2.z, izz, 1e-12 * izz);
  EXPECT_NEAR(p.inertia_com_kgm2.x, ixx, 1e-12 * ixx);
}

TEST(Masses, SumToTheSubjectAndMatchPublishedSegmentFractions) {
  const Subject subject = default_subject();
  const Model m = test::default_human();
  EXPECT_NEAR(m.total_mass_kg(), subject.mass_kg, 1e-9);
  // Published fractions of body mass (Dempster via Winter; Clauser 1969;
  // de Leva 1996), from ../shared/docs/body-model.md section 5. Each body
  // must lie within the stated relative tolerance of the nearest source.
  struct Reference {
    const char* body;
    std::vector<double> fractions;
    double tolerance;
  };
  const std::vector<Reference> refs = {
      {"head", {0.081, 0.073, 0.0694}, 0.20},          // includes the neck
      {"left_upper_arm", {0.028, 0.026, 0.0271}, 0.10},
      {"left_forearm", {0.016, 0.016, 0.0162}, 0.15},
      {"left_hand", {0.006, 0.007, 0.0061}, 0.15},
      {"left_thigh", {0.100, 0.103, 0.1416}, 0.10},
      {"left_shank", {0.0465, 0.043, 0.0433}, 0.10},
      {"left_foot", {0.0145, 0.015, 0.0137}, 0.15},
  };
  for (const auto& r : refs) {
    const double f = m.body(m.find(r.body)).mass_kg / subject.mass_kg;
    double best = 1e9;
    for (double x : r.fractions) best = std::min(best, std::abs(f - x) / x);
    std::printf("%-15s fraction %.4f, nearest published within %.1f%%\n", r.body, f, 100 * best);
    EXPECT_LT(best, r.tolerance) << r.body << " fraction " << f;
  }
  // The trunk (pelvis + abdomen + thorax + clavicles) against Dempster 0.497 and Clauser 0.507.
  const double trunk = (m.body(pelvis).mass_kg + m.body(abdomen).mass_kg + m.body(thorax).mass_kg +
                        m.body(left_clavicle).mass_kg + m.body(right_clavicle).mass_kg) /
                       subject.mass_kg;
  EXPECT_NEAR(trunk, 0.50, 0.03);
  // Clavicle split: each takes the lateral cap beyond a/2 of the upper trunk,
  // (pi/3 - sqrt(3)/4)/pi = 19.55%; Dempster's "shoulder" is ~5% of body mass.
  const double upper = m.body(thorax).mass_kg + 2 * m.body(left_clavicle).mass_kg;
  EXPECT_NEAR(m.body(left_clavicle).mass_kg / upper, (std::numbers::pi / 3 - std::sqrt(3.0) / 4) / std::numbers::pi, 1e-12);
  EXPECT_NEAR(m.body(left_clavicle).mass_kg / subject.mass_kg, 0.05, 0.015);
}

TEST(Scale, MultipliesKinematicDimensionsAndKeepsMasses) {
  const Model a = test::default_human(1.0), b = test::default_human(1.1);
  for (int i = 0; i < a.body_count(); ++i) {
    EXPECT_NEAR(b.body(i).length_m, 1.1 * a.body(i).length_m, 1e-12);
    EXPECT_NEAR(glm::length(b.body(i).origin_in_parent_m - 1.1 * a.body(i).origin_in_parent_m), 0, 1e-12);
    EXPECT_NEAR(b.body(i).mass_kg, a.body(i).mass_kg, 1e-12);
  }
  // A longer limb of the same mass turns harder about its transverse axes.
  EXPECT_GT(b.body(left_thigh).inertia_com_kgm2.x, a.body(left_thigh).inertia_com_kgm2.x * 1.1);
}

TEST(Skeleton, RestStateReproducesTheSkeletonsJointPositions) {
  const Subject s = default_subject();
  const Skeleton k = default_skeleton(s);
  const Model m = build_human_model(s, k);
  std::vector<BodyPose> poses(18);
  forward_kinematics(m, rest_state(m, k), poses);
  for (int i = 0; i < 18; ++i) {
    EXPECT_NEAR(glm::length(poses[static_cast<size_t>(i)].origin_world_m - k.rest_origin_world_m[static_cast<size_t>(i)]), 0, 1e-12);
    EXPECT_NEAR(angle_between_rad(poses[static_cast<size_t>(i)].world_from_body, k.rest_world_from_body[static_cast<size_t>(i)]), 0, 1e-9);
  }
  // Feet reach the ground, the head is the top: a standing person ~1.6-1.9 m.
  const double top = poses[head].origin_world_m.z + m.body(head).length_m;
  EXPECT_GT(top, 1.5);
  EXPECT_LT(top, 2.0);
}

#ifdef PDTRACK_CLI
std::string run_cli(const std::string& args, int& status) {
  return test::run_command(std::string(PDTRACK_CLI) + " " + args, status);
}

TEST(Cli, ModelJsonOnTheDefaultSubjectAndScaled) {
  for (const char* scale : {"1.0", "1.1"}) {
    int status = 0;
    const std::string out = run_cli(std::string("model --json --scale ") + scale, status);
    ASSERT_EQ(status, 0) << out;
    const auto j = nlohmann::json::parse(out);
    EXPECT_EQ(j["dof"], 57);
    ASSERT_EQ(j["bodies"].size(), 18u);
    double sum = 0;
    int leaves = 0;
    for (const auto& b : j["bodies"]) {
      EXPECT_TRUE(b.contains("name") && b.contains("parent") && b.contains("length_m"));
      sum += b["mass_kg"].get<double>();
      leaves += b["leaf"].get<bool>() ? 1 : 0;
    }
    EXPECT_NEAR(sum, j["total_mass_kg"].get<double>(), 1e-9);
    EXPECT_EQ(leaves, 5);
    const Model expected = test::default_human(std::stod(scale));
    EXPECT_NEAR(j["bodies"][5]["length_m"].get<double>(), expected.body(5).length_m, 1e-12);
  }
}

TEST(Cli, BadSubjectFileGivesAClearErrorAndNonZeroExit) {
  const std::string path = std::string(PDTRACK_BINARY_DIR) + "/bad_subject.json";
  FILE* f = fopen(path.c_str(), "w");
  fputs("{\"mass_kg\": 80, \"inputs_cm\": [1, 2, 3]}", f);
  fclose(f);
  int status = 0;
  const std::string out = run_cli("model --subject " + path, status);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find("bad_subject.json: field 'inputs_cm': expected 41 numbers, got 3"), std::string::npos) << out;
}
#endif

}  // namespace
}  // namespace pdtrack
