#include "validation/src/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace mpsfem::validation {
namespace {

double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / v.size(); }

std::vector<double> upward_crossings(const TimeSeries& s, double level) {
  std::vector<double> c;
  for (std::size_t i = 1; i < s.size(); ++i) {
    const double a = s.y[i - 1] - level, b = s.y[i] - level;
    if (a < 0.0 && b >= 0.0) c.push_back(s.t[i - 1] + (s.t[i] - s.t[i - 1]) * (-a) / (b - a));
  }
  return c;
}

// Time mean of the piecewise-linear s over [a, b].
double time_mean(const TimeSeries& s, double a, double b) {
  double sum = 0.0;
  for (std::size_t i = 1; i < s.size(); ++i) {
    const double t0 = std::max(s.t[i - 1], a), t1 = std::min(s.t[i], b);
    if (t1 <= t0) continue;
    const double slope = (s.y[i] - s.y[i - 1]) / (s.t[i] - s.t[i - 1]);
    sum += (s.y[i - 1] + slope * (0.5 * (t0 + t1) - s.t[i - 1])) * (t1 - t0);
  }
  return sum / (b - a);
}

}  // namespace

std::vector<double> cycle_crossings(const TimeSeries& s) {
  if (s.size() < 3) return {};
  double level = mean(s.y);
  auto c = upward_crossings(s, level);
  // A sine's level is exact after one pass; a few more settle a drifting or decaying signal.
  for (int pass = 0; pass < 10 && c.size() >= 2; ++pass) {
    const double next = time_mean(s, c.front(), c.back());
    if (next == level) break;
    level = next;
    c = upward_crossings(s, level);
  }
  return c;
}

std::optional<double> oscillation_period(const TimeSeries& s) {
  const auto c = cycle_crossings(s);
  if (c.size() < 2) return std::nullopt;
  return (c.back() - c.front()) / static_cast<double>(c.size() - 1);
}

std::optional<double> oscillation_amplitude(const TimeSeries& s) {
  const auto c = cycle_crossings(s);
  if (c.size() < 2) return std::nullopt;
  double sum = 0.0;
  for (std::size_t k = 0; k + 1 < c.size(); ++k) {
    const auto cycle = s.window(c[k], c[k + 1]);
    if (cycle.empty()) return std::nullopt;
    const auto [lo, hi] = std::minmax_element(cycle.y.begin(), cycle.y.end());
    sum += 0.5 * (*hi - *lo);
  }
  return sum / static_cast<double>(c.size() - 1);
}

double rmse(const TimeSeries& s, const TimeSeries& ref, double t0, double t1) {
  double sum = 0.0;
  long n = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.t[i] < t0 || s.t[i] > t1) continue;
    const double d = s.y[i] - ref.at(s.t[i]);
    sum += d * d;
    ++n;
  }
  return n ? std::sqrt(sum / n) : std::nan("");
}

double rmse_constant(const TimeSeries& s, double d0, double t0, double t1) {
  TimeSeries ref{{t0, t1}, {d0, d0}};
  return rmse(s, ref, t0, t1);
}

double epsilon_percent(const TimeSeries& s, const TimeSeries& ref) {
  if (s.empty()) return std::nan("");
  double sum = 0.0, max_ref = 0.0;
  long n = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    if (ref.t[i] < s.t.front() || ref.t[i] > s.t.back()) continue;
    const double d = s.at(ref.t[i]) - ref.y[i];
    sum += d * d;
    max_ref = std::max(max_ref, std::abs(ref.y[i]));
    ++n;
  }
  if (n == 0 || max_ref == 0.0) return std::nan("");
  return 100.0 * std::sqrt(sum / n) / max_ref;
}

double tail_mean(const TimeSeries& s, double fraction) {
  if (s.empty()) return std::nan("");
  const double t1 = s.t.back();
  const double t0 = t1 - fraction * (t1 - s.t.front());
  return mean(s.window(t0, t1).y);
}

double tail_std(const TimeSeries& s, double fraction) {
  if (s.empty()) return std::nan("");
  const double t1 = s.t.back();
  const auto y = s.window(t1 - fraction * (t1 - s.t.front()), t1).y;
  const double m = mean(y);
  double sum = 0.0;
  for (double v : y) sum += (v - m) * (v - m);
  return std::sqrt(sum / static_cast<double>(y.size()));
}

double tail_growth(const TimeSeries& s, double fraction) {
  if (s.size() < 2) return std::nan("");
  const double t1 = s.t.back(), w = fraction * (t1 - s.t.front());
  const auto late = s.window(t1 - w, t1).y, early = s.window(t1 - 2.0 * w, t1 - w).y;
  if (late.empty() || early.empty() || mean(early) == 0.0) return std::nan("");
  return mean(late) / mean(early);
}

