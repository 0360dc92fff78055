#pragma once
// The signature of the added-mass instability of a partitioned step, watched at run time: an
// interface force that oscillates at the scale of the step. A loosely coupled (staggered) step
// whose structure is lighter than the fluid it moves overshoots the fixed point by the gain
// G = m_a / (m_s + gamma dt c + beta dt^2 k) every step (added mass m_a, Causin, Gerbeau & Nobile
// 2005; the Newmark step's effective mass in the denominator): for G > 1 the force's error grows
// with alternating sign, period 2 dt, until the fluid's p >= 0 clamp bounds it and it settles
// into an irregular cycle of 2-3 steps (hydrostatic_plate with CSS: 0, 1.2, 2.7, 0, 1.2, 2.2 x
// the load). A motion the step resolves cannot do that. Measure: the second difference
// r_n = |F_n - 2 F_(n-1) + F_(n-2)| / 4, which is the half-amplitude A of a period-2 oscillation
// and at most sin^2(pi / N) A for a sinusoid of N steps per period (0.095 A at N = 10). Raised
// when, over the last `window` steps, at least half have r_n > limit x the window's mean |F|:
// persistent, so a single-step pressure spike (3 steps of large r) is not enough; and not
// decaying (the window's second half has at least 0.8 x the first half's mean r), so a start-up
// transient near the stability limit that dies out (hydrostatic_plate with CSS at rho_s / rho_f =
// 10.8, dt = 1 ms: a 3-step ring of 0.55-2.0 x the load, down 30 % in 10 steps) runs on. A dry
// interface (F = 0) is never flagged. The load the roughness is measured against is the larger of
// |F| and the magnitude of the pressure forces on the interface's faces, sum_j p_j l0_j: on a
// structure wetted on both faces (a baffle in oil) the net force is a small difference of two large
// ones, and the fluid's pressure noise alone is many times 20 % of it (sloshing_baffle at rest:
// ~0.3 N/m net between faces of ~35 N/m each). No fluid or FE dependency (unit tests: the series alone).
#include <cmath>
#include <deque>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "core/state_archive.hpp"
#include "core/vec.hpp"

namespace mpsfem::coupling {

template <int dim>
class AlternationMonitor {
public:
  /// window: steps (>= 2); limit: r_n over the mean |F| [-]; limit <= 0 switches it off.
  AlternationMonitor(int window, double limit) : window_(window), limit_(limit) {}

  /// The force of the step just taken and the magnitude of the pressure forces on the interface's
  /// faces (0: take |force|). Returns the diagnostic when the series now shows the signature (then
  /// on every later call while it persists).
  std::optional<std::string> add(const Vec<dim>& force, double pressure_magnitude = 0) {
    if (limit_ <= 0) return std::nullopt;
    forces_.push_back(force);
    if (forces_.size() > 3) forces_.pop_front();
    if (forces_.size() < 3) return std::nullopt;
    rough_.push_back(0.25 * (forces_[2] - 2 * forces_[1] + forces_[0]).norm());
    size_.push_back(std::max(forces_[2].norm(), pressure_magnitude));
    if (static_cast<int>(rough_.size()) > window_) rough_.pop_front(), size_.pop_front();
    if (static_cast<int>(rough_.size()) < window_) return std::nullopt;
    double mean_force = 0, mean_rough = 0;
    for (int k = 0; k < window_; ++k) mean_force += size_[k], mean_rough += rough_[k];
    mean_force /= window_, mean_rough /= window_;
    if (!(mean_force > 0)) return std::nullopt;
    int rough_steps = 0;
    for (double r : rough_) rough_steps += r > limit_ * mean_force;
    if (2 * rough_steps < window_) return std::nullopt;
    double first = 0, second = 0;
    for (int k = 0; k < window_; ++k) (2 * k < window_ ? first : second) += rough_[k];
    if (second < 0.8 * first) return std::nullopt;  // decaying (equal halves for an even window)
    std::ostringstream os;
    os << "the interface force oscillates at the step's scale (the added-mass instability of a partitioned "
          "step): on "
       << rough_steps << " of the last " << window_ << " steps its second difference |F_n - 2 F_n-1 + F_n-2| / 4 exceeded "
       << 100 * limit_ << " % of the mean load " << mean_force << (dim == 2 ? " N/m" : " N")
       << " (the larger of |F| and the faces' pressure force; mean "
       << 100 * mean_rough / mean_force
       << " %), not decaying: couple more strongly (scheme = \"iqn_ils\" or \"aitken\"), or the structure is too light for "
          "this scheme and step";
    return os.str();
  }

  /// The series a restarted run continues from (the last three forces, the window's r_n and
  /// loads), so that the alarm is raised at the same step as in the uninterrupted run.
  void archive(StateArchive& a) {
    std::vector<Vec<dim>> forces(forces_.begin(), forces_.end());
    std::vector<double> rough(rough_.begin(), rough_.end()), size(size_.begin(), size_.end());
    a.vecs("alternation/forces", forces);
    a.doubles("alternation/roughness", rough);
    a.doubles("alternation/load", size);
    if (!a.loading()) return;
    if (forces.size() > 3 || rough.size() != size.size() || static_cast<int>(rough.size()) > window_)
      throw InputError(a.file(), "alternation", "holds a series that a window of " + std::to_string(window_) +
                                                    " steps cannot have (another alternation_window?)");
    forces_.assign(forces.begin(), forces.end());
    rough_.assign(rough.begin(), rough.end());
    size_.assign(size.begin(), size.end());
  }

private:
  int window_;
  double limit_;
  std::deque<Vec<dim>> forces_;      // the last three
  std::deque<double> rough_, size_;  // r_n and |F_n| over the window
};

}  // namespace mpsfem::coupling
