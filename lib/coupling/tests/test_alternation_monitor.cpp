// The run-time alarm for the added-mass instability (coupling/alternation_monitor.hpp) on force
// series whose answer is known: a period-2 oscillation above and below the limit, the clamped
// 3-step cycle of hydrostatic_plate with CSS, a resolved oscillation, a single spike, a dry
// interface; and its series through a restart.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <utility>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "coupling/alternation_monitor.hpp"

using mpsfem::Vec;
using mpsfem::coupling::AlternationMonitor;

namespace {
/// Feeds F_n = (0, f(n)) for n = 0..steps-1; returns the first n that raised, or -1.
template <class F>
int first_alarm(AlternationMonitor<2>& m, F f, int steps) {
  for (int n = 0; n < steps; ++n)
    if (m.add(Vec<2>(0.0, f(n)))) return n;
  return -1;
}
}  // namespace

TEST(AlternationMonitor, RaisesAPeriodTwoOscillationAboveTheLimitAfterItsWindow) {
  AlternationMonitor<2> m(20, 0.2);
  // r_n = the half-amplitude, 30 % of the mean; 20 values of r need 22 forces: n = 21.
  EXPECT_EQ(first_alarm(m, [](int n) { return -19620.0 * (1 + 0.3 * (n % 2 ? -1 : 1)); }, 100), 21);
}

TEST(AlternationMonitor, KeepsQuietBelowTheLimit) {
  AlternationMonitor<2> m(20, 0.2);
  EXPECT_EQ(first_alarm(m, [](int n) { return -19620.0 * (1 + 0.15 * (n % 2 ? -1 : 1)); }, 1000), -1);
}

TEST(AlternationMonitor, RaisesTheClampedThreeStepCycleOfAStaggeredRun) {
  // hydrostatic_plate, CSS, ci: FIE 0, 1.2, 2.7, 0, 1.2, 2.2, ... (the p >= 0 clamp bounds it)
  const std::vector<double> cycle{0.0, 1.2, 2.7, 0.0, 1.2, 2.2};
  AlternationMonitor<2> m(20, 0.2);
  EXPECT_EQ(first_alarm(m, [&](int n) { return -19620.0 * cycle[n % cycle.size()]; }, 100), 21);
}

TEST(AlternationMonitor, KeepsQuietForAResolvedOscillation) {
  // 10 steps per period at 100 % of the mean: large, but resolved by the step (r <= 0.095 A).
  AlternationMonitor<2> m(20, 0.2);
  EXPECT_EQ(first_alarm(m, [](int n) { return 1.0 + std::sin(2 * M_PI * n / 10.0); }, 1000), -1);
}

TEST(AlternationMonitor, KeepsQuietForASingleSpike) {
  // an impact's one-step pressure spike of 20 x the load: 3 rough steps, not half the window
  AlternationMonitor<2> m(20, 0.2);
  EXPECT_EQ(first_alarm(m, [](int n) { return n == 40 ? 20.0 : 1.0; }, 200), -1);
}

TEST(AlternationMonitor, KeepsQuietForADecayingRingButRaisesAGrowingOne) {
  // 60 % half-amplitude, x0.97 per step: 26 % down over 10 steps (the rule: 20 %) -> quiet
  AlternationMonitor<2> decaying(20, 0.2);
  EXPECT_EQ(first_alarm(decaying, [](int n) { return 1.0 + 0.6 * std::pow(0.97, n) * (n % 2 ? -1 : 1); }, 40), -1);
  // x1.03 per step: growing -> raised as soon as the window is full
  AlternationMonitor<2> growing(20, 0.2);
  EXPECT_EQ(first_alarm(growing, [](int n) { return 1.0 + 0.3 * std::pow(1.03, n) * (n % 2 ? -1 : 1); }, 40), 21);
}

