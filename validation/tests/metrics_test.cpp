#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "validation/src/metrics.hpp"

using namespace mpsfem;
using namespace mpsfem::validation;

namespace {
TimeSeries sine(double A, double T, double t_end, double dt, double phase = 0.0) {
  TimeSeries s;
  for (double t = 0; t <= t_end + 1e-12; t += dt) {
    s.t.push_back(t);
    s.y.push_back(A * std::sin(2 * std::numbers::pi * t / T + phase));
  }
  return s;
}
}  // namespace

TEST(ValidationMetrics, PeriodAndAmplitudeOfASampledSine) {
  // 1 ms sampling of a 0.2538 s period: crossing interpolation error ~ (dt/T)^2 ~ 1e-5 relative.
  const auto s = sine(2.856e-3, 0.2538, 1.0, 1e-3);
  EXPECT_NEAR(*oscillation_period(s), 0.2538, 0.2538 * 1e-4);
  // Peak sampling error: 1 - cos(pi dt / T) ~ 8e-5 relative.
  EXPECT_NEAR(*oscillation_amplitude(s), 2.856e-3, 2.856e-3 * 2e-4);
}

TEST(ValidationMetrics, PeriodDetectsAWrongPeriod) {
  const auto s = sine(1.0, 0.30, 1.5, 1e-3);
  EXPECT_GT(std::abs(*oscillation_period(s) - 0.2538) / 0.2538, 0.15);
  EXPECT_FALSE(oscillation_period(sine(1.0, 10.0, 1.0, 1e-3)).has_value());  // less than one cycle
}

TEST(ValidationMetrics, RmseOfAConstantOffsetIsTheOffset) {
  auto s = sine(1.0, 0.25, 1.0, 1e-3);
  auto ref = s;
  for (auto& y : s.y) y += 0.1;
  EXPECT_NEAR(rmse(s, ref, 0.0, 1.0), 0.1, 1e-12);
  TimeSeries flat{{0, 1, 2}, {1.0, 1.0, 1.0}};
  EXPECT_NEAR(rmse_constant(flat, 0.5, 0, 2), 0.5, 1e-12);
}

TEST(ValidationMetrics, EpsilonIsRmsAtReferenceInstantsOverPeak) {
  TimeSeries ref{{0.1, 0.2, 0.3}, {0.01, 0.04, 0.02}};
  TimeSeries sim{{0.0, 0.4}, {0.0, 0.0}};  // zero everywhere
  const double expected = 100.0 * std::sqrt((1e-4 + 16e-4 + 4e-4) / 3.0) / 0.04;
  EXPECT_NEAR(epsilon_percent(sim, ref), expected, 1e-9);
}

TEST(ValidationMetrics, TailMeanAndObservedOrder) {
  TimeSeries s{{0, 1, 2, 3, 4, 5}, {9, 9, 9, 9, 1, 1}};
  EXPECT_NEAR(tail_mean(s, 0.2), 1.0, 1e-12);
  // Solutions 1 + 4, 1 + 1, 1 + 0.25 at ratio 2: differences 3 and 0.75, second order (to rounding).
  EXPECT_NEAR(*observed_order(3.0, 0.75, 2.0, 1.0), 2.0, 1e-12);
  // Errors 0.09 at h = 3 and 0.04 at h = 2: (3/2)^2, second order at a ratio that is not 2.
  EXPECT_NEAR(*observed_order(0.09, 0.04, 3.0, 2.0), 2.0, 1e-12);
  EXPECT_FALSE(observed_order(1.0, 2.0, 2.0, 1.0).has_value());  // diverging
  EXPECT_FALSE(observed_order(1.0, 0.0, 2.0, 1.0).has_value());  // exact on the fine grid: no order
}

// Roache's GCI on q(h) = 1 + h^2, which is exactly of the assumed form f0 + C h^p, by hand:
// h = 4, 2, 1 gives 17, 5, 2: p = ln(12 / 3) / ln 2 = 2, GCI_fine = 1.25 (3 / 2) / (2^2 - 1) = 0.625,
// GCI_coarse = 1.25 (12 / 5) / 3 = 1, ratio 1 / (4 0.625) = 0.4 = f_fine / f_medium. Far from the
// asymptotic range (q changes by 150 %); q = 1000 + h^2 is inside it: ratio 1001 / 1004 ~ 1.
// Tolerances: rounding of a few operations (1e-12); the bisection of unequal ratios runs to
// machine precision (1e-9 leaves room for the conditioning of its logarithms).
TEST(ValidationMetrics, GridConvergenceIndexOfAnExactPowerLaw) {
  const auto q = [](double h) { return 1.0 + h * h; };
  const auto g = grid_convergence_index(q(4), q(2), q(1), 4, 2, 1);
  ASSERT_TRUE(g.has_value());
  EXPECT_NEAR(g->p, 2.0, 1e-12);
  EXPECT_NEAR(g->gci_fine, 0.625, 1e-12);
  EXPECT_NEAR(g->gci_coarse, 1.0, 1e-12);
  EXPECT_NEAR(g->asymptotic_ratio, 0.4, 1e-12);
  const auto near = grid_convergence_index(1000 + 16.0, 1000 + 4.0, 1000 + 1.0, 4, 2, 1);
  EXPECT_NEAR(near->p, 2.0, 1e-12);
  EXPECT_NEAR(near->asymptotic_ratio, 1001.0 / 1004.0, 1e-12);
  // Unequal ratios (h = 5, 4, 2: r32 = 1.25, r21 = 2): 26, 17, 5, p = 2 solves 9 / 12 = 4 (1.5625 - 1) / 3.
  const auto u = grid_convergence_index(q(5), q(4), q(2), 5, 4, 2);
  ASSERT_TRUE(u.has_value());
  EXPECT_NEAR(u->p, 2.0, 1e-9);
  EXPECT_NEAR(u->gci_fine, 1.25 * (12.0 / 5.0) / 3.0, 1e-9);
  EXPECT_NEAR(u->gci_coarse, 1.25 * (9.0 / 17.0) / 0.5625, 1e-9);
  EXPECT_NEAR(u->asymptotic_ratio, 5.0 / 17.0, 1e-9);
  // A cubic term: the observed order is no longer 2 (ln(40 / 6.5) / ln 2 = 2.62).
  const auto c = [](double h) { return 1.0 + h * h + 0.5 * h * h * h; };
  EXPECT_NEAR(grid_convergence_index(c(4), c(2), c(1), 4, 2, 1)->p, std::log(40.0 / 6.5) / std::log(2.0), 1e-12);
  EXPECT_FALSE(grid_convergence_index(1.0, 2.0, 1.5, 4, 2, 1).has_value());  // oscillating
  EXPECT_FALSE(grid_convergence_index(2.0, 2.0, 1.0, 4, 2, 1).has_value());  // no difference
}

