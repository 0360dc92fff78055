#include "validation/src/gates.hpp"

#include <algorithm>
#include <iomanip>
#include <sstream>

#include "validation/src/metrics.hpp"

namespace mpsfem::validation {
namespace {

// A scalar of the reference (an analytical solution's `key`, or a published value), else the
// value the caller derives from the curve.
std::optional<double> scalar_or(const Reference& r, const std::string& key, std::optional<double> from_curve) {
  auto it = r.scalars.find(key);
  if (it != r.scalars.end()) return it->second;
  if (r.scalars.count("value")) return r.scalars.at("value");
  return from_curve;
}

std::optional<double> finite(double v) { return std::isfinite(v) ? std::optional<double>(v) : std::nullopt; }

// Computes res.value, or res.measured and res.reference_value of a relative error; sets res.missing
// when the data does not define the metric.
void compute(const MetricSpec& m, const TimeSeries& d, const Reference& ref, const Reference& upper, long steps,
             MetricResult& res) {
  const TimeSeries ref_window = ref.curve.window(m.t_start, m.t_end);
  // `why` explains a missing measured value or reference (a missing reference scalar already has its reason).
  const auto set_relative = [&](std::optional<double> measured, std::optional<double> reference,
                                const std::string& why = "") {
    if (measured && reference) res.measured = *measured, res.reference_value = *reference;
    else if (res.missing.empty()) res.missing = why;
  };
  const auto reference_scalar = [&](const std::string& key, std::optional<double> from_curve = std::nullopt) {
    const auto v = scalar_or(ref, key, from_curve);
    if (!v) res.missing = "the reference gives no " + key;
    return v;
  };
  const double t0 = d.t.front(), t1 = d.t.back();
  if (m.kind == "period_rel_error") {
    set_relative(oscillation_period(d), scalar_or(ref, "period", oscillation_period(ref.curve)),
                 "no whole oscillation cycle (fewer than two upward crossings)");
  } else if (m.kind == "amplitude_rel_error") {
    set_relative(oscillation_amplitude(d), scalar_or(ref, "amplitude", oscillation_amplitude(ref.curve)),
                 "no whole oscillation cycle (fewer than two upward crossings)");
  } else if (m.kind == "rmse") {
    if (ref.curve.empty()) {
      if (const auto d0 = reference_scalar("steady_value")) res.value = rmse_constant(d, *d0, t0, t1);
    } else {
      res.value = rmse(d, ref.curve, std::max(t0, ref.curve.t.front()), std::min(t1, ref.curve.t.back()));
    }
  } else if (m.kind == "rmse_to_value") {
    if (const auto d0 = reference_scalar("steady_value")) res.value = rmse_constant(d, *d0, t0, t1);
  } else if (m.kind == "epsilon_percent") {
    res.value = epsilon_percent(d, ref.curve);
  } else if (m.kind == "peak_rel_error") {
    set_relative(peak(d), reference_scalar("peak", finite(peak(ref.curve))));
  } else if (m.kind == "tail_mean_rel_error") {
    // against a steady value, or a reference curve's own tail mean over the same fraction (e.g. a
    // probe of another run of the validation: a 3D model against the 2D one)
    set_relative(tail_mean(d, m.tail_fraction),
                 reference_scalar("steady_value", ref.curve.empty() ? std::nullopt
                                                                    : finite(tail_mean(ref.curve, m.tail_fraction))));
  } else if (m.kind == "tail_mean") {
    res.value = tail_mean(d, m.tail_fraction);
  } else if (m.kind == "tail_std") {
    res.value = tail_std(d, m.tail_fraction);
  } else if (m.kind == "mean_rel_error") {
    set_relative(tail_mean(d, 1.0), reference_scalar("value"));
  } else if (m.kind == "max") {
    res.value = peak(d);
  } else if (m.kind == "min") {
    res.value = trough(d);
  } else if (m.kind == "min_time") {
    res.value = trough_time(d);
  } else if (m.kind == "max_abs") {
    TimeSeries a = d;
    for (auto& y : a.y) y = std::abs(y);
    res.value = peak(a);
  } else if (m.kind == "max_over_reference") {
    if (const auto v = reference_scalar("value")) res.value = peak(d) / *v;
  } else if (m.kind == "range") {
    res.value = peak(d) - trough(d);
  } else if (m.kind == "arrival_time_error") {
    const auto ta = first_crossing(d, m.threshold), tr = first_crossing(ref_window, m.threshold);
    set_relative(ta, tr, ta ? "the reference never exceeds the threshold" : "the probe never exceeds the threshold");
  } else if (m.kind == "impulse_rel_error") {
    set_relative(integral(d), integral(ref_window));
  } else if (m.kind == "peak_time") {
    res.value = peak_time(d);
  } else if (m.kind == "peak_time_rel_error") {
    set_relative(peak_time(d), finite(peak_time(ref_window)), "the reference curve has no sample in the window");
  } else if (m.kind == "band_fraction") {
    res.value = band_fraction(d, ref.curve, upper.curve);
    if (!std::isfinite(res.value)) res.missing = "no sample of the probe in the window lies inside both curves' spans";
  } else if (m.kind == "peak_over_reference_peak") {
    res.value = peak(d) / peak(ref_window);
  } else if (m.kind == "first_crossing_time") {
    if (const auto t = first_crossing(d, m.threshold)) res.value = *t;
    else res.missing = "the probe never exceeds the threshold";
  } else if (m.kind == "energy_created") {
    // the energy gained over the last tail_fraction of the window (after a start-up), over the
    // reference's peak in the whole window
    const TimeSeries tail = d.window(t1 - m.tail_fraction * (t1 - t0), t1);
    const double scale = peak(ref_window);
    if (scale > 0.0 && !tail.empty()) {
      res.value = (peak(tail) - tail.y.front()) / scale;
      // reported beside it, signed: the tail's net change (< 0: the interface removed energy)
      res.measured = (tail.y.back() - tail.y.front()) / scale;
    } else res.missing = "the reference (an energy) is never positive in the window";
  } else if (m.kind == "tail_growth") {
    res.value = tail_growth(d, m.tail_fraction);
    if (!std::isfinite(res.value)) res.missing = "the earlier part's mean is zero or has no sample";
  } else if (m.kind == "cycle_drift") {
    // the last whole cycle's mean against the one before it, signed (> 0: growing)
    if (const auto T = reference_scalar("period")) {
      res.cycle_means = cycle_means(d, *T);
      const auto& e = res.cycle_means;
      if (e.size() < 2) res.missing = "fewer than two whole forcing cycles in the window";
      else if (e[e.size() - 2] == 0.0) res.missing = "the probe's mean over the next-to-last cycle is zero";
      else res.value = e.back() / e[e.size() - 2] - 1.0;
    }
  } else if (m.kind == "count_per_step") {
    if (steps > 0) res.value = res.measured = d.y.back() / static_cast<double>(steps);
    else res.missing = "the run's step count is unknown";
  }
}

}  // namespace

MetricResult evaluate(const MetricSpec& m, const TimeSeries* probe, const Reference& ref, const RunStatus& run,
                      const Reference& upper) {
  MetricResult res;
  res.name = m.name;
  res.kind = m.kind;
  res.run = run.name;
  res.definition = m.definition();
  res.why = m.why;
  res.limit = m.limit;
  res.range = m.range;
  if (!m.reference.empty()) res.reference = ref.missing.empty() ? ref.description : ref.missing;
  if (!m.reference_upper.empty()) res.reference += "; upper: " + (upper.missing.empty() ? upper.description : upper.missing);
  if (!run.missing.empty()) {
    res.missing = run.missing;
    return res;
  }
  if (!probe) {
    res.missing = "no probe named '" + m.probe + "' in this run";
    return res;
  }
  // A window the run does not reach is not measured (a run cut short by --set time.end would
  // otherwise score its RMSE over the part it has).
  if (probe->t.size() >= 2) {
    const double dt = probe->t.back() - probe->t[probe->t.size() - 2];
    const bool before_start = probe->t.back() < m.t_start;
    if (before_start || (m.t_end < 1e299 && probe->t.back() + 1.5 * dt < m.t_end)) {
      std::ostringstream os;
      os << "the run ends at t = " << probe->t.back() << " s, before the window's "
         << (before_start ? "start " : "end ") << (before_start ? m.t_start : m.t_end) << " s";
      res.missing = os.str();
      res.window_not_reached = !run.failed;
      return res;
    }
  }
  const TimeSeries d = probe->window(m.t_start, m.t_end);
  if (d.size() < 2) {
    res.missing = "fewer than two samples of '" + m.probe + "' in the window";
    return res;
  }
  for (const auto* r : {&ref, &upper})
    if (!r->missing.empty()) {
      res.missing = r->missing;
      return res;
    }
  compute(m, d, ref, upper, run.steps, res);
  // the relative errors: |measured - reference| / |reference|
  if (std::isfinite(res.reference_value)) res.value = std::abs(res.measured - res.reference_value) / std::abs(res.reference_value);
  if (!std::isfinite(res.measured)) res.measured = res.value;
  // A stopped run fails its gates, but its value over the part it computed is still reported.
  if (run.failed) {
    std::ostringstream os;
    os << "run failed at t = " << run.simulated_time_s << " s (value over the computed part only): " << run.failure;
    res.missing = os.str();
  }
  apply_gate(m, res);
  return res;
}

void apply_gate(const MetricSpec& m, MetricResult& res) {
  if (!std::isfinite(res.value) && res.missing.empty()) res.missing = "metric is not finite";
  res.pass = false;
  if (res.missing.empty()) {
    if (m.limit) res.pass = res.value <= *m.limit;
    else if (m.range) res.pass = res.value >= m.range->first && res.value <= m.range->second;
    else res.pass = true;  // reported, not gated
  }
}

std::optional<double> signed_error(const MetricResult& m) {
  if (!is_relative_error(m.kind) || !std::isfinite(m.measured) || !std::isfinite(m.reference_value)) return std::nullopt;
  return (m.measured - m.reference_value) / std::abs(m.reference_value);
}

std::string signed_error_text(const MetricResult& m) {
  std::ostringstream os;
  if (m.kind == "energy_created" && std::isfinite(m.measured)) {
    os << "net " << std::showpos << std::setprecision(4) << m.measured << std::noshowpos << " ("
       << (m.measured < 0 ? "removed" : "created") << ")";
    return os.str();
  }
  if (m.kind == "cycle_drift" && !m.cycle_means.empty()) {
    os << std::setprecision(4) << "per cycle:";
    for (double e : m.cycle_means) os << ' ' << e;
    return os.str();
  }
  const auto e = signed_error(m);
  if (!e) return "";
  os << std::showpos << std::setprecision(4) << *e << std::noshowpos << " ("
     << (*e == 0.0 ? "exact" : is_time_error(m.kind) ? (*e < 0 ? "early" : "late") : (*e < 0 ? "below" : "above")) << ")";
  return os.str();
}

MetricResult convergence_gate(const std::vector<ConvergencePoint>& points, double relative_slack, double absolute_slack) {
  MetricResult g;
  g.limit = relative_slack;
  for (const auto& p : points) {
    if (!g.missing.empty()) break;
    if (!p.missing.empty()) g.missing = "run " + p.run + ": " + p.missing;
    else if (!std::isfinite(p.q)) g.missing = "run " + p.run + ": the quantity is not finite";
  }
  if (points.size() < 2 && g.missing.empty()) g.missing = "fewer than two runs in the study";
  if (!g.missing.empty()) return g;
  g.value = -INFINITY;
  bool pass = true;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const double a = points[i].q, b = points[i + 1].q;
    pass = pass && b <= a + std::max(relative_slack * std::abs(a), absolute_slack);
    g.value = std::max(g.value, a != 0.0 ? (b - a) / std::abs(a) : (b > 0.0 ? INFINITY : 0.0));
  }
  g.pass = pass;
  return g;
}

}  // namespace mpsfem::validation