TEST(AlternationMonitor, RaisesAFastGrowthBeforeItSaturates) {
  // F_n = 1 + 0.001 (-g)^n: a linear instability of gain g from a small seed. The persistence test
  // alone never raised g >= 1.45 within 60 steps; the fast-growth test raises it while its
  // alternation 0.001 g^n is still below the load (the load has not changed sign: no clamp yet).
  for (const auto& [g, expected] : {std::pair{1.45, 16}, std::pair{2.0, 9}, std::pair{3.0, 6}}) {
    AlternationMonitor<2> m(20, 0.2);
    const int raised = first_alarm(m, [g = g](int n) { return 1.0 + 1e-3 * std::pow(-g, n); }, 60);
    EXPECT_EQ(raised, expected) << "gain " << g;
    EXPECT_LT(1e-3 * std::pow(g, raised), 1.0) << "gain " << g << ": raised only after it saturated";
  }
  // below growth_ratio a step (1.2: x1.73 in three steps) it is the persistence test's, once the
  // window is full; before this test, such a series was raised there too (steps 23-42 for 1.1-1.4)
  AlternationMonitor<2> slow(20, 0.2);
  EXPECT_GE(first_alarm(slow, [](int n) { return 1.0 + 0.05 * std::pow(-1.2, n); }, 60), 21);
}

TEST(AlternationMonitor, TheFastGrowthTestNeedsThePumpedEnergyToo) {
  // the gain-2 series: raised at n = 9 when the step created 0.8 of the interface work, not when
  // it created 0.3 (then the growth runs on until the window's persistence test, which the energy
  // limit holds back too); a steady period-2 ring (no growth) is the persistence test's alone
  for (const double share : {0.8, 0.3}) {
    AlternationMonitor<2> m(20, 0.2, 0.5);
    int raised = -1;
    for (int n = 0; n < 30 && raised < 0; ++n)
      if (m.add(Vec<2>(0.0, 1.0 + 1e-3 * std::pow(-2.0, n)), 0.0, share * n, 1.0 * n)) raised = n;
    EXPECT_EQ(raised, share > 0.5 ? 9 : -1) << "created share " << share;
  }
  // the diagnostic names the test and the growth
  AlternationMonitor<2> m(20, 0.2);
  std::optional<std::string> what;
  for (int n = 0; n < 30 && !what; ++n) what = m.add(Vec<2>(0.0, 1.0 + 1e-3 * std::pow(-2.0, n)));
  ASSERT_TRUE(what);
  EXPECT_NE(what->find("reversed its direction"), std::string::npos) << *what;
  EXPECT_NE(what->find("growing by 2x"), std::string::npos) << *what;
}

TEST(AlternationMonitor, WithAnEnergyLimitRaisesOnlyWhatThePartitionedStepPumps) {
  // the period-2 force of the first test; cumulative interface work 1 J per step, and the step's
  // created energy a share of it: 0.8 is raised when the window is full, 0.3 (and none) is not
  const auto f = [](int n) { return Vec<2>(0.0, -19620.0 * (1 + 0.3 * (n % 2 ? -1 : 1))); };
  for (const double share : {0.8, 0.3, 0.0}) {
    AlternationMonitor<2> m(20, 0.2, 0.5);
    int raised = -1;
    for (int n = 0; n < 200 && raised < 0; ++n)
      if (m.add(f(n), 0.0, share * n, 1.0 * n)) raised = n;
    EXPECT_EQ(raised, share > 0.5 ? 21 : -1) << "created share " << share;
  }
  // a structure that does not move (no interface work): nothing pumped, quiet
  AlternationMonitor<2> still(20, 0.2, 0.5);
  EXPECT_EQ(first_alarm(still, [](int n) { return 1.0 + 0.9 * (n % 2 ? -1 : 1); }, 100), -1);
}

TEST(AlternationMonitor, KeepsQuietForADryInterface) {
  AlternationMonitor<2> m(20, 0.2);
  EXPECT_EQ(first_alarm(m, [](int) { return 0.0; }, 100), -1);
}

TEST(AlternationMonitor, ALimitOfZeroSwitchesItOff) {
  AlternationMonitor<2> m(20, 0.0);
  EXPECT_EQ(first_alarm(m, [](int n) { return 1.0 + 0.9 * (n % 2 ? -1 : 1); }, 100), -1);
}

