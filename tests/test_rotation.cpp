// The rotation helpers every error method stands on: the log and exp maps,
// and the shortest rotation between two directions (Linear Compensation's
// R'^beta, eq. 7-9), checked against their definitions on random inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <cstdio>
#include <limits>
#include <random>

#include "math/rotation.hpp"

namespace pdtrack {
namespace {

Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  for (;;) {
    const Vec3 v(n(rng), n(rng), n(rng));
    if (glm::length(v) > 1e-3) return glm::normalize(v);
  }
}

double quat_norm_error(const Quat& q) { return std::abs(glm::length(q) - 1.0); }

TEST(Rotation, LogAndExpAreInverse) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(0.0, std::numbers::pi - 1e-6);
  double worst = 0;
  for (int k = 0; k < 2000; ++k) {
    const Vec3 r = random_unit(rng) * angle(rng);
    worst = std::max(worst, glm::length(rotation_vector(quat_from_rotation_vector(r)) - r));
  }
  EXPECT_LT(worst, 1e-14);
  // Tiny angles take the first-order branch and must stay exact to O(s^3).
  const Vec3 tiny(1e-13, -2e-13, 3e-14);
  EXPECT_LT(glm::length(rotation_vector(quat_from_rotation_vector(tiny)) - tiny), 1e-27);
}

// rotation_vector(k q) == rotation_vector(q) for k > 0, tiny angles included:
// Linear Compensation feeds it unnormalised products.
TEST(Rotation, LogDoesNotSeeTheNorm) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> log_k(-6.0, 6.0), log_angle(-14.0, 0.5);
  double worst = 0;
  for (int k = 0; k < 2000; ++k) {
    const Vec3 r = random_unit(rng) * std::pow(10.0, log_angle(rng));
    const double scale = std::pow(10.0, log_k(rng));
    const Quat q = quat_from_rotation_vector(r);
    worst = std::max(worst, glm::length(rotation_vector(q * scale) - r) / glm::length(r));
  }
  EXPECT_LT(worst, 1e-14);
  EXPECT_EQ(rotation_vector(Quat(0, 0, 0, 0)), Vec3(0.0));  // no NaN from the zero quaternion
}

// A NaN anywhere comes out as NaN, never as a plausible rotation: the
// divergence guard and the trajectory's frame checks rely on it.
TEST(Rotation, LogPropagatesNaN) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const Quat& q : {Quat(nan, 0, 0, 0), Quat(1, nan, 0, 0), Quat(0.9, 0.1, nan, 0), Quat(0, 0, 0, nan),
                        Quat(nan, 0.5, 0.5, 0.5)}) {
    const Vec3 r = rotation_vector(q);
    EXPECT_TRUE(std::isnan(r.x) || std::isnan(r.y) || std::isnan(r.z))
        << "(" << q.w << ", " << q.x << ", " << q.y << ", " << q.z << ") gave (" << r.x << ", " << r.y << ", " << r.z << ")";
  }
}

TEST(Rotation, HalfWayQuaternionIsAPositiveMultipleOfTheRotation) {
  std::mt19937_64 rng(19);
  double worst = 0;
  for (int k = 0; k < 2000; ++k) {
    const Vec3 from = random_unit(rng) * 0.3, to = random_unit(rng) * 4.0;
    const Quat h = half_way_quaternion(from, to);
    EXPECT_GT(h.w, 0.0);
    const Quat unit = rotation_between(from, to);
    worst = std::max(worst, glm::length(glm::normalize(h) - unit));
  }
  EXPECT_LT(worst, 1e-15);
}

// The log map against a long double reference, over angles from 1e-10 rad
// to nearly pi: the series below 11.4 degrees and atan2 above it must both
// be accurate to about two units in the last place.
TEST(Rotation, LogIsAccurateToAFewUlpsOnBothBranches) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> log_angle(-10.0, std::log10(3.1));
  double worst_series = 0, worst_atan2 = 0;
  for (int k = 0; k < 20000; ++k) {
    const Quat q = quat_from_rotation_vector(random_unit(rng) * std::pow(10.0, log_angle(rng)));
    const long double s = std::sqrt(static_cast<long double>(q.x) * q.x + static_cast<long double>(q.y) * q.y +
                                    static_cast<long double>(q.z) * q.z);
    const long double scale = 2.0L * std::atan2(s, static_cast<long double>(q.w)) / s;
    const Vec3 r = rotation_vector(q);
    const long double ex = r.x - q.x * scale, ey = r.y - q.y * scale, ez = r.z - q.z * scale;
    const double error = static_cast<double>(std::sqrt(ex * ex + ey * ey + ez * ez) / (s * scale));
    (s <= 0.1L * q.w ? worst_series : worst_atan2) = std::max(s <= 0.1L * q.w ? worst_series : worst_atan2, error);
  }
  std::printf("log map, worst relative error: series %.2e, atan2 %.2e\n", worst_series, worst_atan2);
  EXPECT_LT(worst_series, 5e-16);  // ~2 ulp; a series cut one term short fails here
  EXPECT_LT(worst_atan2, 5e-16);
}

