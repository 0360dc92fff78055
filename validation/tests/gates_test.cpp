// The gate logic on synthetic series with known answers (validation/src/gates.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "validation/src/gates.hpp"

using namespace mpsfem;
using namespace mpsfem::validation;

namespace {

MetricSpec spec(const std::string& kind, std::optional<double> limit = {}) {
  MetricSpec m;
  m.name = std::string("m");  // moved, not assigned from a literal: GCC 12's false -Wrestrict
  m.kind = kind;
  m.probe = std::string("p");
  m.limit = limit;
  return m;
}

Reference curve(TimeSeries c) {
  Reference r;
  r.curve = std::move(c);
  r.description = "test curve";
  return r;
}

const TimeSeries hat{{0, 1, 2, 3, 4}, {0, 1, 2, 1, 0}};  // max 2 at t = 2

}  // namespace

TEST(ValidationGates, LimitPassesAtTheBoundaryAndFailsAboveIt) {
  // max of the hat is exactly 2: value <= limit passes at equality, the next double below fails.
  EXPECT_TRUE(evaluate(spec("max", 2.0), &hat, {}, {}).pass);
  const auto r = evaluate(spec("max", std::nextafter(2.0, 0.0)), &hat, {}, {});
  EXPECT_FALSE(r.pass);
  EXPECT_TRUE(r.missing.empty());  // a plain failure, not a missing value
  EXPECT_DOUBLE_EQ(r.value, 2.0);
}

TEST(ValidationGates, MaxAbsTakesTheLargestMagnitudeOfEitherSign) {
  const TimeSeries dip{{0, 1, 2, 3}, {0.5, -3.0, 1.0, 0.0}};
  EXPECT_DOUBLE_EQ(evaluate(spec("max_abs"), &dip, {}, {}).value, 3.0);
  EXPECT_DOUBLE_EQ(evaluate(spec("max"), &dip, {}, {}).value, 1.0);
  EXPECT_FALSE(evaluate(spec("max_abs", 2.9), &dip, {}, {}).pass);
}

TEST(ValidationGates, RangeIsInclusiveAndAMetricWithoutGateIsReported) {
  auto m = spec("max");
  m.range = std::make_pair(2.0, 3.0);
  EXPECT_TRUE(evaluate(m, &hat, {}, {}).pass);
  m.range = std::make_pair(1.0, 2.0);
  EXPECT_TRUE(evaluate(m, &hat, {}, {}).pass);
  m.range = std::make_pair(2.5, 3.0);
  EXPECT_FALSE(evaluate(m, &hat, {}, {}).pass);
  EXPECT_TRUE(evaluate(spec("max"), &hat, {}, {}).pass);  // reported, not gated
}

TEST(ValidationGates, TailMeanRelErrorAgainstACurveTakesTheCurvesTailMean) {
  // the last fifth of the run (t = 4): the probe 1, the curve 1.1, so |1 / 1.1 - 1| = 9.1 %
  const TimeSeries d{{0, 1, 2, 3, 4}, {1, 1, 1, 1, 1}}, r{{0, 1, 2, 3, 4}, {0.0, 0.0, 0.0, 1.1, 1.1}};
  auto m = spec("tail_mean_rel_error", 0.1 + 1e-12);
  m.tail_fraction = 0.2;
  const auto res = evaluate(m, &d, curve(r), {});
  EXPECT_TRUE(res.missing.empty()) << res.missing;
  EXPECT_NEAR(res.value, 1.0 - 1.0 / 1.1, 1e-12);
  EXPECT_TRUE(res.pass);
  m.limit = 0.05;
  EXPECT_FALSE(evaluate(m, &d, curve(r), {}).pass);
}

TEST(ValidationGates, NotFiniteValueIsNotPassed) {
  TimeSeries s{{0, 1, 2, 3}, {1, 1, std::nan(""), 1}};
  auto m = spec("tail_mean", 10.0);
  m.tail_fraction = 1.0;
  const auto r = evaluate(m, &s, {}, {});
  EXPECT_FALSE(r.pass);
  EXPECT_NE(r.missing.find("not finite"), std::string::npos) << r.missing;
}

TEST(ValidationGates, FailedRunIsNotPassedEvenInsideTheGate) {
  RunStatus run;
  run.failed = true;
  run.failure = "NaN in pressure at step 12";
  run.simulated_time_s = 0.5;
  const auto r = evaluate(spec("max", 10.0), &hat, {}, run);
  EXPECT_FALSE(r.pass);
  EXPECT_DOUBLE_EQ(r.value, 2.0);  // still reported
  EXPECT_EQ(r.missing.rfind("run failed at t = 0.5 s", 0), 0u) << r.missing;
  EXPECT_NE(r.missing.find("NaN in pressure"), std::string::npos);
}

