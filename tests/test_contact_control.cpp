// The contact-aware controller's parts: the stance constraint, the
// distribution's NNLS and friction cones (docs/contacts.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "control/contact_distribution.hpp"
#include "control/measurement.hpp"
#include "control/stance_constraint.hpp"
#include "dynamics/kinematics.hpp"
#include "math/nnls.hpp"
#include "math/rotation.hpp"
#include "pdtrack/human.hpp"
#include "pdtrack/tracker.hpp"
#include "synthetic_motion.hpp"
#include "tracker/contact_model.hpp"
#include "test_support.hpp"

namespace pdtrack {
namespace {

// The state reached from s after time t with constant acceleration qdd
// (second order: position by qd t + qdd t^2 / 2, velocity by qd + qdd t).
State advanced(const Model& model, const State& s, std::span<const double> qdd, double t) {
  State out = s;
  const std::span<const double> qd(s.velocity);
  auto step = [&](int o) { return t * block3(qd, o) + 0.5 * t * t * block3(qdd, o); };
  out.rotation[0] = quat_from_rotation_vector(step(0)) * s.rotation[0];
  out.root_position_world_m += step(3);
  for (int i = 1; i < model.body_count(); ++i)
    out.rotation[static_cast<size_t>(i)] = s.rotation[static_cast<size_t>(i)] * quat_from_rotation_vector(step(Model::dof_offset(i)));
  for (size_t k = 0; k < out.velocity.size(); ++k) out.velocity[k] += t * qdd[k];
  return out;
}

// A body's world angular and origin accelerations under qdd, by central differences.
Vec3 numeric_point_acceleration(const Model& model, const State& s, std::span<const double> qdd, int body,
                                const Vec3& point_world_m) {
  const double h = 1e-5;
  std::vector<BodyPose> poses(static_cast<size_t>(model.body_count()));
  std::vector<BodyVelocity> v(poses.size());
  forward_kinematics(model, s, poses);
  const Vec3 local = glm::conjugate(poses[static_cast<size_t>(body)].world_from_body) *
                     (point_world_m - poses[static_cast<size_t>(body)].origin_world_m);
  auto velocity_at = [&](double t) {
    const State x = advanced(model, s, qdd, t);
    forward_kinematics(model, x, poses);
    body_velocities(model, x, poses, v);
    const BodyPose& p = poses[static_cast<size_t>(body)];
    return v[static_cast<size_t>(body)].origin_velocity_world + glm::cross(v[static_cast<size_t>(body)].omega_world, p.world_from_body * local);
  };
  return (velocity_at(h) - velocity_at(-h)) / (2 * h);
}

TEST(StanceConstraint, ContactPointsComeToRestWhateverTheCommandedAccelerations) {
  const Model model = test::default_human();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  double worst = 0;
  for (int trial = 0; trial < 20; ++trial) {
    Measurement m(model);
    m.state = test::random_state(model, rng, 0.6, 2.0);
    // A bent knee and elbow: with a straight one no joint moves the ankle
    // (the wrist) along the limb, and the damped least squares leaves that part.
    for (int joint : {int(left_shank), int(right_forearm)})
      m.state.rotation[static_cast<size_t>(joint)] =
          quat_from_rotation_vector(Vec3(0.7, 0.0, 0.0)) * m.state.rotation[static_cast<size_t>(joint)];
    forward_kinematics(model, m.state, m.poses);
    body_velocities(model, m.state, m.poses, m.velocities);
    std::vector<double> qdd = test::random_vector(model.dof(), rng, 20.0);
    const std::vector<double> commanded = qdd;
    // Three points under the left foot's sole, one on the right hand.
    std::vector<PlannedContact> contacts;
    for (int k = 0; k < 3; ++k)
      contacts.push_back({left_foot, world_point(m.poses[left_foot], Vec3(u(rng), 0.05, 0.1 * k)), Vec3(0, 0, 1), 0.8, Vec3(0.0)});
    contacts.push_back({right_hand, world_point(m.poses[right_hand], Vec3(0, 0, 0.08)), Vec3(0, 0, 1), 0.8, Vec3(0.0)});
    constexpr double damping = 20.0;
    constrain_contact_accelerations(model, m, contacts, damping, qdd);
    for (const PlannedContact& c : contacts) {
      const BodyPose& p = m.poses[static_cast<size_t>(c.body)];
      const BodyVelocity& v = m.velocities[static_cast<size_t>(c.body)];
      const Vec3 velocity = v.origin_velocity_world + glm::cross(v.omega_world, c.point_world_m - p.origin_world_m);
      const Vec3 a = numeric_point_acceleration(model, m.state, qdd, c.body, c.point_world_m);
      const Vec3 lever = c.point_world_m - p.origin_world_m;
      const Vec3 wanted = -damping * velocity + glm::cross(v.omega_world, glm::cross(v.omega_world, lever));
      worst = std::max(worst, glm::length(a - wanted));
    }
    // Only the contact bodies' chains changed: the root and the other limbs keep their commands.
    for (int i : {0, int(right_foot), int(right_thigh), int(head), int(left_hand)})
      for (int k = 0; k < (i == 0 ? 6 : 3); ++k) {
        const auto idx = static_cast<size_t>(Model::dof_offset(i) + k);
        EXPECT_EQ(qdd[idx], commanded[idx]) << "body " << i;
      }
  }
  std::printf("worst |a - a_wanted| over the contact points: %.3g m/s^2\n", worst);
  EXPECT_LT(worst, 6e-3);  // measured 2.8e-3: the damping mu and the differences' h
}

// The NNLS against its optimality conditions on random problems: x >= 0,
// the gradient zero where x > 0 and non-negative where x = 0.
TEST(Nnls, SolutionsMeetTheKktConditions) {
  std::mt19937_64 rng(9);
  std::normal_distribution<double> g(0.0, 1.0);
  NnlsWorkspace w(40);
  for (int trial = 0; trial < 200; ++trial) {
    const int m = 1 + trial % 6, n = 1 + trial % 40;
    std::vector<double> A(static_cast<size_t>(m * n)), b(static_cast<size_t>(m)), x(static_cast<size_t>(n));
    for (double& a : A) a = g(rng);
    for (double& v : b) v = 3 * g(rng);
    const double eps = 1e-3;
    ASSERT_GT(nnls_regularized(A, m, n, b, eps, x, w), 0);
    std::vector<double> r(b.size());
    for (int i = 0; i < m; ++i) {
      r[static_cast<size_t>(i)] = -b[static_cast<size_t>(i)];
      for (int j = 0; j < n; ++j) r[static_cast<size_t>(i)] += A[static_cast<size_t>(m * j + i)] * x[static_cast<size_t>(j)];
    }
    for (int j = 0; j < n; ++j) {
      double grad = eps * x[static_cast<size_t>(j)];
      for (int i = 0; i < m; ++i) grad += A[static_cast<size_t>(m * j + i)] * r[static_cast<size_t>(i)];
      EXPECT_GE(x[static_cast<size_t>(j)], 0.0);
      if (x[static_cast<size_t>(j)] > 0) EXPECT_NEAR(grad, 0.0, 1e-8) << trial << " " << j;
      else EXPECT_GE(grad, -1e-8) << trial << " " << j;
    }
  }
}

// Four contact points under two feet: the weight of a still body is
// supplied exactly, every force inside its (pyramid) cone, none pulling.
TEST(ContactDistribution, SuppliesAFeasibleWrenchInsideTheConesAndLeavesTheRestAsResidual) {
  ContactDistributionWorkspace w(8);
  auto contact = [](int body, Vec3 p) { return PlannedContact{body, p, Vec3(0, 0, 1), 0.8, Vec3(0.0)}; };
  std::vector<PlannedContact> c = {contact(14, Vec3(-0.1, -0.05, 0)), contact(14, Vec3(-0.1, 0.15, 0)),
                                   contact(17, Vec3(0.1, -0.05, 0)), contact(17, Vec3(0.1, 0.15, 0))};
  const Vec3 root(0.0, 0.05, 1.0);
  const Vec3 weight(0.0, 0.0, 785.0);  // 80 kg, standing over the support
  DistributionResult r = distribute_root_wrench(c, root, Vec3(0.0), weight, 1e-3, ConeCut{}, w);
  // Exact but for the regularisation's pull towards small forces (eps |lambda|: 0.05 N measured).
  EXPECT_LT(glm::length(r.residual_force_n), 0.1);
  EXPECT_LT(glm::length(r.residual_moment_nm), 0.1);
  EXPECT_GT(r.iterations, 0);
  for (const PlannedContact& p : c) {
    EXPECT_GE(p.force_world_n.z, 0.0);
    // The pyramid is inscribed in the cone: |f_t| <= mu f_n.
    EXPECT_LE(std::hypot(p.force_world_n.x, p.force_world_n.y), 0.8 * p.force_world_n.z + 1e-9);
    EXPECT_GT(p.force_world_n.z, 100.0);  // the load is spread, no point idle
  }
  // A pull (the root needs the body lifted down) cannot be supplied: all residual.
  r = distribute_root_wrench(c, root, Vec3(0.0), -weight, 1e-3, ConeCut{}, w);
  for (const PlannedContact& p : c) EXPECT_EQ(p.force_world_n, Vec3(0.0));
  EXPECT_NEAR(r.residual_force_n.z, -785.0, 1e-9);
  // A sideways push beyond the friction: what the cones allow (least
  // squares may press down harder than the weight to get more friction), the rest residual.
  r = distribute_root_wrench(c, root, Vec3(0.0), Vec3(2000.0, 0.0, 785.0), 1e-3, ConeCut{}, w);
  EXPECT_GT(r.residual_force_n.x, 500.0);
  EXPECT_LE(std::abs(r.total_force_n.x), 0.8 * r.total_force_n.z + 1e-6);
  for (const PlannedContact& p : c) EXPECT_LE(std::abs(p.force_world_n.x), 0.8 * p.force_world_n.z + 1e-9);
  // No contact: nothing planned, everything residual.
  r = distribute_root_wrench({}, root, Vec3(1.0, 2.0, 3.0), weight, 1e-3, ConeCut{}, w);
  EXPECT_EQ(r.residual_force_n, weight);
  EXPECT_EQ(r.residual_moment_nm, Vec3(1.0, 2.0, 3.0));
}

}  // namespace
}  // namespace pdtrack