TEST(Rotation, LogPicksTheShortWayRound) {
  const Quat q = quat_from_rotation_vector(Vec3(0, 0, 1.0));
  EXPECT_LT(glm::length(rotation_vector(-q) - Vec3(0, 0, 1.0)), 1e-15);
}

// For every fraction: a unit quaternion about from x to, by fraction times
// the angle between them; fraction 1 takes the direction of `from` exactly
// onto that of `to`, whatever their lengths.
TEST(Rotation, RotationBetweenMatchesItsDefinition) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> log_length(-3.0, 2.0);
  double worst_map = 0, worst_angle = 0, worst_axis = 0, worst_norm = 0;
  for (int k = 0; k < 4000; ++k) {
    const Vec3 from = random_unit(rng), to = random_unit(rng);
    const double from_len = std::pow(10.0, log_length(rng)), to_len = std::pow(10.0, log_length(rng));
    const double angle = std::acos(std::clamp(glm::dot(from, to), -1.0, 1.0));
    if (angle > std::numbers::pi - 1e-3) continue;  // the axis is ill-conditioned there (its own test)
    const Vec3 n = glm::normalize(glm::cross(from, to));
    for (double fraction : {1.0, 0.75, 0.5, 0.25}) {
      const Quat q = rotation_between(from * from_len, to * to_len, fraction);
      worst_norm = std::max(worst_norm, quat_norm_error(q));
      const Vec3 r = rotation_vector(q);
      worst_angle = std::max(worst_angle, std::abs(glm::length(r) - fraction * angle));
      if (glm::length(r) > 1e-6) worst_axis = std::max(worst_axis, glm::length(glm::normalize(r) - n));
      if (fraction == 1.0) worst_map = std::max(worst_map, glm::length(q * from - to));
    }
  }
  EXPECT_LT(worst_map, 1e-14);
  EXPECT_LT(worst_angle, 1e-12);  // acos itself is the inaccurate side near 0 and pi
  EXPECT_LT(worst_axis, 1e-12);
  EXPECT_LT(worst_norm, 1e-15);
}

// beta = 1 uses the half-way quaternion, other fractions the angle: the two
// must agree where they meet (fraction 1 - eps against fraction 1).
TEST(Rotation, HalfWayPathAgreesWithTheAnglePath) {
  std::mt19937_64 rng(13);
  double worst = 0;
  for (int k = 0; k < 2000; ++k) {
    const Vec3 from = random_unit(rng), to = random_unit(rng);
    if (glm::dot(from, to) < -0.999) continue;
    const Quat a = rotation_between(from, to, 1.0);
    const Quat b = rotation_between(from, to, std::nextafter(1.0, 0.0));
    worst = std::max(worst, glm::length(rotation_vector(glm::conjugate(a) * b)));
  }
  EXPECT_LT(worst, 1e-14);
}

TEST(Rotation, RotationBetweenNearlyOppositeVectorsStaysAccurate) {
  // 1e-7 rad short of pi: 1 + from . to cancels to ~5e-15 of 1; the
  // |from + to|^2 / 2 form keeps q * from on `to`.
  const Vec3 from(0, 0, 1);
  const double e = 1e-7;
  const Vec3 to(std::sin(std::numbers::pi - e), 0, std::cos(std::numbers::pi - e));
  const Quat q = rotation_between(from, to, 1.0);
  EXPECT_LT(glm::length(q * from - to), 1e-14);
  EXPECT_LT(quat_norm_error(q), 1e-15);
}

TEST(Rotation, ParallelAndOppositeVectorsGiveTheIdentity) {
  const Vec3 z(0, 0, 1);
  for (double fraction : {1.0, 0.5, 0.0}) {
    EXPECT_EQ(rotation_between(z, z, fraction), identity_quat());
    EXPECT_EQ(rotation_between(z, -z, fraction), identity_quat());
  }
  // fraction 0 is the identity exactly, whatever the vectors (beta = 0 is World, bit for bit).
  EXPECT_EQ(rotation_between(z, Vec3(1, 0, 0), 0.0), identity_quat());
}

TEST(Rotation, RotatedUnitZIsTheRotatedAxis) {
  std::mt19937_64 rng(17);
  double worst = 0;
  for (int k = 0; k < 1000; ++k) {
    const Quat q = quat_from_rotation_vector(random_unit(rng) * 3.0);
    worst = std::max(worst, glm::length(rotated_unit_z(q) - q * Vec3(0, 0, 1)));
  }
  EXPECT_LT(worst, 1e-15);
}

}  // namespace
}  // namespace pdtrack