TEST(ValidationGates, UnavailableDataIsNotPassed) {
  RunStatus gone;
  gone.missing = "run folder not found: /x/base";
  EXPECT_EQ(evaluate(spec("max", 10.0), &hat, {}, gone).missing, "run folder not found: /x/base");
  const auto no_probe = evaluate(spec("max", 10.0), nullptr, {}, {});
  EXPECT_FALSE(no_probe.pass);
  EXPECT_NE(no_probe.missing.find("no probe named 'p'"), std::string::npos);
}

TEST(ValidationGates, MissingReferenceIsNotPassedAndNamesTheFile) {
  auto m = spec("peak_rel_error", 1.0);
  m.reference = "exp";
  Reference ref;
  ref.missing = "reference file missing: /refs/case/exp.csv";
  const auto r = evaluate(m, &hat, ref, {});
  EXPECT_FALSE(r.pass);
  EXPECT_NE(r.missing.find("/refs/case/exp.csv"), std::string::npos);
  EXPECT_NE(r.reference.find("/refs/case/exp.csv"), std::string::npos);
}

TEST(ValidationGates, PeakRelativeErrorKeepsItsSign) {
  auto m = spec("peak_rel_error", 0.3);
  m.reference = "exp";
  const auto above = evaluate(m, &hat, curve({{0, 5}, {0, 1.6}}), {});  // 2 against 1.6: +25 %
  EXPECT_DOUBLE_EQ(above.measured, 2.0);
  EXPECT_DOUBLE_EQ(above.reference_value, 1.6);
  EXPECT_NEAR(above.value, 0.25, 1e-15);
  EXPECT_NEAR(*signed_error(above), 0.25, 1e-15);
  EXPECT_EQ(signed_error_text(above), "+0.25 (above)");
  EXPECT_TRUE(above.pass);
  const auto below = evaluate(m, &hat, curve({{0, 5}, {0, 2.5}}), {});  // 2 against 2.5: -20 %
  EXPECT_NEAR(below.value, 0.2, 1e-15);
  EXPECT_EQ(signed_error_text(below), "-0.2 (below)");
  EXPECT_FALSE(signed_error(evaluate(spec("max"), &hat, {}, {})).has_value());  // not a relative error
}

TEST(ValidationGates, ImpulseRelativeErrorOfAKnownPulse) {
  // Triangle of base 2 s and height 2 (from t = 1 to 3): impulse 2, exact for the trapezoidal rule.
  TimeSeries pulse{{0, 1, 2, 3, 4}, {0, 0, 2, 0, 0}};
  // Reference: 1.25 at 1 s spacing over [0, 10]; the window [0.5, 3] keeps the samples at t = 1, 2, 3
  // of both: impulses 2 (the probe's whole triangle) and 2.5.
  TimeSeries ref;
  for (int i = 0; i <= 10; ++i) ref.t.push_back(i), ref.y.push_back(1.25);
  auto m = spec("impulse_rel_error", 0.3);
  m.reference = "exp";
  m.t_start = 0.5, m.t_end = 3.0;
  const auto r = evaluate(m, &pulse, curve(ref), {});
  EXPECT_DOUBLE_EQ(r.measured, 2.0);          // the probe's triangle
  EXPECT_DOUBLE_EQ(r.reference_value, 2.5);   // 1.25 over [1, 3]
  EXPECT_NEAR(r.value, 0.2, 1e-15);
  EXPECT_EQ(signed_error_text(r), "-0.2 (below)");
}

TEST(ValidationGates, ArrivalTimeWithThresholdSaysEarlyOrLate) {
  TimeSeries probe{{0, 1, 2, 3}, {0, 0, 1, 1}};  // crosses 0.55 at t = 1.55
  TimeSeries ref{{0, 1, 1.5, 3}, {0, 0.1, 1, 1}};  // crosses 0.55 at t = 1.25
  auto m = spec("arrival_time_error", 0.3);
  m.reference = "exp";
  m.threshold = 0.55;
  const auto late = evaluate(m, &probe, curve(ref), {});
  EXPECT_NEAR(late.measured, 1.55, 1e-12);
  EXPECT_NEAR(late.reference_value, 1.25, 1e-12);
  EXPECT_NEAR(late.value, 0.3 / 1.25, 1e-12);
  EXPECT_TRUE(late.pass);
  EXPECT_NE(signed_error_text(late).find("(late)"), std::string::npos);
  const auto early = evaluate(m, &ref, curve(probe), {});
  EXPECT_NE(signed_error_text(early).find("(early)"), std::string::npos);
  m.threshold = 5.0;  // the probe never gets there
  const auto never = evaluate(m, &probe, curve(ref), {});
  EXPECT_FALSE(never.pass);
  EXPECT_NE(never.missing.find("never exceeds the threshold"), std::string::npos);
}

