// The model-error study's deliberately wrong controller model
// (model_perturbation.hpp, TrackedMotionOptions::model_error_fraction): each
// body's mass and principal inertia scaled by one factor 1 + u, u uniform in
// [-fraction, fraction) from a SplitMix64 stream started at the seed, one
// draw per body in body order; and it changes the controller's model alone:
// the simulated character, the trajectory and its model stay exact.
#include <gtest/gtest.h>

#include <BulletDynamics/Featherstone/btMultiBody.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "control/controller.hpp"
#include "model/model_perturbation.hpp"
#include "pdtrack/tracker.hpp"
#include "synthetic_motion.hpp"
#include "test_support.hpp"

namespace pdtrack {
namespace {

// SplitMix64 as published (Steele, Lea & Flood 2014; Vigna's splitmix64.c).
std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

TEST(ModelError, TheGeneratorIsSplitMix64) {
  // The published outputs for seed 1234567 (Rosetta Code, "Pseudo-random numbers/Splitmix64").
  std::uint64_t s = 1234567;
  for (std::uint64_t want : {6457827717110365317ull, 3203168211198807973ull, 9817491932198370423ull,
                             4593380528125082431ull, 16408922859458223821ull})
    EXPECT_EQ(splitmix64(s), want);
}

// The factors the specification gives: body k takes the k-th draw's top 53
// bits as a uniform number in [-1, 1).
std::vector<double> expected_factors(int bodies, double fraction, std::uint64_t seed) {
  std::vector<double> f;
  std::uint64_t s = seed;
  for (int k = 0; k < bodies; ++k) {
    const double u = std::ldexp(static_cast<double>(splitmix64(s) >> 11), -53) * 2.0 - 1.0;
    f.push_back(1.0 + fraction * u);
  }
  return f;
}

// Everything but mass and inertia is the model's own.
void expect_same_but_mass(const Model& a, const Model& b) {
  ASSERT_EQ(a.body_count(), b.body_count());
  EXPECT_EQ(a.gravity_world(), b.gravity_world());
  for (int i = 0; i < a.body_count(); ++i) {
    const Body &x = a.body(i), &y = b.body(i);
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.parent, y.parent);
    EXPECT_EQ(x.origin_in_parent_m, y.origin_in_parent_m) << i;
    EXPECT_EQ(x.length_m, y.length_m) << i;
    EXPECT_EQ(x.com_m, y.com_m) << i;
  }
}

void expect_scaled(const Model& base, const Model& scaled, const std::vector<double>& factors) {
  for (int i = 0; i < base.body_count(); ++i) {
    const double f = factors[static_cast<size_t>(i)];
    EXPECT_DOUBLE_EQ(scaled.body(i).mass_kg, base.body(i).mass_kg * f) << i;
    for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(scaled.body(i).inertia_com_kgm2[k], base.body(i).inertia_com_kgm2[k] * f) << i;
  }
}

TEST(ModelError, EachBodyIsScaledByItsOwnSeededDrawWithinTheFraction) {
  const Model human = test::default_human();
  for (std::uint64_t seed : {std::uint64_t{1}, std::uint64_t{1234567}}) {
    const Model p = perturbed_model(human, 0.1, seed);
    expect_same_but_mass(human, p);
    const std::vector<double> f = expected_factors(human.body_count(), 0.1, seed);
    expect_scaled(human, p, f);
    // The spread per body: every factor within 1 +- 0.1, and they differ.
    double lo = 2, hi = 0;
    for (int i = 0; i < human.body_count(); ++i) {
      const double r = p.body(i).mass_kg / human.body(i).mass_kg;
      EXPECT_GE(r, 0.9 - 1e-12);
      EXPECT_LT(r, 1.1 + 1e-12);
      lo = std::min(lo, r);
      hi = std::max(hi, r);
    }
    std::printf("seed %llu: mass factors from %.4f to %.4f\n", static_cast<unsigned long long>(seed), lo, hi);
    EXPECT_GT(hi - lo, 0.1);  // 18 draws over a range of 0.2
  }
}

TEST(ModelError, TheSeedChoosesTheDrawAndTheSameSeedGivesTheSameModel) {
  const Model human = test::default_human();
  const Model a = perturbed_model(human, 0.1, 1), again = perturbed_model(human, 0.1, 1), b = perturbed_model(human, 0.1, 2);
  int differ = 0;
  for (int i = 0; i < human.body_count(); ++i) {
    EXPECT_EQ(a.body(i).mass_kg, again.body(i).mass_kg);
    EXPECT_EQ(a.body(i).inertia_com_kgm2, again.body(i).inertia_com_kgm2);
    differ += a.body(i).mass_kg != b.body(i).mass_kg ? 1 : 0;
  }
  EXPECT_EQ(differ, human.body_count());
  const Model none = perturbed_model(human, 0.0, 5);
  for (int i = 0; i < human.body_count(); ++i) EXPECT_EQ(none.body(i).mass_kg, human.body(i).mass_kg);
  EXPECT_THROW(perturbed_model(human, 1.0, 1), std::invalid_argument);
  EXPECT_THROW(perturbed_model(human, -0.1, 1), std::invalid_argument);
}

// A model error that is not a fraction in [0, 1) is refused when the motion
// is prepared; NaN was once read as no error at all (`pdtrack eval
// --model-error nan` ran the exact controller and said nothing).
TEST(ModelError, AFractionOutsideZeroToOneIsRefused) {
  const RetargetedMotion clip = test::synthetic_motion(1.0, 0.5);
  for (const double fraction : {std::nan(""), -0.1, 1.0, std::numeric_limits<double>::infinity()}) {
    TrackedMotionOptions o;
    o.model_error_fraction = fraction;
    try {
      (void)prepare_motion(clip, o);
      ADD_FAILURE() << fraction << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("model_error_fraction"), std::string::npos) << e.what();
    }
  }
  TrackedMotionOptions o;
  o.model_error_fraction = 0.0;
  EXPECT_NO_THROW((void)prepare_motion(clip, o));
}

