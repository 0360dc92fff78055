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
// ~0.3 N/m net between faces of ~35 N/m each).
// A rough force is the instability only if the structure takes part in it: with an energy limit
// (the staggered scheme's default, 0.5), the window's steps must also have created, in the
// interface's energy account, more than that share of the work the load did on the structure,
// sum |F . du|. The lag of a staggered step creates F . (du_n - du_n-1): for a motion resolved by N
// steps per period at most 2 sin(pi / N) of its work (0.5 at N = 12.4), for the period-2 mode twice
// it. Measured (session 17): the unstable staggered runs create 0.56-0.89 of it (hydrostatic_plate,
// rho_s = 8100 kg/m^3) and 0.34-1.38 (sloshing_baffle, 4400) from their first flagged step; the
// water's first impact on liao_2d's plate, whose rough force the signature alone flags at every
// density (1162-35 400 kg/m^3), at most 0.29 (the case's plate is raised later, at 0.359 s and 0.55,
// once it is wetted over its height: the cases' READMEs, "Stability envelope").
// Fast growth, the second test: the persistence test above cannot raise a linear instability that
// grows by 1.45x a step or faster before it saturates (the window's newest steps dominate its mean
// load; a series 1 + 0.01 (-g)^n was raised at steps 23-42 for g = 1.1-1.4, never within 60 for
// g >= 1.45; a real run then stopped on an inverted element or a NaN). So the monitor also raises
// when the force's step-to-step change F_n - F_n-1 has reversed its direction on each of the last
// growth_reversals steps while growing by at least growth_ratio each time (a period-2 mode whose
// amplitude doubles in three steps: a motion the step resolves turns once per half period, a
// ring or noise of steady amplitude does not grow), the newest r_n is above limit x the window's
// median load (the median: the newest steps do not dominate it), and the energy test holds over
// the steps there are. A series 1 + 0.001 (-g)^n is raised at n = 16, 9 and 6 for g = 1.45, 2 and
// 3, with its alternation at 0.38, 0.51 and 0.73 of the load: before the load changes sign, where
// a real run's p >= 0 clamp saturates it.
// No fluid or FE dependency (unit tests: the series alone).
#include <algorithm>
#include <array>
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
  /// The fast-growth test (header): reversals of F_n - F_n-1 in a row, each growing by this ratio.
  static constexpr int growth_reversals = 3;
  static constexpr double growth_ratio = 1.25;

  /// window: steps (>= 2); limit: r_n over the mean |F| [-]; limit <= 0 switches it off.
  /// energy_limit: the share of the window's interface work that the step must have created for
  /// the alarm to be raised [-]; <= 0: the force's signature alone.
  AlternationMonitor(int window, double limit, double energy_limit = 0)
      : window_(window), limit_(limit), energy_limit_(energy_limit) {}

  /// The force of the step just taken, the magnitude of the pressure forces on the interface's
  /// faces (0: take |force|), and the interface's energy account so far: the energy the
  /// partitioned step created and the work the load did on the structure, sum |F . du|
  /// (CouplingComponent). Returns the diagnostic when the series now shows the signature (then on
  /// every later call while it persists).
  std::optional<std::string> add(const Vec<dim>& force, double pressure_magnitude = 0, double energy_created = 0,
                                 double interface_work = 0) {
    if (limit_ <= 0) return std::nullopt;
    account_.push_back({energy_created, interface_work});
    if (static_cast<int>(account_.size()) > window_ + 1) account_.pop_front();
    forces_.push_back(force);
    if (forces_.size() > history) forces_.pop_front();
    const std::size_t f = forces_.size();
    if (f < 3) return std::nullopt;
    rough_.push_back(0.25 * (forces_[f - 1] - 2 * forces_[f - 2] + forces_[f - 3]).norm());
    size_.push_back(std::max(forces_[f - 1].norm(), pressure_magnitude));
    if (static_cast<int>(rough_.size()) > window_) rough_.pop_front(), size_.pop_front();
    if (auto growth = growing_alternation()) {
      const double created = created_share();
      if (!(energy_limit_ > 0) || created > energy_limit_) {
        std::ostringstream os;
        os << "the interface force's step-to-step change reversed its direction on each of the last "
           << growth_reversals << " steps, growing by " << *growth
           << "x a step (the added-mass instability of a partitioned step, growing fast); its second difference "
              "|F_n - 2 F_n-1 + F_n-2| / 4 is "
           << 100 * rough_.back() / median_load() << " % of the median load " << median_load()
           << (dim == 2 ? " N/m" : " N");
        if (energy_limit_ > 0)
          os << ", and the step created " << 100 * created << " % of the interface work as energy (limit "
             << 100 * energy_limit_ << " %)";
        os << advice;
        return os.str();
      }
    }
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
    // The energy the window's steps created at the interface, over the work its load did: an
    // oscillation the structure takes part in pumps energy; a rough force on a structure whose
    // response stays smooth (a heavy plate under an impact's pressure noise) does not.
    const double created = created_share();
    if (energy_limit_ > 0 && !(created > energy_limit_)) return std::nullopt;
    std::ostringstream os;
    os << "the interface force oscillates at the step's scale (the added-mass instability of a partitioned "
          "step): on "
       << rough_steps << " of the last " << window_ << " steps its second difference |F_n - 2 F_n-1 + F_n-2| / 4 exceeded "
       << 100 * limit_ << " % of the mean load " << mean_force << (dim == 2 ? " N/m" : " N")
       << " (the larger of |F| and the faces' pressure force; mean "
       << 100 * mean_rough / mean_force
       << " %), not decaying";
    if (energy_limit_ > 0)
      os << ", and the step created " << 100 * created << " % of the window's interface work as energy (limit "
         << 100 * energy_limit_ << " %)";
    os << advice;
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
    std::vector<double> created, work;
    for (const auto& e : account_) created.push_back(e[0]), work.push_back(e[1]);
    a.doubles("alternation/energy_created", created);
    a.doubles("alternation/interface_work", work);
    if (!a.loading()) return;
    if (forces.size() > history || rough.size() != size.size() || static_cast<int>(rough.size()) > window_ ||
        created.size() != work.size() || static_cast<int>(created.size()) > window_ + 1)
      throw InputError(a.file(), "alternation", "holds a series that a window of " + std::to_string(window_) +
                                                    " steps cannot have (another alternation_window?)");
    forces_.assign(forces.begin(), forces.end());
    rough_.assign(rough.begin(), rough.end());
    size_.assign(size.begin(), size.end());
    account_.clear();
    for (std::size_t k = 0; k < created.size(); ++k) account_.push_back({created[k], work[k]});
  }