TEST(ValidationGates, PeakTimeBandAndPeakRatioKinds) {
  auto m = spec("peak_time");
  EXPECT_DOUBLE_EQ(evaluate(m, &hat, {}, {}).value, 2.0);
  // min and min_time: the trough of the hat turned over, inside a window that leaves out t = 0 and 4
  const TimeSeries dip{{0, 1, 2, 3, 4}, {0, -1, -2, -1, -3}};
  m = spec("min_time");
  m.t_start = 0.5, m.t_end = 3.5;
  EXPECT_DOUBLE_EQ(evaluate(m, &dip, {}, {}).value, 2.0);
  m.kind = "min";
  EXPECT_DOUBLE_EQ(evaluate(m, &dip, {}, {}).value, -2.0);
  m.t_end = 1e300;  // the deeper sample at t = 4 counts again
  EXPECT_DOUBLE_EQ(evaluate(m, &dip, {}, {}).value, -3.0);
  m = spec("peak_time_rel_error", 0.2);
  m.reference = "exp";
  const auto late = evaluate(m, &hat, curve({{0, 1.6, 4}, {0, 3, 0}}), {});  // peak at 2 against 1.6
  EXPECT_NEAR(late.value, 0.25, 1e-15);
  EXPECT_FALSE(late.pass);
  EXPECT_EQ(signed_error_text(late), "+0.25 (late)");
  m = spec("band_fraction");
  m.range = std::make_pair(0.5, 1.0);
  m.reference = "lo", m.reference_upper = "hi";
  // Band [0.5, 1.5] over [0, 4]: samples 1, 1 (t = 1, 3) inside, 0, 2, 0 outside.
  const auto band = evaluate(m, &hat, curve({{0, 4}, {0.5, 0.5}}), {}, curve({{0, 4}, {1.5, 1.5}}));
  EXPECT_DOUBLE_EQ(band.value, 0.4);
  EXPECT_FALSE(band.pass);
  m = spec("peak_over_reference_peak");
  m.reference = "median";
  m.t_end = 3.0;  // the reference's max in the window is 1.6 (at t = 3), not its 8 at t = 4
  EXPECT_DOUBLE_EQ(evaluate(m, &hat, curve({{0, 3, 4}, {0, 1.6, 8}}), {}).value, 2.0 / 1.6);
}

TEST(ValidationGates, ConvergenceGateWithRelativeSlack) {
  const std::vector<ConvergencePoint> q{{"coarse", 1.0, ""}, {"medium", 0.5, ""}, {"fine", 0.52, ""}};
  // 0.52 <= 0.5 (1 + 0.05) = 0.525 passes; largest growth 0.04.
  const auto pass = convergence_gate(q, 0.05);
  EXPECT_TRUE(pass.pass);
  EXPECT_NEAR(pass.value, 0.04, 1e-12);
  EXPECT_DOUBLE_EQ(*pass.limit, 0.05);
  EXPECT_FALSE(convergence_gate(q, 0.03).pass);  // 0.52 > 0.515
  // Units do not matter: the same study in percent passes and fails alike.
  const std::vector<ConvergencePoint> pct{{"coarse", 100.0, ""}, {"medium", 50.0, ""}, {"fine", 52.0, ""}};
  EXPECT_TRUE(convergence_gate(pct, 0.05).pass);
  EXPECT_FALSE(convergence_gate(pct, 0.03).pass);
  // Growing from 0 is infinite growth.
  EXPECT_FALSE(convergence_gate({{"a", 0.0, ""}, {"b", 1e-9, ""}}, 10.0).pass);
  EXPECT_TRUE(convergence_gate({{"a", 0.0, ""}, {"b", 0.0, ""}}, 0.0).pass);
  // A missing value makes the gate missing, with the run and reason named.
  auto gap = q;
  gap[1].missing = "run failed at t = 0.2 s";
  const auto missing = convergence_gate(gap, 1.0);
  EXPECT_FALSE(missing.pass);
  EXPECT_EQ(missing.missing, "run medium: run failed at t = 0.2 s");
  gap[1].missing.clear(), gap[1].q = std::nan("");
  EXPECT_FALSE(convergence_gate(gap, 1.0).pass);
  EXPECT_FALSE(convergence_gate({q[0]}, 1.0).pass);  // a single run
}

