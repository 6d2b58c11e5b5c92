// The values of e_i and edot_i that each error method computes
// (state_error.hpp), on the 18-body human in chosen configurations, against
// the paper's equations worked out here with 3x3 matrices
// (support/closed_forms.hpp) rather than the library's quaternion code:
//  - Local Space, eq. (3): relative rotations and rates, the desired rate
//    turned into the measured child frame;
//  - World Space, eq. (4), from the world and from the root (sec. 3.2);
//  - Linear Compensation, eq. (6)-(10): the error against theta' for non-leaf
//    bodies (root included), the World error for leaves, beta scaling both
//    the angle and the rate term, z_i placed with the trajectory's lengths.
// Each test also shows that its data tell the right value from the
// plausible wrong ones (another method's, a frame left out, a term dropped).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "closed_forms.hpp"
#include "control/state_error.hpp"
#include "pdtrack/human.hpp"
#include "test_support.hpp"

namespace pdtrack {
namespace {

using test::exp_rotation;
using test::kinematics;
using test::Kinematics;
using test::log_rotation;
using test::matrix;
using test::max_difference;

constexpr Vec3 ez(0.0, 0.0, 1.0);
constexpr double tol = 1e-11;

// One desired and one measured state of the human, with their kinematics.
struct Case {
  State desired, measured;
  Kinematics d, q;
};

// The desired state is random; the measured one is near it: every joint off
// by up to `joint_error_rad` about a random axis, the root by up to 0.3 rad
// and 5 cm, every rate off by up to 1.5 (rad or m)/s. Errors accumulated
// along a limb stay far from pi, where a rotation vector is ambiguous.
Case make_case(const Model& desired_model, const Model& measured_model, std::mt19937_64& rng,
               double joint_error_rad = 0.3) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto random_rotation = [&](double max_angle) {
    const Vec3 axis = glm::normalize(Vec3(u(rng), u(rng), u(rng)) + Vec3(1e-6));
    return glm::angleAxis(max_angle * (0.3 + 0.7 * std::abs(u(rng))), axis);
  };
  Case c;
  c.desired = test::random_state(desired_model, rng, 0.7, 2.0);
  c.measured = c.desired;
  c.measured.rotation[0] = random_rotation(0.3) * c.desired.rotation[0];
  c.measured.root_position_world_m += 0.05 * Vec3(u(rng), u(rng), u(rng));
  for (size_t i = 1; i < c.measured.rotation.size(); ++i)
    c.measured.rotation[i] = c.desired.rotation[i] * random_rotation(joint_error_rad);
  for (double& v : c.measured.velocity) v += 1.5 * u(rng);
  c.d = kinematics(desired_model, c.desired);
  c.q = kinematics(measured_model, c.measured);
  return c;
}

struct Errors {
  std::vector<double> e, edot;
  Vec3 e_of(int i) const { return block3(e, Model::dof_offset(i)); }
  Vec3 edot_of(int i) const { return block3(edot, Model::dof_offset(i)); }
};

// state_error on the case: the trajectory (for d_i) is built on
// `trajectory_model`, the error measured for `model`.
Errors library_errors(const Model& model, const Model& trajectory_model, const Case& c, ErrorSettings s,
                      std::vector<CompensationTarget>* compensation = nullptr) {
  const Trajectory t(trajectory_model, {c.desired, c.desired, c.desired}, 100.0);
  const TrajectorySample d{&c.desired, {}, c.d.poses, c.d.velocities};
  Measurement m(model);
  m.state = c.measured;
  m.poses = c.q.poses;
  m.velocities = c.q.velocities;
  Errors r{std::vector<double>(static_cast<size_t>(model.dof())), std::vector<double>(static_cast<size_t>(model.dof()))};
  state_error(model, t, d, m, s, r.e, r.edot,
              compensation ? std::span<CompensationTarget>(*compensation) : std::span<CompensationTarget>());
  return r;
}

ErrorSettings settings(ErrorMethod method, ReferenceFrame reference = ReferenceFrame::world, double beta = 1.0) {
  ErrorSettings s;
  s.method = method;
  s.reference = reference;
  s.beta = beta;
  return s;
}

Vec3 joint_rate(const State& s, int i) { return block3(s.velocity, Model::dof_offset(i)); }

// ---- The expected values, from the equations (docs/methods.md) ----

struct Expected {
  Vec3 e, edot;
};

// The root, for Local and World: rotation and rate in the world frame.
Expected root_world_frame(const Case& c) {
  return {log_rotation(c.d.R[0] * glm::transpose(c.q.R[0])), c.d.omega[0] - c.q.omega[0]};
}

// Eq. (3): E = Q_q^T Q_theta (parent_from_body), e = log E, edot = E omega_theta,rel - omega_q,rel.
Expected local_space(const Case& c, int i) {
  const auto u = static_cast<size_t>(i);
  const Mat3 E = glm::transpose(matrix(c.measured.rotation[u])) * matrix(c.desired.rotation[u]);
  return {log_rotation(E), E * joint_rate(c.desired, i) - joint_rate(c.measured, i)};
}

// Eq. (4): e = log(R_q^T R_theta), edot = R_q^T (omega_theta - omega_q), world rates.
Expected world_space(const Case& c, int i) {
  const auto u = static_cast<size_t>(i);
  const Mat3 Rq_T = glm::transpose(c.q.R[u]);
  return {log_rotation(Rq_T * c.d.R[u]), Rq_T * (c.d.omega[u] - c.q.omega[u])};
}

// Sec. 3.2 with l = the root: A = R_root^T R_i, e = log(A_q^T A_theta),
// edot = A_q^T (R_root,theta^T (omega_i - omega_root)_theta - R_root,q^T (omega_i - omega_root)_q).
Expected root_referenced(const Case& c, int i) {
  const auto u = static_cast<size_t>(i);
  const Mat3 A_theta = glm::transpose(c.d.R[0]) * c.d.R[u];
  const Mat3 A_q = glm::transpose(c.q.R[0]) * c.q.R[u];
  const Vec3 rel_theta = glm::transpose(c.d.R[0]) * (c.d.omega[u] - c.d.omega[0]);
  const Vec3 rel_q = glm::transpose(c.q.R[0]) * (c.q.omega[u] - c.q.omega[0]);
  return {log_rotation(glm::transpose(A_q) * A_theta), glm::transpose(A_q) * (rel_theta - rel_q)};
}

// Eq. (6)-(10) for a non-leaf body, with d_i of the trajectory's model:
// z = p_theta + R_theta e_z d_i; R' turns r_theta = R_theta e_z towards
// r_q = z - p_q by beta times their angle; theta' = R' R_theta; the world
// rate error gains beta (z - p_theta) x (v_theta - v_q) / d_i^2.
struct Compensation {
  Vec3 z;
  Mat3 theta_prime;
  Vec3 edot_world;
};
Compensation compensation(const Case& c, int i, double d_i, double beta) {
  const auto u = static_cast<size_t>(i);
  const Vec3 r_theta = c.d.R[u] * ez;
  const Vec3 z = c.d.p[u] + d_i * r_theta;
  const Vec3 r_q = z - c.q.p[u];
  const Vec3 normal = glm::cross(r_theta, r_q);
  const double alpha = std::atan2(glm::length(normal), glm::dot(r_theta, r_q));
  const Mat3 R_prime = exp_rotation(beta * alpha * glm::normalize(normal));
  const Vec3 edot_world =
      (c.d.omega[u] - c.q.omega[u]) + beta * glm::cross(z - c.d.p[u], c.d.v[u] - c.q.v[u]) / (d_i * d_i);
  return {z, R_prime * c.d.R[u], edot_world};
}
Expected linear_compensation(const Case& c, int i, double d_i, double beta) {
  const auto u = static_cast<size_t>(i);
  const Compensation k = compensation(c, i, d_i, beta);
  if (i == 0) return {log_rotation(k.theta_prime * glm::transpose(c.q.R[0])), k.edot_world};  // world frame
  const Mat3 Rq_T = glm::transpose(c.q.R[u]);
  return {log_rotation(Rq_T * k.theta_prime), Rq_T * k.edot_world};  // measured child frame
}

void expect_block(const Vec3& got, const Vec3& want, const char* what, int body, int trial) {
  EXPECT_LT(max_difference(got, want), tol)
      << what << " of body " << body << " (" << human_body_name(body) << "), trial " << trial << ": got (" << got.x
      << ", " << got.y << ", " << got.z << "), want (" << want.x << ", " << want.y << ", " << want.z << ")";
}

// Every method's root block 3..5 is the root's own linear error, in the world frame.
void expect_root_linear(const Errors& r, const Case& c, int trial) {
  expect_block(block3(r.e, 3), c.d.p[0] - c.q.p[0], "linear e", 0, trial);
  expect_block(block3(r.edot, 3), c.d.v[0] - c.q.v[0], "linear edot", 0, trial);
}

class ErrorValues : public ::testing::Test {
 protected:
  Model human = test::default_human();
  std::mt19937_64 rng{77};
};

// ---- Local Space Error ----

TEST_F(ErrorValues, LocalSpaceIsEquation3OnEveryJointAndWorldFrameAtTheRoot) {
  double frame_change = 0, world_gap = 0;
  for (int trial = 0; trial < 10; ++trial) {
    const Case c = make_case(human, human, rng);
    for (ReferenceFrame ref : {ReferenceFrame::world, ReferenceFrame::root}) {  // the reference is World's alone
      const Errors r = library_errors(human, human, c, settings(ErrorMethod::local, ref));
      const Expected root = root_world_frame(c);
      expect_block(r.e_of(0), root.e, "local e", 0, trial);
      expect_block(r.edot_of(0), root.edot, "local edot", 0, trial);
      expect_root_linear(r, c, trial);
      for (int i = 1; i < human.body_count(); ++i) {
        const Expected x = local_space(c, i);
        expect_block(r.e_of(i), x.e, "local e", i, trial);
        expect_block(r.edot_of(i), x.edot, "local edot", i, trial);
        frame_change = std::max(frame_change, glm::length(x.edot - (joint_rate(c.desired, i) - joint_rate(c.measured, i))));
        world_gap = std::max(world_gap, glm::length(x.e - world_space(c, i).e));
      }
    }
  }
  // The data tell Local from its frame-less variant and from World.
  EXPECT_GT(frame_change, 0.5);
  EXPECT_GT(world_gap, 0.5);
}

// Worked by hand: the desired joint is Rz(0.9), the measured Rz(0.3), so
// E = Rz(0.6) and e = (0, 0, 0.6); the desired relative rate (1, 0, 0), in
// the desired child frame, is (cos 0.6, sin 0.6, 0) in the measured one.
TEST_F(ErrorValues, LocalVelocityErrorTurnsTheDesiredRateIntoTheMeasuredChildFrame) {
  State desired = rest_state(human, default_skeleton(default_subject()));
  State measured = desired;
  const int i = right_forearm;
  desired.rotation[i] = glm::angleAxis(0.9, ez);
  measured.rotation[i] = glm::angleAxis(0.3, ez);
  set_block3(desired.velocity, Model::dof_offset(i), Vec3(1.0, 0.0, 0.0));
  set_block3(measured.velocity, Model::dof_offset(i), Vec3(0.2, -0.1, 0.3));
  const Case c{desired, measured, kinematics(human, desired), kinematics(human, measured)};
  const Errors r = library_errors(human, human, c, settings(ErrorMethod::local));
  expect_block(r.e_of(i), Vec3(0.0, 0.0, 0.6), "local e", i, 0);
  expect_block(r.edot_of(i), Vec3(std::cos(0.6) - 0.2, std::sin(0.6) + 0.1, -0.3), "local edot", i, 0);
  for (int b = 0; b < human.body_count(); ++b) {
    if (b == i) continue;
    expect_block(r.e_of(b), Vec3(0.0), "local e", b, 0);
    expect_block(r.edot_of(b), Vec3(0.0), "local edot", b, 0);
  }
}

// ---- World Space Error ----

TEST_F(ErrorValues, WorldSpaceIsEquation4WithTheRootTurnedAndMoving) {
  double local_gap = 0;
  for (int trial = 0; trial < 10; ++trial) {
    const Case c = make_case(human, human, rng);
    ASSERT_GT(glm::length(c.d.omega[0]), 0.5);  // the root turns, and is turned
    ASSERT_GT(glm::length(log_rotation(c.d.R[0])), 0.5);
    const Errors r = library_errors(human, human, c, settings(ErrorMethod::world));
    const Expected root = root_world_frame(c);
    expect_block(r.e_of(0), root.e, "world e", 0, trial);
    expect_block(r.edot_of(0), root.edot, "world edot", 0, trial);
    expect_root_linear(r, c, trial);
    for (int i = 1; i < human.body_count(); ++i) {
      const Expected x = world_space(c, i);
      expect_block(r.e_of(i), x.e, "world e", i, trial);
      expect_block(r.edot_of(i), x.edot, "world edot", i, trial);
      local_gap = std::max(local_gap, glm::length(x.edot - local_space(c, i).edot));
    }
  }
  EXPECT_GT(local_gap, 0.5);
}

TEST_F(ErrorValues, RootReferencedWorldErrorComparesTransformsAndRatesRelativeToTheRoot) {
  double world_gap = 0, no_root_rate_gap = 0;
  for (int trial = 0; trial < 10; ++trial) {
    Case c = make_case(human, human, rng);
    // The desired and measured roots turn at different rates.
    set_block3(c.measured.velocity, 0, joint_rate(c.desired, 0) + Vec3(0.7, -1.1, 0.9));
    c.q = kinematics(human, c.measured);
    const Errors r = library_errors(human, human, c, settings(ErrorMethod::world, ReferenceFrame::root));
    const Expected root = root_world_frame(c);
    expect_block(r.e_of(0), root.e, "root-referenced e", 0, trial);
    expect_block(r.edot_of(0), root.edot, "root-referenced edot", 0, trial);
    expect_root_linear(r, c, trial);
    for (int i = 1; i < human.body_count(); ++i) {
      const Expected x = root_referenced(c, i);
      expect_block(r.e_of(i), x.e, "root-referenced e", i, trial);
      expect_block(r.edot_of(i), x.edot, "root-referenced edot", i, trial);
      world_gap = std::max(world_gap, glm::length(x.e - world_space(c, i).e));
      // The variant that leaves the root's rate in.
      const auto u = static_cast<size_t>(i);
      const Mat3 A_q = glm::transpose(c.q.R[0]) * c.q.R[u];
      const Vec3 without = glm::transpose(A_q) * (glm::transpose(c.d.R[0]) * c.d.omega[u] -
                                                  glm::transpose(c.q.R[0]) * c.q.omega[u]);
      no_root_rate_gap = std::max(no_root_rate_gap, glm::length(x.edot - without));
    }
  }
  EXPECT_GT(world_gap, 0.1);
  EXPECT_GT(no_root_rate_gap, 0.5);
}

// The whole measured character turned by 0.3 rad about its root and spinning
// with an extra (0.4, -0.8, 0.5) rad/s: relative to the root nothing is
// wrong, so every joint's root-referenced error and rate is zero, while the
// World error sees the 0.3 rad turn, and a rate error, at every body.
TEST_F(ErrorValues, RootReferencedErrorIgnoresARigidTurnAndSpinOfTheWholeBody) {
  Case c = make_case(human, human, rng);
  c.measured = c.desired;
  c.measured.rotation[0] = glm::angleAxis(0.3, glm::normalize(Vec3(1, 2, 3))) * c.desired.rotation[0];
  const Vec3 spin(0.4, -0.8, 0.5);
  set_block3(c.measured.velocity, 0, joint_rate(c.desired, 0) + spin);
  c.q = kinematics(human, c.measured);
  const Errors rooted = library_errors(human, human, c, settings(ErrorMethod::world, ReferenceFrame::root));
  const Errors world = library_errors(human, human, c, settings(ErrorMethod::world));
  for (int i = 1; i < human.body_count(); ++i) {
    expect_block(rooted.e_of(i), Vec3(0.0), "root-referenced e", i, 0);
    expect_block(rooted.edot_of(i), Vec3(0.0), "root-referenced edot", i, 0);
    EXPECT_NEAR(glm::length(world.e_of(i)), 0.3, 1e-9) << i;
    EXPECT_GT(glm::length(world.edot_of(i)), 0.1) << i;
  }
}

// ---- Linear Compensation ----

// At x1.1 as the evaluation runs it: the trajectory on the original model
// (its d_i place z_i), the measured bodies and the error on the scaled one.
TEST_F(ErrorValues, LinearCompensationIsTheErrorAgainstThetaPrimeForNonLeafBodies) {
  const Model scaled = test::default_human(1.1);
  double world_gap = 0, scaled_length_gap = 0, flipped_term_gap = 0;
  for (int trial = 0; trial < 10; ++trial) {
    const Case c = make_case(human, scaled, rng);
    for (ReferenceFrame ref : {ReferenceFrame::world, ReferenceFrame::root}) {  // world-referenced as printed
      std::vector<CompensationTarget> comp(18);
      const Errors r = library_errors(scaled, human, c, settings(ErrorMethod::linear_compensation, ref), &comp);
      expect_root_linear(r, c, trial);
      for (int i = 0; i < human.body_count(); ++i) {
        if (human.is_leaf(i)) {  // sec. 3.3: the leaves keep the World error
          const Expected x = world_space(c, i);
          expect_block(r.e_of(i), x.e, "leaf e", i, trial);
          expect_block(r.edot_of(i), x.edot, "leaf edot", i, trial);
          EXPECT_FALSE(comp[static_cast<size_t>(i)].active);
          continue;
        }
        const double d_i = human.body(i).length_m;
        const Expected x = linear_compensation(c, i, d_i, 1.0);
        ASSERT_LT(glm::length(x.e), 3.0);  // clear of pi
        expect_block(r.e_of(i), x.e, "lincomp e", i, trial);
        expect_block(r.edot_of(i), x.edot, "lincomp edot", i, trial);
        // theta' = R_q exp(e) (child frame; the root's e is in the world)
        // has its +z, drawn from the measured origin, through z_i (Fig. 3).
        const auto u = static_cast<size_t>(i);
        const Mat3 theta_prime = i == 0 ? exp_rotation(r.e_of(i)) * c.q.R[0] : c.q.R[u] * exp_rotation(r.e_of(i));
        const Vec3 z = compensation(c, i, d_i, 1.0).z;
        EXPECT_LT(max_difference(theta_prime * ez, glm::normalize(z - c.q.p[u])), 1e-10) << i;
        EXPECT_LT(max_difference(comp[u].target_world_m, z), 1e-12) << i;
        const Expected world = i == 0 ? root_world_frame(c) : world_space(c, i);
        world_gap = std::max(world_gap, glm::length(x.e - world.e));
        scaled_length_gap =
            std::max(scaled_length_gap, glm::length(x.e - linear_compensation(c, i, scaled.body(i).length_m, 1.0).e));
        // Eq. (10)'s term as printed, edot_p x (z - p_theta): the opposite sign.
        const Vec3 term = compensation(c, i, d_i, 1.0).edot_world - (c.d.omega[u] - c.q.omega[u]);
        flipped_term_gap = std::max(flipped_term_gap, 2.0 * glm::length(term));
      }
    }
  }
  EXPECT_GT(world_gap, 0.1);
  EXPECT_GT(scaled_length_gap, 0.005);
  EXPECT_GT(flipped_term_gap, 1.0);
}

// beta scales the compensation angle (eq. 9) and the rate term (eq. 10);
// beta = 0.4 takes the general path (an angle, not the half-way quaternion).
TEST_F(ErrorValues, LinearCompensationBetaScalesTheAngleAndTheRateTerm) {
  double full_gap = 0;
  for (int trial = 0; trial < 10; ++trial) {
    const Case c = make_case(human, human, rng);
    const Errors r = library_errors(human, human, c, settings(ErrorMethod::linear_compensation, ReferenceFrame::world, 0.4));
    expect_root_linear(r, c, trial);
    for (int i = 0; i < human.body_count(); ++i) {
      const Expected x = human.is_leaf(i) ? world_space(c, i) : linear_compensation(c, i, human.body(i).length_m, 0.4);
      expect_block(r.e_of(i), x.e, "lincomp(0.4) e", i, trial);
      expect_block(r.edot_of(i), x.edot, "lincomp(0.4) edot", i, trial);
      if (!human.is_leaf(i))
        full_gap = std::max(full_gap, glm::length(x.edot - linear_compensation(c, i, human.body(i).length_m, 1.0).edot) +
                                          glm::length(x.e - linear_compensation(c, i, human.body(i).length_m, 1.0).e));
    }
  }
  EXPECT_GT(full_gap, 0.1);
}

}  // namespace
}  // namespace pdtrack
