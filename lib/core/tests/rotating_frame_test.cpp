// The rolling frame's apparent body force (core/rotating_frame.hpp) against the kinematics it
// stands for: any world trajectory X(t), seen from the frame, x(t) = to_frame(X(t), t), must have
// the frame acceleration x'' = R^T X'' + (Euler, centrifugal, Coriolis terms). For a point that
// falls freely in the world (X'' = g), that is exactly body_acceleration(x, x', t).
#include <gtest/gtest.h>

#include <cmath>

#include "core/rotating_frame.hpp"

using namespace mpsfem;

namespace {

template <int dim> struct Trajectory {
  Vec<dim> x0, u, g;
  Vec<dim> operator()(double t) const { return x0 + u * t + 0.5 * g * t * t; }
};

// Central differences of the frame trajectory: error h^2 |x''''| / 12 ~ 1e-8 * 10 m/s^4 = 1e-7,
// round-off eps |x| / h^2 ~ 1e-16 / 1e-8 = 1e-8: both far below the 1e-5 m/s^2 tolerance, which
// in turn is 1e-5 of the 1 m/s^2 accelerations compared (a wrong sign of any term is >= 0.1 m/s^2).
template <int dim> void check_free_fall(const RotatingFrame<dim>& frame, const Trajectory<dim>& X, double t) {
  const double h = 1e-4;
  const Vec<dim> xm = frame.to_frame(X(t - h), t - h), x = frame.to_frame(X(t), t), xp = frame.to_frame(X(t + h), t + h);
  const Vec<dim> v = (xp - xm) / (2 * h), a = (xp - 2 * x + xm) / (h * h);
  const Vec<dim> b = frame.body_acceleration(x, v, t);
  for (int d = 0; d < dim; ++d) EXPECT_NEAR(b[d], a[d], 1e-5) << "component " << d << " at t = " << t;
}

}  // namespace

TEST(RotatingFrame, FreeFallSeenFromTheRollingFrameIsTheApparentBodyForce2d) {
  // a large, fast roll so that every term is of order 1 m/s^2: theta0 = 0.3 rad, omega = 3 rad/s
  const RotatingFrame<2> frame(std::make_shared<SineRoll>(0.3, 3.0), Vec<2>(0.3, 0.0), Vec<2>(0.0, -9.81));
  const Trajectory<2> X{Vec<2>(0.5, 0.2), Vec<2>(0.4, -0.7), Vec<2>(0.0, -9.81)};
  for (double t : {0.1, 0.4, 0.77, 1.3}) check_free_fall(frame, X, t);
}

TEST(RotatingFrame, FreeFallSeenFromTheRollingFrameIsTheApparentBodyForce3d) {
  const RotatingFrame<3> frame(std::make_shared<SineRoll>(0.3, 3.0), Vec<3>(0.3, 0.05, 0.0), Vec<3>(0.0, 0.0, -9.81));
  const Trajectory<3> X{Vec<3>(0.5, 0.1, 0.2), Vec<3>(0.4, 0.3, -0.7), Vec<3>(0.0, 0.0, -9.81)};
  for (double t : {0.1, 0.4, 0.77, 1.3}) check_free_fall(frame, X, t);
}

TEST(RotatingFrame, APointAtRestInTheFrameFeelsTiltedGravityOnly) {
  // constant tilt (a table held at 4 degrees): no rate, no acceleration; b = R^T g
  const double th = 4.0 * M_PI / 180.0;
  TimeSeries s;
  s.t = {0.0, 1.0, 2.0};
  s.y = {th, th, th};
  const RotatingFrame<2> frame(std::make_shared<TabulatedRoll>(s), Vec<2>(0.3, 0.0), Vec<2>(0.0, -9.81));
  const Vec<2> b = frame.body_acceleration(Vec<2>(0.1, 0.05), Vec<2>::Zero(), 1.5);
  EXPECT_NEAR(b[0], -9.81 * std::sin(th), 1e-12);  // the tank's right side up: water runs to the left
  EXPECT_NEAR(b[1], -9.81 * std::cos(th), 1e-12);
  // to_world and to_frame are inverse
  const Vec<2> x(0.2, 0.1);
  EXPECT_LT((frame.to_frame(frame.to_world(x, 1.5), 1.5) - x).norm(), 1e-15);
  EXPECT_NEAR(frame.to_world(Vec<2>(0.6, 0.0), 1.5)[1], 0.3 * std::sin(th), 1e-15);  // right end up
}

TEST(RotatingFrame, ATabulatedSineGivesTheSineRatesToSecondOrder) {
  // The measured roll of the deep case: ~4 deg, 1.215 s, sampled every 10 ms. The central
  // differences' error is (omega h)^2 / 6 of the amplitude for the rate and / 12 for the
  // acceleration: 4.5e-4 and 2.2e-4 here; 1e-3 of each amplitude bounds both.
  const double th0 = 4.0 * M_PI / 180.0, w = 2.0 * M_PI / 1.215, h = 0.01;
  TimeSeries s;
  for (int k = 0; k <= 500; ++k) s.t.push_back(k * h), s.y.push_back(th0 * std::sin(w * k * h));
  const TabulatedRoll tab(s);
  const SineRoll exact(th0, w);
  for (double t = 0.013; t < 4.98; t += 0.0517) {
    const RollState a = tab.at(t), e = exact.at(t);
    EXPECT_NEAR(a.angle, e.angle, 1e-3 * th0) << t;
    EXPECT_NEAR(a.rate, e.rate, 1e-3 * th0 * w) << t;
    EXPECT_NEAR(a.acceleration, e.acceleration, 1e-3 * th0 * w * w) << t;
  }
  // outside the table the tank is at rest at the end angles
  EXPECT_EQ(tab.at(6.0).rate, 0.0);
  EXPECT_EQ(tab.at(6.0).acceleration, 0.0);
}
