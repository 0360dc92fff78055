#pragma once
// Error measures of a computed signal against a reference. Each is a plain function so that it
// can be tested on signals with a known answer.
#include <optional>
#include <string>
#include <vector>

#include "core/time_series.hpp"

namespace mpsfem::validation {

/// Upward crossings of the mean level over whole cycles (linear interpolation between samples),
/// found on the whole series. The level starts as the mean of all samples and is then the time
/// mean between the first and the last crossing, iterated until it settles: a truncated first or
/// last cycle neither biases the level nor drops a whole cycle. Fewer than two: no whole cycle.
std::vector<double> cycle_crossings(const TimeSeries& s);

/// Mean period over the whole cycles between cycle_crossings; nullopt when fewer than two crossings.
std::optional<double> oscillation_period(const TimeSeries& s);

/// Mean half peak-to-peak amplitude over the same whole cycles.
std::optional<double> oscillation_amplitude(const TimeSeries& s);

/// RMSE in the form of the paper's eq. (37): sqrt(mean_i (d(t_i) - ref(t_i))^2) over the samples of
/// `s` with t in [t0, t1]; `ref` is interpolated at the sample times.
double rmse(const TimeSeries& s, const TimeSeries& ref, double t0, double t1);
/// The same against a constant d0.
double rmse_constant(const TimeSeries& s, double d0, double t0, double t1);

/// RMS difference at the reference instants inside the computed range, divided by max |ref|, x 100.
/// The definition used for Table 3's epsilon (the paper leaves it undefined).
double epsilon_percent(const TimeSeries& s, const TimeSeries& ref);

/// Mean of s over the last `fraction` of its duration.
double tail_mean(const TimeSeries& s, double fraction);
/// Standard deviation of the samples over the last `fraction` of the series: how far a quantity
/// that should have settled (a force ratio, a deflection) still moves, e.g. step to step.
double tail_std(const TimeSeries& s, double fraction);

/// Mean over the last `fraction` of the series' span over the mean over the equally long part just
/// before it (fraction <= 0.5); NaN when that part is empty or its mean is zero.
double tail_growth(const TimeSeries& s, double fraction);

/// Time means of s over the whole cycles of length `period` that end at its last sample and start at
/// or after its first, [t_end - (k+1) T, t_end - k T], oldest first: the energy per forcing cycle of
/// a periodically forced response, counted back from where it is most nearly periodic.
std::vector<double> cycle_means(const TimeSeries& s, double period);

/// First time s exceeds `level` (linear interpolation); nullopt if never.
std::optional<double> first_crossing(const TimeSeries& s, double level);

/// Trapezoidal integral of s over its samples.
double integral(const TimeSeries& s);

/// Largest value of s (signed max), NaN when empty.
double peak(const TimeSeries& s);
/// Time of the (first) largest value of s, NaN when empty.
double peak_time(const TimeSeries& s);
/// The smallest sample and its time (the first of equal ones): a trough, the mirror of peak().
double trough(const TimeSeries& s);
double trough_time(const TimeSeries& s);

/// Fraction of the samples of s, among those inside both curves' time spans, that lie between
/// `lower` and `upper` (both interpolated at the sample times, bounds included); NaN when no
/// sample lies inside the spans.
double band_fraction(const TimeSeries& s, const TimeSeries& lower, const TimeSeries& upper);

/// Observed order of convergence from two errors: p = ln(e_coarse / e_fine) / ln(h_coarse / h_fine).
/// With the differences of three solutions at a constant ratio r, (|f1 - f2|, |f2 - f3|, r, 1) gives
/// Roache's p. nullopt unless both errors are > 0, h_coarse > h_fine and the error shrinks.
std::optional<double> observed_order(double e_coarse, double e_fine, double h_coarse, double h_fine);

/// Roache's grid convergence index of three solutions (Roache 1998, Verification and Validation in
/// Computational Science; Celik et al. 2008, J. Fluids Eng. 130:078001, for unequal ratios), as a
/// fraction of the finer solution of each pair.
struct GridConvergence {
  double p;                 // observed order from the three solutions
  double gci_fine;          // Fs |e21| / (r21^p - 1), e21 = (f_medium - f_fine) / f_fine, r21 = h_medium / h_fine
  double gci_coarse;        // Fs |e32| / (r32^p - 1), e32 = (f_coarse - f_medium) / f_medium, r32 = h_coarse / h_medium
  double asymptotic_ratio;  // gci_coarse / (r21^p gci_fine): ~1 in the asymptotic range. With p from the
                            // same three solutions it equals |f_fine / f_medium|.
};
/// p solves |f_coarse - f_medium| / |f_medium - f_fine| = r21^p (r32^p - 1) / (r21^p - 1) (a
/// solution f = f0 + C h^p); at r21 = r32 = r that is observed_order(|f_c - f_m|, |f_m - f_f|, r, 1).
/// nullopt when a difference or a finer solution is zero, the differences change sign
/// (oscillatory convergence), the h are not decreasing, or no p in (0, 50] fits; `why`, if given,
/// then says which.
std::optional<GridConvergence> grid_convergence_index(double f_coarse, double f_medium, double f_fine, double h_coarse,
                                                      double h_medium, double h_fine, double safety_factor = 1.25,
                                                      std::string* why = nullptr);

}  // namespace mpsfem::validation