namespace pdtrack {
namespace {

TrackerSettings aware_settings(bool aware) {
  TrackerSettings s;
  s.contact.aware = aware;
  return s;
}

// Bullet's contact solver run to convergence: 100 iterations (Bullet's
// default is 10; pybullet's 50). With fewer the solver, which starts every
// multibody contact from zero, delivers a landing body's load only in part,
// and the ankle torque planned for the whole of it turns a 1.3 kg foot over
// (docs/contact-control.md, "Standing: the contact solver"): a foot passes
// 45 degrees on all 8 clip lengths of StandingOnClipsOfEveryLength at 10
// iterations, on 3 at 50, on none at 100.
ContactSolverSettings converged() {
  ContactSolverSettings s;
  s.iterations = 100;
  return s;
}

// A motion prepared in contact mode, a world with the ground at its fitted
// floor and the given contact solver, and a tracker on it (contact-aware or
// the paper's).
struct OnTheGround {
  std::shared_ptr<const TrackedMotion> prepared;
  PhysicsWorld world;
  Tracker tracker;

  OnTheGround(const RetargetedMotion& motion, bool aware, const ContactSolverSettings& solver = {})
      : prepared(prepare_motion(motion, test::contact_options())),
        tracker(grounded(world, *prepared, solver), prepared, aware_settings(aware)) {}