TEST(ValidationGates, ConvergenceGateAbsoluteFloorNearZero) {
  // An error that has levelled off near zero: 0.005 -> 0.007 is 40 % relative growth, which a
  // relative slack of 25 % fails; a floor of 0.01 in the metric's unit passes it, and not 0.02.
  const std::vector<ConvergencePoint> q{{"coarse", 0.08, ""}, {"medium", 0.005, ""}, {"fine", 0.007, ""}};
  EXPECT_FALSE(convergence_gate(q, 0.25).pass);
  EXPECT_TRUE(convergence_gate(q, 0.25, 0.01).pass);
  EXPECT_FALSE(convergence_gate({{"a", 0.005, ""}, {"b", 0.026, ""}}, 0.25, 0.02).pass);
}

TEST(ValidationGates, CountPerStepIsTheCounterOverTheRunsSteps) {
  // a cumulative counter of halved steps: 0, 1, 1, 3 over a run of 200 steps -> 1.5 %
  const TimeSeries counter{{0, 1, 2, 3}, {0, 1, 1, 3}};
  auto m = spec("count_per_step", 0.01);
  RunStatus run;
  run.steps = 200;
  const auto r = evaluate(m, &counter, {}, run);
  EXPECT_DOUBLE_EQ(r.value, 0.015);
  EXPECT_FALSE(r.pass);
  run.steps = 400;
  EXPECT_TRUE(evaluate(m, &counter, {}, run).pass);  // 0.75 %
  run.steps = 0;  // unknown: not passed
  const auto unknown = evaluate(m, &counter, {}, run);
  EXPECT_FALSE(unknown.pass);
  EXPECT_EQ(unknown.missing, "the run's step count is unknown");
}

TEST(ValidationGates, AWindowTheRunDoesNotReachIsNotMeasured) {
  // a run cut short at t = 4 s cannot be scored over a window to t = 10 s
  auto m = spec("max", 10.0);
  m.t_end = 10.0;
  const auto r = evaluate(m, &hat, {}, {});
  EXPECT_FALSE(r.pass);
  EXPECT_NE(r.missing.find("before the window's end"), std::string::npos);
  EXPECT_TRUE(r.window_not_reached);  // not measured: sweep --stability does not class it wrong
  // a window that starts after the run's end (no sample in it): not reached either, not "fewer
  // than two samples"
  m.t_start = 6.0;
  const auto later = evaluate(m, &hat, {}, {});
  EXPECT_TRUE(later.window_not_reached);
  EXPECT_NE(later.missing.find("before the window's start"), std::string::npos);
  m.t_end = 1e300;  // open-ended, from after the run's end
  EXPECT_TRUE(evaluate(m, &hat, {}, {}).window_not_reached);
  // a run that stopped numerically before the window: a failure, not an unmeasured window
  RunStatus stopped;
  stopped.failed = true;
  EXPECT_FALSE(evaluate(m, &hat, {}, stopped).window_not_reached);
  m.t_start = 0.0;
  m.t_end = 4.0;
  const auto inside = evaluate(m, &hat, {}, {});
  EXPECT_TRUE(inside.pass);
  EXPECT_FALSE(inside.window_not_reached);
}

TEST(ValidationGates, FirstCrossingTimeAndTailGrowth) {
  // first time the hat exceeds 1.5: linear between (1, 1) and (2, 2)
  auto m = spec("first_crossing_time");
  m.threshold = 1.5;
  EXPECT_DOUBLE_EQ(evaluate(m, &hat, {}, {}).value, 1.5);
  m.threshold = 5.0;
  const auto never = evaluate(m, &hat, {}, {});
  EXPECT_FALSE(never.pass);
  EXPECT_EQ(never.missing, "the probe never exceeds the threshold");
  // an energy that decays (1, 1, 0.5, 0.5) does not grow; one that doubles fails a limit of 1
  const TimeSeries decaying{{0, 1, 2, 3, 4}, {1, 1, 1, 0.5, 0.5}}, growing{{0, 1, 2, 3, 4}, {1, 1, 1, 2, 2}};
  auto g = spec("tail_growth", 1.0);
  g.tail_fraction = 0.5;  // mean over [2, 4] against mean over [0, 2] (both ends included)
  const auto d = evaluate(g, &decaying, {}, {});
  EXPECT_DOUBLE_EQ(d.value, (1 + 0.5 + 0.5) / 3.0);
  EXPECT_TRUE(d.pass);
  const auto up = evaluate(g, &growing, {}, {});
  EXPECT_DOUBLE_EQ(up.value, 5.0 / 3.0);
  EXPECT_FALSE(up.pass);
}