private:
  static constexpr std::size_t history = growth_reversals + 2;  // forces: growth_reversals + 1 changes
  static constexpr const char* advice =
      ": couple more strongly (scheme = \"iqn_ils\" or \"aitken\"), or the structure is too light for this "
      "scheme and step";

  /// The fast-growth test: the geometric mean growth of |F_n - F_n-1| when it has reversed its
  /// direction growth_reversals times in a row, each time by >= growth_ratio, and the newest r_n
  /// is above limit x the median load; nothing otherwise.
  std::optional<double> growing_alternation() const {
    const std::size_t f = forces_.size();
    if (f < history) return std::nullopt;
    Vec<dim> later = forces_[f - 1] - forces_[f - 2];
    const double newest = later.norm();
    for (std::size_t k = f - 2; k + growth_reversals + 1 > f - 1; --k) {
      const Vec<dim> earlier = forces_[k] - forces_[k - 1];
      if (!(later.dot(earlier) < 0) || !(later.norm() >= growth_ratio * earlier.norm())) return std::nullopt;
      later = earlier;
    }
    const double load = median_load();
    if (!(load > 0) || !(rough_.back() > limit_ * load)) return std::nullopt;
    return std::pow(newest / later.norm(), 1.0 / growth_reversals);
  }
  double median_load() const {
    std::vector<double> s(size_.begin(), size_.end());
    std::nth_element(s.begin(), s.begin() + s.size() / 2, s.end());
    return s[s.size() / 2];
  }
  /// The energy the account's steps created at the interface, over the work the load did (0 without work).
  double created_share() const {
    const double work = account_.back()[1] - account_.front()[1];
    return work > 0 ? (account_.back()[0] - account_.front()[0]) / work : 0.0;
  }

  int window_;
  double limit_, energy_limit_;
  std::deque<Vec<dim>> forces_;                   // the last `history`
  std::deque<double> rough_, size_;               // r_n and |F_n| over the window
  std::deque<std::array<double, 2>> account_;     // (energy created, interface work) after each step, window + 1
};

}  // namespace mpsfem::coupling