std::vector<double> cycle_means(const TimeSeries& s, double period) {
  std::vector<double> means;
  if (s.size() < 2 || !(period > 0.0)) return means;
  const double t_end = s.t.back(), slack = 1e-9 * period;  // a cycle that starts on the first sample to round-off
  for (int k = 0; t_end - (k + 1) * period >= s.t.front() - slack; ++k)
    means.push_back(time_mean(s, std::max(s.t.front(), t_end - (k + 1) * period), t_end - k * period));
  std::reverse(means.begin(), means.end());
  return means;
}

std::optional<double> first_crossing(const TimeSeries& s, double level) {
  if (s.empty()) return std::nullopt;
  if (s.y.front() > level) return s.t.front();
  for (std::size_t i = 1; i < s.size(); ++i)
    if (s.y[i] > level) return s.t[i - 1] + (s.t[i] - s.t[i - 1]) * (level - s.y[i - 1]) / (s.y[i] - s.y[i - 1]);
  return std::nullopt;
}

double integral(const TimeSeries& s) {
  double sum = 0.0;
  for (std::size_t i = 1; i < s.size(); ++i) sum += 0.5 * (s.y[i] + s.y[i - 1]) * (s.t[i] - s.t[i - 1]);
  return sum;
}

double peak(const TimeSeries& s) {
  return s.empty() ? std::nan("") : *std::max_element(s.y.begin(), s.y.end());
}

double peak_time(const TimeSeries& s) {
  return s.empty() ? std::nan("") : s.t[std::max_element(s.y.begin(), s.y.end()) - s.y.begin()];
}

double trough(const TimeSeries& s) {
  return s.empty() ? std::nan("") : *std::min_element(s.y.begin(), s.y.end());
}

double trough_time(const TimeSeries& s) {
  return s.empty() ? std::nan("") : s.t[std::min_element(s.y.begin(), s.y.end()) - s.y.begin()];
}

double band_fraction(const TimeSeries& s, const TimeSeries& lower, const TimeSeries& upper) {
  if (lower.empty() || upper.empty()) return std::nan("");
  const double a = std::max(lower.t.front(), upper.t.front()), b = std::min(lower.t.back(), upper.t.back());
  long n = 0, inside = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.t[i] < a || s.t[i] > b) continue;
    ++n;
    inside += s.y[i] >= lower.at(s.t[i]) && s.y[i] <= upper.at(s.t[i]);
  }
  return n ? static_cast<double>(inside) / static_cast<double>(n) : std::nan("");
}

std::optional<double> observed_order(double e_coarse, double e_fine, double h_coarse, double h_fine) {
  if (!(e_fine > 0.0) || !(e_coarse > e_fine) || !(h_fine > 0.0) || !(h_coarse > h_fine)) return std::nullopt;
  return std::log(e_coarse / e_fine) / std::log(h_coarse / h_fine);
}

std::optional<GridConvergence> grid_convergence_index(double f_coarse, double f_medium, double f_fine, double h_coarse,
                                                      double h_medium, double h_fine, double safety_factor,
                                                      std::string* why) {
  const auto none = [why](const char* reason) {
    if (why) *why = reason;
    return std::nullopt;
  };
  const double e32 = f_coarse - f_medium, e21 = f_medium - f_fine;
  if (!(e32 != 0.0 && e21 != 0.0 && (e32 > 0.0) == (e21 > 0.0)))
    return none("a difference is zero or changes sign");
  if (!(f_fine != 0.0 && f_medium != 0.0)) return none("a finer solution is zero");
  if (!(h_fine > 0.0 && h_medium > h_fine && h_coarse > h_medium)) return none("the spacings do not decrease");
  const double r21 = h_medium / h_fine, r32 = h_coarse / h_medium, ratio = std::abs(e32 / e21);
  std::optional<double> p;
  if (std::abs(r21 - r32) <= 1e-12 * r21) {
    p = observed_order(std::abs(e32), std::abs(e21), r21, 1.0);
  } else {
    // ln of the differences' ratio of f0 + C h^p minus the measured one: increasing in p, so bisection.
    const auto F = [&](double q) {
      return q * std::log(r21) + std::log((std::pow(r32, q) - 1.0) / (std::pow(r21, q) - 1.0)) - std::log(ratio);
    };
    double lo = 1e-6, hi = 50.0;
    if (F(lo) > 0.0 || F(hi) < 0.0)
      return none("no order p > 0 fits the three: the differences shrink too slowly for these refinement ratios; "
                  "not in the asymptotic range");
    for (int i = 0; i < 200; ++i) (F(0.5 * (lo + hi)) < 0.0 ? lo : hi) = 0.5 * (lo + hi);
    p = 0.5 * (lo + hi);
  }
  if (!p) return none("no order p > 0 fits the three: the differences do not shrink; not in the asymptotic range");
  const double a21 = std::pow(r21, *p), a32 = std::pow(r32, *p);
  GridConvergence g{*p, safety_factor * std::abs(e21 / f_fine) / (a21 - 1.0),
                    safety_factor * std::abs(e32 / f_medium) / (a32 - 1.0), 0.0};
  g.asymptotic_ratio = g.gci_coarse / (a21 * g.gci_fine);
  return g;
}

}  // namespace mpsfem::validation