// A signal of three whole cycles of different lengths (1.0, 1.0, 1.3 s) and amplitudes (1, 1, 2)
// plus half a cycle, offset by 0.5 and starting a quarter cycle before its first upward crossing:
// every whole cycle must count. (The former estimator found the crossings inside the window
// between the first and last ones and so used the middle cycle only: period 1.0, not 1.1.)
TEST(ValidationMetrics, PeriodAndAmplitudeUseEveryWholeCycle) {
  const std::vector<double> starts{0.25, 1.25, 2.25, 3.55}, amplitude{1.0, 1.0, 2.0, 1.0};
  TimeSeries s;
  for (double t = 0.0; t <= 4.05 + 1e-12; t += 1e-3) {
    std::size_t k = 0;
    while (k + 1 < starts.size() && t >= starts[k + 1]) ++k;
    const double length = k + 1 < starts.size() ? starts[k + 1] - starts[k] : 1.0;
    s.t.push_back(t);
    s.y.push_back(0.5 + amplitude[k] * std::sin(2 * std::numbers::pi * (t - starts[k]) / length));
  }
  const auto c = cycle_crossings(s);
  ASSERT_EQ(c.size(), 4u);  // 3 whole cycles
  // Crossings are interpolated within 1 ms samples of a sine: error ~ (dt/T)^2, 1e-6 s.
  for (std::size_t k = 0; k < 4; ++k) EXPECT_NEAR(c[k], starts[k], 1e-5);
  EXPECT_NEAR(*oscillation_period(s), 3.3 / 3.0, 1e-5);
  // Peak sampling error: 1 - cos(pi dt / T) ~ 5e-6 relative.
  EXPECT_NEAR(*oscillation_amplitude(s), 4.0 / 3.0, 1e-4);
}

TEST(ValidationMetrics, PeakTimeAndBandFraction) {
  TimeSeries s{{0, 1, 2, 3, 4}, {0, 2, 5, 1, 0}};
  EXPECT_DOUBLE_EQ(peak_time(s), 2.0);
  TimeSeries dip{{0, 1, 2, 3, 4}, {0, -2, -5, -5, 1}};  // a trough held over two samples: the first
  EXPECT_DOUBLE_EQ(trough(dip), -5.0);
  EXPECT_DOUBLE_EQ(trough_time(dip), 2.0);
  EXPECT_TRUE(std::isnan(trough_time(TimeSeries{})));
  TimeSeries lower{{0.5, 3.5}, {0.5, 0.5}}, upper{{0, 4}, {3, 3}};
  // Samples inside both spans [0.5, 3.5]: t = 1, 2, 3 with 2, 5, 1 -> 2 of 3 in [0.5, 3].
  EXPECT_DOUBLE_EQ(band_fraction(s, lower, upper), 2.0 / 3.0);
  EXPECT_TRUE(std::isnan(band_fraction(s, TimeSeries{{10, 11}, {0, 0}}, upper)));  // no sample in the spans
}

TEST(ValidationMetrics, FirstCrossingAndIntegral) {
  TimeSeries s{{0, 1, 2, 3}, {0, 0, 2, 2}};
  EXPECT_NEAR(*first_crossing(s, 1.0), 1.5, 1e-12);  // linear between (1, 0) and (2, 2)
  EXPECT_FALSE(first_crossing(s, 5.0).has_value());
  EXPECT_NEAR(integral(s), 0.0 + 1.0 + 2.0, 1e-12);  // trapezoids: 0, 1, 2
}

TEST(ValidationMetrics, TailStdSeesAStepToStepOscillationAndNotASettledValue) {
  TimeSeries settled, flipping;
  for (int i = 0; i <= 100; ++i) {
    settled.t.push_back(i), settled.y.push_back(i < 50 ? 0.5 : 1.0);
    flipping.t.push_back(i), flipping.y.push_back(i % 2 ? 1.8 : 0.2);  // mean 1, like FIE at H/dp = 10
  }
  EXPECT_NEAR(tail_std(settled, 0.2), 0.0, 1e-15);
  EXPECT_NEAR(tail_std(flipping, 0.2), 0.8, 0.01);  // 21 samples: 11 of one sign, 10 of the other
  EXPECT_NEAR(tail_mean(flipping, 0.2), 1.0, 0.05);  // which the mean alone does not see
}
