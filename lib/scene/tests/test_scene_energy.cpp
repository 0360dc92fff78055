// The interface energy account of a partitioned step (CouplingComponent::account_interface_energy):
// zero when the fluid saw the interface where the structure went; flat where the staggered scheme
// is stable and growing where it is not (the added-mass instability of a one-dof model).
#include <gtest/gtest.h>

#include "scene/coupling_component.hpp"

namespace mpsfem::scene {
namespace {

Eigen::VectorXd one(double x) { return Eigen::VectorXd::Constant(1, x); }

TEST(InterfaceEnergy, AConvergedStepCreatesNone) {
  CouplingComponent<2> c;
  double u = 0.0, F = 0.0;
  for (int n = 0; n < 50; ++n) {  // an arbitrary motion under an arbitrary load; the fluid saw u_n+1
    const double u_next = u + 1e-3 * std::sin(0.3 * n), F_next = -100.0 + 30.0 * std::cos(0.7 * n);
    c.account_interface_energy(one(F), one(F_next), one(u), one(u_next), one(u_next));
    u = u_next, F = F_next;
  }
  EXPECT_NEAR(c.interface_energy_error, 0.0, 1e-15);
}

// A one-dof structure (mass m_s, spring k, Newmark gamma = 1/2, beta = 1/4) under a suddenly applied
// load p0, wetted by an ideal fluid of added mass m_a, coupled by the staggered scheme of Causin,
// Gerbeau & Nobile's model problem: the fluid, placed at u_n, answers with p0 - m_a a_n, so that
// a_n+1 ~ -(m_a / m_s) a_n and the scheme is unstable from m_a = m_s. The account must stay flat
// after the start-up below that ratio and grow without bound above it.
struct StaggeredOscillator {
  double m_s = 1.0, k = 1.0e4, m_a = 0, dt = 1.0e-3, p0 = -1.0;  // omega dt = 0.1
  double u = 0, v = 0, a = 0, F = 0;
  CouplingComponent<2> c;
  double energy() const { return 0.5 * m_s * v * v + 0.5 * k * u * u; }
  void step() {
    const double F_next = p0 - m_a * a;  // the fluid saw the interface at u_n, accelerating at a_n
    const double h = 0.25 * dt * dt;
    const double u_next = (u + dt * v + h * a + h * F_next / m_s) / (1.0 + h * k / m_s);
    const double a_next = (F_next - k * u_next) / m_s;
    c.account_interface_energy(one(F), one(F_next), one(u), one(u_next), one(u));
    v += 0.5 * dt * (a + a_next), u = u_next, a = a_next, F = F_next;
  }
};

TEST(InterfaceEnergy, TheStaggeredLagFeedsTheAddedMassInstability) {
  for (const double ratio : {0.5, 1.5}) {
    StaggeredOscillator o;
    o.m_a = ratio * o.m_s;
    double peak = 0.0, half = 0.0;
    for (int n = 0; n < 300; ++n) {
      o.step();
      if (n < 150) peak = std::max(peak, o.energy());
      if (n == 149) half = o.c.interface_energy_error;
    }
    const double late = (o.c.interface_energy_error - half) / peak;  // created over the second half
    if (ratio < 1.0) EXPECT_LT(late, 0.01) << "m_a / m_s = " << ratio << ": the stable scheme created energy";
    else EXPECT_GT(late, 1.0e3) << "m_a / m_s = " << ratio << ": the added-mass instability created none";
  }
}

// The added-mass alarm (coupling/alternation_monitor.hpp) on the account: a force that alternates
// step to step is the instability only if the structure takes part in it and the lag pumps energy.
// An unstable staggered oscillator (m_a = 1.1 m_s) is raised once its growing period-2 mode carries
// the motion: the mode's move alternates, the fluid saw the last one, and the step creates up to
// twice the work (1.9 here from step ~90; 0.01-0.3 while the start-up's smooth swing dominates). A
// structure under an impact's pressure noise (the load alternating by +-30 % step to step, no
// added mass) keeps a smooth response, creates next to none (|share| <= 0.18), and is not flagged,
// though its force alone shows the signature from the first full window.
TEST(InterfaceEnergy, TheAlarmTellsTheInstabilityFromARoughLoadOnASmoothResponse) {
  const auto first_alarm = [](StaggeredOscillator& o, double energy_limit, bool noisy) {
    coupling::AlternationMonitor<2> m(20, 0.2, energy_limit);
    for (int n = 0; n < 300; ++n) {
      if (noisy) o.p0 = -1.0 * (1 + 0.3 * (n % 2 ? -1 : 1));
      o.step();
      if (m.add(Vec<2>(0.0, o.F), 0.0, o.c.interface_energy_error, o.c.interface_work)) return n;
    }
    return -1;
  };
  StaggeredOscillator unstable;
  unstable.m_a = 1.1 * unstable.m_s;  // a gain of 1.1 a step: faster growth saturates a real run's clamp
  const int raised = first_alarm(unstable, 0.5, false);
  EXPECT_GE(raised, 21);  // not before its window is full
  EXPECT_LT(raised, 100);  // share 0.44 at step 84, 1.25 at step 92
  StaggeredOscillator noise, noise_force_only;
  EXPECT_EQ(first_alarm(noise, 0.5, true), -1) << "a rough load on a smooth response was flagged";
  EXPECT_EQ(first_alarm(noise_force_only, 0.0, true), 21) << "the force alone should show the signature";
}

// A fast instability (m_a = 2-5 m_s: the error grows 2-5x a step; a real run's p >= 0 clamp
// saturates it within a few steps) must be raised by the alarm's fast-growth test as soon as its
// history allows (5 forces: step 4), with the staggered scheme's energy limit; the persistence
// test alone cannot judge before its window is full (step 21). A stable one (m_a < m_s) under the
// same sudden load rings down and is never raised.
TEST(InterfaceEnergy, TheAlarmRaisesAFastInstabilityWithinItsFirstSteps) {
  const auto first_alarm = [](double ratio, int steps) {
    StaggeredOscillator o;
    o.m_a = ratio * o.m_s;
    coupling::AlternationMonitor<2> m(20, 0.2, 0.5);
    for (int n = 0; n < steps; ++n) {
      o.step();
      if (m.add(Vec<2>(0.0, o.F), 0.0, o.c.interface_energy_error, o.c.interface_work)) return n;
    }
    return -1;
  };
  for (const double ratio : {2.0, 3.0, 5.0}) {
    const int raised = first_alarm(ratio, 100);
    EXPECT_GE(raised, 4) << "m_a / m_s = " << ratio;
    EXPECT_LE(raised, 6) << "m_a / m_s = " << ratio << ": the fast growth was not raised within its first steps";
  }
  for (const double ratio : {0.5, 0.9}) EXPECT_EQ(first_alarm(ratio, 300), -1) << "m_a / m_s = " << ratio;
}

TEST(InterfaceEnergy, TheInterfaceWorkIsTheLoadsWorkOnTheStructureInMagnitude) {
  CouplingComponent<2> c;  // Newmark's load average times the structure's own move, summed in magnitude
  c.account_interface_energy(one(-100.0), one(-200.0), one(0.0), one(-1e-4), one(0.0));
  c.account_interface_energy(one(-200.0), one(-100.0), one(-1e-4), one(0.0), one(-1e-4));
  EXPECT_DOUBLE_EQ(c.interface_work, 2 * 150.0 * 1e-4);
}

TEST(InterfaceEnergy, TheFirstStepStartsFromRest) {
  // before any step the fluid saw the structure at its initial displacement: a first staggered
  // step under a suddenly applied load F creates F du / 2 (Newmark's average of 0 and F)
  CouplingComponent<2> c;
  c.account_interface_energy(Eigen::VectorXd(), one(-200.0), one(0.0), one(-1e-4), one(0.0));
  EXPECT_DOUBLE_EQ(c.interface_energy_error, 0.5 * 200.0 * 1e-4);
}

}  // namespace
}  // namespace mpsfem::scene