TEST(ValidationGates, EnergyCreatedIsTheLateGrowthOverTheReferencePeak) {
  // a created energy 0.5, 2, 1, 1.5, 3 at t = 0..4 while the structure's energy peaks at 10: over
  // the whole run (3 - 0.5) / 10; over its last half, t = 2..4, (3 - 1) / 10 (a start-up left out)
  const TimeSeries created{{0, 1, 2, 3, 4}, {0.5, 2.0, 1.0, 1.5, 3.0}};
  const Reference energy = curve({{0, 1, 2, 3, 4}, {0, 10, 4, 1, 1}});
  auto whole = spec("energy_created", 0.25);
  whole.tail_fraction = 1.0;
  const auto r = evaluate(whole, &created, energy, {});
  EXPECT_DOUBLE_EQ(r.value, 0.25);
  EXPECT_TRUE(r.pass);
  EXPECT_DOUBLE_EQ(r.measured, 0.25);  // the net change, (3 - 0.5) / 10
  EXPECT_EQ(signed_error_text(r), "net +0.25 (created)");
  auto late = spec("energy_created", 0.15);
  late.tail_fraction = 0.5;
  EXPECT_DOUBLE_EQ(evaluate(late, &created, energy, {}).value, 0.2);
  EXPECT_FALSE(evaluate(late, &created, energy, {}).pass);
  // an interface that removes energy: no gain to gate, and the net change says how much went
  const TimeSeries removed{{0, 1, 2, 3, 4}, {0.0, -0.5, -1.0, -0.8, -1.5}};
  const auto r2 = evaluate(whole, &removed, energy, {});
  EXPECT_DOUBLE_EQ(r2.value, 0.0);
  EXPECT_TRUE(r2.pass);
  EXPECT_DOUBLE_EQ(r2.measured, -0.15);
  EXPECT_EQ(signed_error_text(r2), "net -0.15 (removed)");
  const auto none = evaluate(whole, &created, curve({{0, 1, 2, 3, 4}, {0, 0, 0, 0, 0}}), {});
  EXPECT_FALSE(none.pass);
  EXPECT_NE(none.missing.find("never positive"), std::string::npos);
}

TEST(ValidationGates, CycleDriftComparesTheLastTwoWholeForcingCycles) {
  // an energy per cycle of sin^2 (mean 1/2 over any whole period 1) times a level that steps from 1
  // to 1.1 at t = 2: cycles counted back from t = 3 are [2, 3] (mean 0.55) and [1, 2] (0.5)
  TimeSeries e;
  for (int i = 0; i <= 3000; ++i) {
    const double t = i * 1e-3, s = std::sin(std::numbers::pi * t);
    e.t.push_back(t), e.y.push_back((t < 2.0 ? 1.0 : 1.1) * s * s);
  }
  Reference period;
  period.scalars["period"] = 1.0;
  auto m = spec("cycle_drift", 0.05);
  m.t_start = 0.5;  // leaves [0.5, 1] out: two whole cycles
  const auto r = evaluate(m, &e, period, {});
  ASSERT_EQ(r.cycle_means.size(), 2u);
  EXPECT_NEAR(r.cycle_means[0], 0.5, 1e-6);  // the piecewise-linear sampling's error, ~(pi dt)^2 / 6
  EXPECT_NEAR(r.cycle_means[1], 0.55, 1e-6);
  EXPECT_NEAR(r.value, 0.1, 1e-5);  // growing by 10 %: fails a 5 % limit
  EXPECT_FALSE(r.pass);
  EXPECT_EQ(signed_error_text(r).rfind("per cycle: 0.5", 0), 0u);
  m.t_start = 0.0;  // three whole cycles; the drift is still the last two's
  const auto three = evaluate(m, &e, period, {});
  EXPECT_EQ(three.cycle_means.size(), 3u);
  EXPECT_NEAR(three.value, 0.1, 1e-5);
  // a periodic energy does not drift
  TimeSeries steady = e;
  for (std::size_t i = 0; i < steady.size(); ++i) steady.y[i] = std::pow(std::sin(std::numbers::pi * steady.t[i]), 2);
  const auto flat = evaluate(m, &steady, period, {});
  EXPECT_NEAR(flat.value, 0.0, 1e-6);
  EXPECT_TRUE(flat.pass);
  // fewer than two whole cycles after t_start: not measured, with the reason
  m.t_start = 1.5;
  const auto one = evaluate(m, &e, period, {});
  EXPECT_FALSE(one.pass);
  EXPECT_EQ(one.missing, "fewer than two whole forcing cycles in the window");
}