TEST(AlternationMonitor, MeasuresATwoFacedInterfaceAgainstItsFacesPressureForce) {
  // a baffle wetted on both faces: a net force of 0.3 N/m whose MPS noise alternates by 50 % of
  // it, while each face carries 35 N/m. Against the net force it is the signature; against the
  // faces' 70 N/m of pressure force it is 0.2 % and quiet. A real instability grows past that too.
  const auto noisy = [](int n) { return 0.3 * (1 + 0.5 * (n % 2 ? -1 : 1)); };
  AlternationMonitor<2> net(20, 0.2), faces(20, 0.2);
  int net_alarm = -1, faces_alarm = -1;
  for (int n = 0; n < 200; ++n) {
    if (net_alarm < 0 && net.add(Vec<2>(noisy(n), 0.0))) net_alarm = n;
    if (faces_alarm < 0 && faces.add(Vec<2>(noisy(n), 0.0), 70.0)) faces_alarm = n;
  }
  EXPECT_EQ(net_alarm, 21);
  EXPECT_EQ(faces_alarm, -1);
  AlternationMonitor<2> growing(20, 0.2);
  int grown = -1;
  for (int n = 0; n < 200 && grown < 0; ++n)
    if (growing.add(Vec<2>(0.3 + 0.3 * std::pow(1.1, n) * (n % 2 ? -1 : 1), 0.0), 70.0)) grown = n;
  EXPECT_GT(grown, 21);  // once its alternation reaches 20 % of the faces' load
  EXPECT_LT(grown, 80);
}

namespace {
// An in-memory StateArchive: what a checkpoint holds, without HDF5 (io/ is not a dependency here).
class MemoryArchive final : public mpsfem::StateArchive {
public:
  bool load = false;
  bool loading() const override { return load; }
  const std::string& file() const override { return file_; }
  void doubles(const std::string& name, std::vector<double>& v) override { io(d_, name, v); }
  void int64s(const std::string& name, std::vector<std::int64_t>& v) override { io(i_, name, v); }
  void uint32s(const std::string& name, std::vector<std::uint32_t>& v) override { io(u_, name, v); }
  void bytes(const std::string& name, std::vector<std::uint8_t>& v) override { io(b_, name, v); }

private:
  std::string file_ = "memory";
  std::map<std::string, std::vector<double>> d_;
  std::map<std::string, std::vector<std::int64_t>> i_;
  std::map<std::string, std::vector<std::uint32_t>> u_;
  std::map<std::string, std::vector<std::uint8_t>> b_;
  template <class T> void io(std::map<std::string, std::vector<T>>& m, const std::string& name, std::vector<T>& v) {
    if (!load) m[path(name)] = v;
    else v = m.at(path(name));
  }
  [[noreturn]] void size_error(const std::string& name, std::size_t) const override {
    throw std::runtime_error("size of " + name);
  }
};
}  // namespace

TEST(AlternationMonitor, ARestartedRunRaisesAtTheSameStep) {
  // the clamped CSS cycle, raised at n = 21 uninterrupted; a checkpoint at n = 12, inside the window
  const std::vector<double> cycle{0.0, 1.2, 2.7, 0.0, 1.2, 2.2};
  const auto f = [&](int n) { return Vec<2>(0.0, -19620.0 * cycle[n % cycle.size()]); };
  AlternationMonitor<2> before(20, 0.2);
  for (int n = 0; n <= 12; ++n) ASSERT_FALSE(before.add(f(n)));
  MemoryArchive a;
  before.archive(a);
  a.load = true;
  AlternationMonitor<2> restarted(20, 0.2), fresh(20, 0.2);  // fresh: the restart before this fix
  restarted.archive(a);
  int raised = -1, raised_fresh = -1;
  for (int n = 13; n < 100 && raised < 0; ++n)
    if (restarted.add(f(n))) raised = n;
  for (int n = 13; n < 100 && raised_fresh < 0; ++n)
    if (fresh.add(f(n))) raised_fresh = n;
  EXPECT_EQ(raised, 21);
  EXPECT_EQ(raised_fresh, 34);  // a window refilled from the restart: 13 steps late
  // with the energy share: the account's window is in the archive too (created 0.8 of the work)
  AlternationMonitor<2> energy_before(20, 0.2, 0.5), energy_restarted(20, 0.2, 0.5);
  for (int n = 0; n <= 12; ++n) ASSERT_FALSE(energy_before.add(f(n), 0.0, 0.8 * n, n));
  MemoryArchive e;
  energy_before.archive(e);
  e.load = true;
  energy_restarted.archive(e);
  int raised_energy = -1;
  for (int n = 13; n < 100 && raised_energy < 0; ++n)
    if (energy_restarted.add(f(n), 0.0, 0.8 * n, n)) raised_energy = n;
  EXPECT_EQ(raised_energy, 21);
  // a stored window longer than this monitor's is refused, naming the archive
  AlternationMonitor<2> shorter(5, 0.2);
  EXPECT_THROW(shorter.archive(a), mpsfem::InputError);
}
