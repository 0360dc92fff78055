#pragma once
// The gate logic, free of runs and files: one metric of one run from its probe series and its
// resolved reference(s), and the convergence gate of one metric over a refinement study.
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/time_series.hpp"
#include "validation/src/plan.hpp"

namespace mpsfem::validation {

/// A reference as a metric sees it: a curve (a file's, an analytical solution's), the scalars of
/// an analytical solution (period, amplitude, steady_value, peak) or a published "value".
struct Reference {
  TimeSeries curve;
  std::map<std::string, double> scalars;
  std::string description;
  std::string missing;  // non-empty: why it is not available (the metric is then not passed)
};

/// What the gate needs to know about the run besides its probes.
struct RunStatus {
  std::string name = "base";
  bool failed = false;  // stopped numerically: its gates fail, its values are still reported
  std::string failure;
  double simulated_time_s = std::nan("");
  long steps = 0;  // steps taken (count_per_step); 0: unknown
  std::string missing;  // non-empty: the run's data is unavailable (e.g. its folder was not found)
};

struct MetricResult {
  std::string name, kind, run, definition, reference, why, missing;
  double value = std::nan("");
  double measured = std::nan("");         // the quantity the error is of (a period, an amplitude, a mean)
  double reference_value = std::nan("");  // the reference's value of it (the sign of an error is measured vs this)
  std::vector<double> cycle_means;        // cycle_drift: the probe's mean per whole forcing cycle, oldest first
  std::optional<double> limit;
  std::optional<std::pair<double, double>> range;
  bool pass = false;
  /// The run ended (without failing) before the metric's window did: not measured, and not a
  /// measurement that failed (sweep --stability keeps such a run's class, listing the metric).
  bool window_not_reached = false;
};

/// The metric `m` of one run. `probe`: the run's series named m.probe (nullptr: the run has no such
/// probe); `ref`: m.reference resolved (ignored when the metric has none); `upper`:
/// m.reference_upper resolved (band_fraction). Not passed, with the reason in `missing`, when
/// the run's data or a reference is unavailable, the value is not finite or the run failed.
/// res.pass from res.value and the metric's limit or range (false while res.missing says why).
void apply_gate(const MetricSpec& m, MetricResult& res);

MetricResult evaluate(const MetricSpec& m, const TimeSeries* probe, const Reference& ref, const RunStatus& run,
                      const Reference& upper = {});

/// (measured - reference_value) / |reference_value| of a relative error; nullopt for other kinds.
std::optional<double> signed_error(const MetricResult& m);
/// The signed error with its direction: "+0.003152 (late)", "-0.1 (below)"; for energy_created the
/// window's signed net change, "net -0.0015 (removed)"; for cycle_drift the means per cycle,
/// "per cycle: 0.01 0.012"; "" when none.
std::string signed_error_text(const MetricResult& m);

/// One run's quantity in a convergence study (coarse to fine).
struct ConvergencePoint {
  std::string run;
  double q = std::nan("");
  std::string missing;  // non-empty: q is unavailable and why
};
/// Passes when every next finer q satisfies q_{i+1} <= q_i + max(relative_slack |q_i|, absolute_slack)
/// (absolute_slack in q's unit: a floor for quantities that level off near zero); its value is the
/// largest relative growth max_i (q_{i+1} - q_i) / |q_i| (infinite when q grows from 0), its limit
/// relative_slack. Missing (not passed) when fewer than two points or any point is missing.
MetricResult convergence_gate(const std::vector<ConvergencePoint>& points, double relative_slack,
                              double absolute_slack = 0.0);

}  // namespace mpsfem::validation