 private:
  // The ground goes in before the tracker places the character.
  static PhysicsWorld& grounded(PhysicsWorld& world, const TrackedMotion& motion, const ContactSolverSettings& solver) {
    world.set_ground(ground_on(motion.floor()));
    world.set_contact_solver(solver);
    return world;
  }
};

// The mean residual root force over ticks [from, to) of a still pose on the
// ground, as a fraction of the body weight.
double standing_residual(bool aware, const ContactSolverSettings& solver, std::vector<PlannedContact>* planned = nullptr) {
  OnTheGround g(test::still_motion(3.0), aware, solver);
  Tracker& tracker = g.tracker;
  PhysicsWorld& world = g.world;
  const double weight = tracker.simulated_model().total_mass_kg() * 9.81;
  double sum = 0;
  int n = 0;
  for (int k = 0; k < 290; ++k) {
    world.step();
    if (planned) planned->insert(planned->end(), tracker.planned_contacts().begin(), tracker.planned_contacts().end());
    if (k < 50) continue;  // the feet settle onto the ground
    sum += glm::length(tracker.root_wrench().force_n) / weight;
    ++n;
  }
  EXPECT_EQ(tracker.status().divergence_events, 0);
  return sum / n;
}

TEST(ContactAware, TheGroundCarriesAStandingCharacterNotTheRoot) {
  std::vector<PlannedContact> planned;
  const double aware = standing_residual(true, converged(), &planned), unaware = standing_residual(false, converged());
  std::printf("standing: residual root force %.3f%% of body weight contact-aware, %.1f%% unaware\n", 100 * aware,
              100 * unaware);
  // Measured 0.013%: the ground carries all but 0.1 N. With Bullet's 10
  // iterations the solver delivers the plan only in part: 1.3-3.3% by clip
  // length (StandingOnClipsOfEveryLength, docs/contact-control.md). Planned
  // at the sole's corners or through the ankles, with backward-difference
  // velocities, or with Bullet's one point per step, it was 40-85%; with
  // the stance's rest in exactly one tick the load swings between the feet
  // (0.28%).
  EXPECT_LT(aware, 0.0003);
  EXPECT_NEAR(unaware, 1.0, 0.02);  // measured 100.0%: the root carries the whole weight
  ASSERT_FALSE(planned.empty());
  for (const PlannedContact& c : planned) {
    EXPECT_TRUE(c.body == left_foot || c.body == right_foot) << c.body;
    const double normal = glm::dot(c.force_world_n, c.normal_world);
    EXPECT_GE(normal, 0.0);  // never pulls
    EXPECT_LE(glm::length(c.force_world_n - normal * c.normal_world), c.friction * normal + 1e-9);  // inside the cone
  }
}

// The desired left foot is lifted (the hip flexed 25 degrees): it never gets
// a planned force, while the right one carries the body.
TEST(ContactAware, AFootInTheAirGetsNoPlannedForce) {
  RetargetedMotion motion = test::still_motion(2.0);
  for (State& s : motion.frames)
    s.rotation[left_thigh] = s.rotation[left_thigh] * quat_from_rotation_vector(Vec3(0.44, 0.0, 0.0));
  OnTheGround g(motion, true);
  Tracker& tracker = g.tracker;
  PhysicsWorld& world = g.world;
  int right = 0;
  for (int k = 0; k < 190; ++k) {
    world.step();
    for (const PlannedContact& c : tracker.planned_contacts()) {
      EXPECT_NE(c.body, left_foot) << "tick " << k;
      right += c.body == right_foot;
    }
  }
  EXPECT_GT(right, 0);
  EXPECT_EQ(tracker.status().divergence_events, 0);
}

// Forces are planned only where the feet touch now: at the bodies' poses
// when the plan is made, not where the last collision detection found the
// points (before the last step moved the feet). A standing character
// lifted 3 mm just before the plan (a clear-forces callback runs before the
// tracker's) still has the manifold's points, at their detected distance of
// about 0.1 mm, and gets no planned force; planning at them (the manifold's
// own distances) asks the ground for forces it cannot deliver.
TEST(ContactAware, AFootLiftedOffSinceTheLastCollisionDetectionGetsNoForce) {
  OnTheGround g(test::still_motion(2.0), true, converged());
  Tracker& tracker = g.tracker;
  PhysicsWorld& world = g.world;
  for (int k = 0; k < 60; ++k) world.step();
  ASSERT_FALSE(tracker.planned_contacts().empty());  // standing: both feet planned
  const Vec3 up = g.prepared->floor().normal_world;
  bool lift = true;
  world.pre_tick().add(
      [&](double) {
        if (!lift) return;
        lift = false;
        State s = State::zero(tracker.simulated_model());
        tracker.character().read_state(s);
        s.root_position_world_m += 3e-3 * up;
        tracker.character().set_state(s);
      },
      TickPhase::clear_forces);
  world.step();
  EXPECT_TRUE(tracker.planned_contacts().empty()) << tracker.planned_contacts().size() << " points planned";
  for (int k = 0; k < 60; ++k) world.step();  // it lands again and stands
  EXPECT_FALSE(tracker.planned_contacts().empty());
  EXPECT_EQ(tracker.status().divergence_events, 0);
}

// A contact control the plan cannot use is refused by name, and the old
// settings stay.
TEST(ContactAware, BadContactSettingsAreRefusedAndKeepTheOldOnes) {
  PhysicsWorld world;
  Tracker tracker(world, test::still_motion(0.5));
  auto refused = [&](auto change) {
    TrackerSettings s = tracker.settings();
    change(s.contact);
    try {
      tracker.set_settings(s);
      ADD_FAILURE() << "accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("touching_m"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("min_sink_fraction < 1"), std::string::npos) << e.what();
    }
    EXPECT_EQ(tracker.settings().contact.touching_m, ContactControl{}.touching_m);
    EXPECT_EQ(tracker.settings().contact.min_sink_fraction, ContactControl{}.min_sink_fraction);
  };
  refused([](ContactControl& c) { c.touching_m = -1e-4; });
  refused([](ContactControl& c) { c.touching_m = std::nan(""); });
  refused([](ContactControl& c) { c.stance_rest_ticks = 0.5; });
  refused([](ContactControl& c) { c.regularization = 0.0; });
  refused([](ContactControl& c) { c.regularization = std::numeric_limits<double>::infinity(); });
  // At 1 every edge whose friction lifts its point loses all of it, past 1
  // its coefficient turns negative (the edge's friction points the other
  // way); NaN is no fraction.
  refused([](ContactControl& c) { c.min_sink_fraction = 1.0; });
  refused([](ContactControl& c) { c.min_sink_fraction = std::nan(""); });
  // Negative is allowed: off.
  TrackerSettings off = tracker.settings();
  off.contact.min_sink_fraction = -1.0;
  EXPECT_NO_THROW(tracker.set_settings(off));
}

TEST(ContactAware, RerunsAreBitIdentical) {
  const RetargetedMotion motion = test::synthetic_motion(2.0, 0.3);
  auto run = [&] {
    OnTheGround g(motion, true);
    std::vector<double> out;
    for (int k = 0; k < 150; ++k) {
      g.world.step();
      const auto tau = g.tracker.last_torques();
      out.insert(out.end(), tau.begin(), tau.end());
    }
    return out;
  };
  EXPECT_EQ(run(), run());
}

}  // namespace
}  // namespace pdtrack