// A TrackedMotion with a 10% model error at x1.1 against the same one without.
TEST(ModelError, ChangesTheControllersModelAndNothingElse) {
  const RetargetedMotion clip = test::synthetic_motion(1.0, 0.5);
  TrackedMotionOptions exact_options;
  exact_options.scale = 1.1;
  TrackedMotionOptions wrong_options = exact_options;
  wrong_options.model_error_fraction = 0.1;
  wrong_options.model_error_seed = 3;
  const auto exact = prepare_motion(clip, exact_options);
  const auto wrong = prepare_motion(clip, wrong_options);

  // The controller's model: the simulated one with the seed's factors.
  expect_same_but_mass(exact->simulated_model(), wrong->controller_model());
  expect_scaled(exact->simulated_model(), wrong->controller_model(), expected_factors(18, 0.1, 3));
  wrong_options.model_error_seed = 4;
  EXPECT_NE(prepare_motion(clip, wrong_options)->controller_model().body(0).mass_kg,
            wrong->controller_model().body(0).mass_kg);
  // The exact motion's controller is its simulated model.
  expect_scaled(exact->simulated_model(), exact->controller_model(), std::vector<double>(18, 1.0));

  // The simulated model and the trajectory (with its model) are untouched.
  for (auto [a, b] : {std::pair{&exact->simulated_model(), &wrong->simulated_model()},
                      std::pair{&exact->trajectory_model(), &wrong->trajectory_model()}}) {
    expect_same_but_mass(*a, *b);
    expect_scaled(*a, *b, std::vector<double>(18, 1.0));
  }
  EXPECT_DOUBLE_EQ(wrong->trajectory_model().body(thorax).length_m * 1.1, wrong->simulated_model().body(thorax).length_m);
  ASSERT_EQ(exact->frame_count(), wrong->frame_count());
  for (int n = 0; n < exact->frame_count(); ++n) {
    const TrajectorySample x = exact->trajectory().sample(n), y = wrong->trajectory().sample(n);
    EXPECT_EQ(x.state->rotation, y.state->rotation);
    EXPECT_EQ(x.state->velocity, y.state->velocity);
    EXPECT_TRUE(std::equal(x.acceleration.begin(), x.acceleration.end(), y.acceleration.begin()));
    for (size_t i = 0; i < x.poses.size(); ++i) {
      EXPECT_EQ(x.poses[i].world_from_body, y.poses[i].world_from_body);
      EXPECT_EQ(x.velocities[i].omega_world, y.velocities[i].omega_world);
    }
  }

  // In a tracker: Bullet simulates the exact masses; the torques are the
  // controller's on the wrong ones, from the same measured state.
  PhysicsWorld world;
  Tracker with_exact(world, exact), with_wrong(world, wrong);
  const btMultiBody& mb = with_wrong.character().multibody();
  EXPECT_EQ(mb.getBaseMass(), exact->simulated_model().body(0).mass_kg);
  for (int i = 1; i < 18; ++i) EXPECT_EQ(mb.getLinkMass(i - 1), exact->simulated_model().body(i).mass_kg) << i;
  world.step();
  const Measurement& m = with_wrong.last_measurement();
  ASSERT_EQ(m.state.velocity, with_exact.last_measurement().state.velocity);
  const TrackerSettings s;
  std::vector<double> on_exact(57), on_wrong(57);
  ControllerWorkspace w_exact(exact->controller_model()), w_wrong(wrong->controller_model());
  tracking_torques(exact->controller_model(), exact->trajectory(), exact->trajectory().sample(0), m, s.error, s.gains,
                   w_exact, on_exact);
  tracking_torques(wrong->controller_model(), wrong->trajectory(), wrong->trajectory().sample(0), m, s.error, s.gains,
                   w_wrong, on_wrong);
  const auto exact_tau = with_exact.last_torques(), wrong_tau = with_wrong.last_torques();
  EXPECT_TRUE(std::equal(exact_tau.begin(), exact_tau.end(), on_exact.begin()));
  EXPECT_TRUE(std::equal(wrong_tau.begin(), wrong_tau.end(), on_wrong.begin()));
  double gap = 0, size = 0;
  for (size_t k = 0; k < on_exact.size(); ++k) {
    gap = std::max(gap, std::abs(on_wrong[k] - on_exact[k]));
    size = std::max(size, std::abs(on_exact[k]));
  }
  std::printf("first tick: torques %.2f N m apart (largest %.1f)\n", gap, size);
  EXPECT_GT(gap, 1.0);  // 3.2 N m measured: a 10% error on single bodies, averaged in the root's force
}

}  // namespace
}  // namespace pdtrack
