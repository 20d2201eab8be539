// Time parameterisation: limits hold everywhere on the Hermite interpretation, profiles are
// the time-optimal ones, the path is followed exactly.
#include <gtest/gtest.h>

#include <random>

#include "gtamp/motion/trajectory_timing.hpp"

namespace gtamp {
namespace {

using Vec = Eigen::VectorXd;

Vec vec(std::initializer_list<double> v) {
  Vec out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

/// Largest |velocity| / limit and |acceleration| / limit over a dense sampling.
void peak_ratios(const TimedTrajectory& tr, const Vec& vmax, const Vec& amax, double& v_ratio, double& a_ratio) {
  v_ratio = a_ratio = 0;
  const int n = 4000;
  const double dt = tr.duration() / n;
  Vec q, v, v_prev;
  for (int k = 0; k <= n; ++k) {
    sample_trajectory(tr, k * dt, q, &v);
    v_ratio = std::max(v_ratio, (v.cwiseAbs().array() / vmax.array()).maxCoeff());
    if (k > 0) a_ratio = std::max(a_ratio, ((v - v_prev).cwiseAbs().array() / dt / amax.array()).maxCoeff());
    v_prev = v;
  }
}

TEST(TrajectoryTiming, LongSegmentIsATrapezoidOfTheRightDuration) {
  const Vec vmax = vec({1.0, 2.0}), amax = vec({2.0, 2.0});
  const auto tr = time_parameterize({vec({0, 0}), vec({3, 1})}, vmax, amax, TimingProfile::kTimeOptimal);
  // Joint 0 binds both limits: cruise 1 rad/s after 0.5 s of ramp; 3 rad take 3 + 0.5 s.
  EXPECT_NEAR(tr.duration(), 3.5, 1e-9);
  ASSERT_EQ(tr.times.size(), 4u);
  EXPECT_TRUE(tr.velocities.front().isZero());
  EXPECT_TRUE(tr.velocities.back().isZero());
  EXPECT_TRUE(tr.positions.back().isApprox(vec({3, 1})));
  double vr = 0, ar = 0;
  peak_ratios(tr, vmax, amax, vr, ar);
  EXPECT_NEAR(vr, 1.0, 1e-6);
  EXPECT_LE(ar, 1.0 + 1e-3);
  EXPECT_GT(ar, 0.99);
}

TEST(TrajectoryTiming, ShortSegmentIsATriangle) {
  const Vec vmax = vec({1.0}), amax = vec({1.0});
  const auto tr = time_parameterize({vec({0}), vec({0.25})}, vmax, amax, TimingProfile::kTimeOptimal);
  EXPECT_NEAR(tr.duration(), 1.0, 1e-9);  // 2 sqrt(d / a)
  ASSERT_EQ(tr.times.size(), 3u);
  EXPECT_NEAR(tr.velocities[1][0], 0.5, 1e-9);
}

TEST(TrajectoryTiming, FollowsThePathAndStopsAtCorners) {
  const Vec vmax = vec({1.0, 1.0}), amax = vec({3.0, 3.0});
  const std::vector<Vec> path{vec({0, 0}), vec({1, 0}), vec({1, 1})};
  const auto tr = time_parameterize(path, vmax, amax, TimingProfile::kTimeOptimal);
  bool corner_seen = false;
  for (std::size_t i = 0; i < tr.times.size(); ++i)
    if (tr.positions[i].isApprox(vec({1, 0}))) {
      corner_seen = true;
      EXPECT_TRUE(tr.velocities[i].isZero());
    }
  EXPECT_TRUE(corner_seen);
  Vec q;
  for (int k = 0; k <= 200; ++k) {  // every sample lies on one of the two legs
    sample_trajectory(tr, tr.duration() * k / 200.0, q);
    EXPECT_TRUE(std::abs(q[1]) < 1e-9 || std::abs(q[0] - 1) < 1e-9) << q.transpose();
  }
}

TEST(TrajectoryTiming, CollinearVerticesDoNotStop) {
  const Vec vmax = vec({1.0}), amax = vec({1.0});
  const auto one = time_parameterize({vec({0}), vec({2})}, vmax, amax, TimingProfile::kTimeOptimal);
  const auto split =
      time_parameterize({vec({0}), vec({0.5}), vec({0.5}), vec({2})}, vmax, amax, TimingProfile::kTimeOptimal);
  EXPECT_NEAR(one.duration(), split.duration(), 1e-9);
}

TEST(TrajectoryTiming, VerticesOnlyGivesNoOtherConfiguration) {
  const Vec vmax = vec({1.0, 0.5}), amax = vec({2.0, 1.0});
  const std::vector<Vec> path{vec({0, 0}), vec({1, 0.2}), vec({-1, 0.4})};
  const auto tr = time_parameterize(path, vmax, amax, TimingProfile::kVerticesOnly);
  ASSERT_EQ(tr.times.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(tr.positions[i].isApprox(path[i]));
    EXPECT_TRUE(tr.velocities[i].isZero());
  }
  double vr = 0, ar = 0;
  peak_ratios(tr, vmax, amax, vr, ar);
  EXPECT_LE(vr, 1.0 + 1e-6);
  EXPECT_LE(ar, 1.0 + 1e-3);
}

TEST(TrajectoryTiming, RandomPathsRespectEveryLimit) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-3, 3), limit(0.2, 4);
  for (int trial = 0; trial < 50; ++trial) {
    const int dof = 1 + trial % 7;
    Vec vmax(dof), amax(dof);
    for (int j = 0; j < dof; ++j) vmax[j] = limit(rng), amax[j] = limit(rng);
    std::vector<Vec> path;
    for (int k = 0; k < 2 + trial % 5; ++k) {
      Vec q(dof);
      for (int j = 0; j < dof; ++j) q[j] = coord(rng);
      path.push_back(q);
    }
    for (auto profile : {TimingProfile::kTimeOptimal, TimingProfile::kVerticesOnly}) {
      const auto tr = time_parameterize(path, vmax, amax, profile);
      double vr = 0, ar = 0;
      peak_ratios(tr, vmax, amax, vr, ar);
      EXPECT_LE(vr, 1.0 + 1e-6) << "trial " << trial;
      EXPECT_LE(ar, 1.0 + 1e-2) << "trial " << trial;
      EXPECT_TRUE(tr.positions.front().isApprox(path.front()));
      EXPECT_TRUE(tr.positions.back().isApprox(path.back()));
      for (std::size_t i = 1; i < tr.times.size(); ++i) EXPECT_GT(tr.times[i], tr.times[i - 1]);
    }
  }
}

TEST(TrajectoryTiming, OneConfigurationIsAtRest) {
  const auto tr = time_parameterize({vec({1, 2})}, vec({1, 1}), vec({1, 1}), TimingProfile::kTimeOptimal);
  EXPECT_EQ(tr.duration(), 0.0);
  ASSERT_EQ(tr.times.size(), 1u);
}

TEST(TrajectoryTiming, BadLimitsAreRejected) {
  EXPECT_THROW(time_parameterize({vec({0}), vec({1})}, vec({0}), vec({1}), TimingProfile::kTimeOptimal),
               std::invalid_argument);
  EXPECT_THROW(time_parameterize({}, vec({1}), vec({1}), TimingProfile::kTimeOptimal), std::invalid_argument);
}

}  // namespace
}  // namespace gtamp