namespace pdtrack {
namespace {

// A minute of standing, contact-aware: the character's kinetic energy
// (translational, of each body's centre of mass, from the poses'
// differences over a tick) does not grow from the first ten seconds to the
// last, and the character comes to rest as the contact-unaware one does
// (with the solver converged, measured 1.4e-8 J over the first ten seconds,
// 2.0e-16 J over the last, 2.6e-6 J at worst; with the stance's rest in
// exactly one tick the load swung between the feet, 2.8e-3 J and 1.2 J;
// with Bullet's 10 iterations and a foot turned over (an earlier design),
// 0.77 J and 195 J; through the ankles 2.25 J with 112 J peaks:
// docs/contact-control.md).
TEST(ContactAware, AMinuteOfStandingInjectsNoEnergy) {
  OnTheGround g(test::still_motion(60.0), true, converged());
  Tracker& tracker = g.tracker;
  PhysicsWorld& world = g.world;
  const Model& model = tracker.simulated_model();
  const auto bodies = static_cast<size_t>(model.body_count());
  std::vector<BodyPose> last(bodies), now(bodies);
  world.step();
  tracker.read_poses(last);
  const int ticks = 6000, window = 1000;
  double first = 0, final = 0, worst = 0;
  for (int k = 1; k < ticks; ++k) {
    world.step();
    tracker.read_poses(now);
    double kinetic_j = 0;
    for (size_t i = 0; i < bodies; ++i) {
      const Vec3 c_now = world_point(now[i], model.body(static_cast<int>(i)).com_m);
      const Vec3 c_last = world_point(last[i], model.body(static_cast<int>(i)).com_m);
      const Vec3 v = (c_now - c_last) / world.tick_s();
      kinetic_j += 0.5 * model.body(static_cast<int>(i)).mass_kg * glm::dot(v, v);
    }
    std::swap(last, now);
    if (k >= 100) worst = std::max(worst, kinetic_j);  // after the feet settle
    if (k < window + 100 && k >= 100) first += kinetic_j / window;
    if (k >= ticks - window) final += kinetic_j / window;
  }
  std::printf("standing a minute, contact-aware: kinetic energy mean %.3g J (first 10 s) %.3g J (last 10 s), max %.3g J\n",
              first, final, worst);
  EXPECT_EQ(tracker.status().divergence_events, 0);
  EXPECT_LT(final, 1e-14);
  EXPECT_LT(final, 1.5 * first);
  EXPECT_LT(first, 3e-8);
  EXPECT_LT(worst, 5e-6);
}


// Standing still on clips of different lengths (the same frames; only the
// floor fit's sums differ, in their last bits). With the solver converged
// (100 iterations) every length stands on flat feet with the root carrying
// almost nothing (measured 0.013-0.020% on each). With Bullet's 10
// iterations the plan is delivered in part: the root carries 1.3-3.3%, no
// foot passes 45 degrees (measured at the defaults; the outcome there is
// sensitive: a stance rest of 1.3 ticks turns a foot over on one length,
// and before the contact points were read at the current poses every
// length had a foot past 45 degrees at its landing, docs/contact-control.md,
// "Standing: the contact solver"). PDTRACK_CONTACT_VERBOSE=1 prints each
// run (the docs' table).
TEST(ContactAware, StandingOnClipsOfEveryLength) {
  for (const int iterations : {ContactSolverSettings{}.iterations, converged().iterations}) {
    ContactSolverSettings solver;
    solver.iterations = iterations;
    for (const double clip_s : {3.0, 4.0, 5.0, 11.0, 16.0, 21.0, 31.0, 61.0}) {
      OnTheGround g(test::still_motion(clip_s), true, solver);
      const auto& shapes = g.prepared->contact_model()->geometry;
      const double weight = g.tracker.simulated_model().total_mass_kg() * 9.81;
      std::vector<BodyPose> poses(18);
      int first_over_45[2] = {-1, -1};
      double tilt_deg[2] = {0.0, 0.0}, sum = 0.0;
      int n = 0;
      const int ticks = static_cast<int>(std::lround((clip_s - 1.0) * 100.0));
      for (int k = 0; k < ticks; ++k) {
        g.world.step();
        for (const PlannedContact& c : g.tracker.planned_contacts())
          ASSERT_GE(glm::dot(c.force_world_n, c.normal_world), 0.0);
        g.tracker.read_poses(poses);
        for (int f = 0; f < 2; ++f) {
          const int foot = f == 0 ? left_foot : right_foot;
          const Vec3 sole = poses[static_cast<size_t>(foot)].world_from_body * shapes[static_cast<size_t>(foot)].sole_down;
          tilt_deg[f] = glm::degrees(std::acos(std::clamp(-sole.z, -1.0, 1.0)));
          if (tilt_deg[f] > 45.0 && first_over_45[f] < 0) first_over_45[f] = k;
        }
        if (k >= 50) sum += glm::length(g.tracker.root_wrench().force_n) / weight, ++n;
      }
      EXPECT_EQ(g.tracker.status().divergence_events, 0) << clip_s;
      EXPECT_LT(sum / n, iterations == converged().iterations ? 0.0005 : 0.05) << clip_s << " s";
      EXPECT_EQ(first_over_45[0], -1) << clip_s << " s";
      EXPECT_EQ(first_over_45[1], -1) << clip_s << " s";
      if (std::getenv("PDTRACK_CONTACT_VERBOSE"))
        std::printf("%d iterations, clip %.0f s: residual %.3f%% of body weight (from 0.5 s); feet first past 45 deg "
                    "at tick %d / %d (left / right, -1 never), final tilt %.1f / %.1f deg\n",
                    iterations, clip_s, 100.0 * sum / n, first_over_45[0], first_over_45[1], tilt_deg[0], tilt_deg[1]);
    }
  }
}
}  // namespace
}  // namespace pdtrack
