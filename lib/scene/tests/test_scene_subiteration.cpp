// The sub-iterated coupling step of SceneSimulation on a small gate scene (data/subiterated_gate):
// every step converges to the tolerance in more than one sub-iteration, Aitken and IQN-ILS reach
// the same fixed point, a step that cannot converge stops the run naming step, time and residual
// history, and the scheme's preconditions are input errors. Run from the repository root.
#include <gtest/gtest.h>
#include <omp.h>

#include "core/error.hpp"
#include "scene/simulation.hpp"

using namespace mpsfem;
using namespace mpsfem::scene;

namespace {
const std::string case_file = "lib/scene/tests/data/subiterated_gate/case.toml";

RunResult run(const std::vector<std::string>& sets, const std::string& out) {
  auto cf = CaseFile::load(case_file, "", sets);
  auto sim = build(*cf);
  RunOptions o;
  o.out_dir = std::filesystem::temp_directory_path() / ("mpsfem_test_subiteration_" + out);
  o.progress = false;
  return sim->run(o);
}
}  // namespace

TEST(sceneSubiteration, AitkenAndIqnIlsConvergeToTheSameStep) {
  const auto a = run({"coupling.gate.subiteration_tolerance=1e-8"}, "aitken");
  const auto q = run({"coupling.gate.scheme=\"iqn_ils\"", "coupling.gate.subiteration_tolerance=1e-8"}, "iqn");
  ASSERT_FALSE(a.failed) << a.failure;
  ASSERT_FALSE(q.failed) << q.failure;
  const auto &xa = a.probes.at("free_end_x").y, &xq = q.probes.at("free_end_x").y;
  ASSERT_EQ(xa.size(), 5u);
  for (std::size_t k = 1; k < xa.size(); ++k) {
    EXPECT_GE(a.probes.at("iterations").y[k], 2.0) << "sample " << k;
    EXPECT_LE(a.probes.at("residual").y[k], 1e-8) << "sample " << k;
    EXPECT_LE(q.probes.at("residual").y[k], 1e-8) << "sample " << k;
    // why 1e-6: both stop within 1e-8 of a step's increment of the same fixed point; the rest is
    // the PPE (1e-8) and Newton (1e-8) tolerances acting through the fixed point's sensitivity
    EXPECT_NEAR(xa[k], xq[k], 1e-6 * std::abs(xa[k])) << "sample " << k;
  }
  EXPECT_GT(xa.back(), 0.0);  // the water pushes the gate downstream
}

TEST(sceneSubiteration, RetriedStepShortcutsReachTheSameFixedPointWithLessWork) {
  // The tries of a sub-iterated step reuse work: the PPE starts from the last try's solution and
  // the neighbour lists come from a superset (the structure's Newton starts from the last try's
  // result in both runs: FemNewmark.StepFromANearbyStart...). Against the fluid computed afresh
  // in every try.
  const std::vector<std::string> tight = {"coupling.gate.scheme=\"iqn_ils\"", "coupling.gate.subiteration_tolerance=1e-8"};
  auto with = [&](std::vector<std::string> more) { more.insert(more.begin(), tight.begin(), tight.end()); return more; };
  const auto fresh = run(with({"fluid.ppe_retry_guess=false", "fluid.search_skin=0"}), "fresh");
  const auto reused = run(tight, "reused");
  ASSERT_FALSE(fresh.failed) << fresh.failure;
  ASSERT_FALSE(reused.failed) << reused.failure;
  const auto &xf = fresh.probes.at("free_end_x").y, &xr = reused.probes.at("free_end_x").y;
  ASSERT_EQ(xf.size(), xr.size());
  for (std::size_t k = 1; k < xf.size(); ++k) {
    // why 1e-6: as AitkenAndIqnIlsConvergeToTheSameStep (the solvers' tolerances through the fixed point)
    EXPECT_NEAR(xf[k], xr[k], 1e-6 * std::abs(xf[k])) << "sample " << k;
  }
  EXPECT_EQ(fresh.fluid_solves, reused.fluid_solves);  // the same sub-iterations
  EXPECT_LT(reused.ppe_iterations, fresh.ppe_iterations);
  std::printf("[retried steps] fluid solves %ld; PPE iterations %ld -> %ld\n", fresh.fluid_solves,
              fresh.ppe_iterations, reused.ppe_iterations);
}

TEST(sceneSubiteration, NonConvergedStepStopsTheRunWithItsHistory) {
  const auto r = run({"coupling.gate.max_subiterations=2", "coupling.gate.subiteration_tolerance=1e-12"}, "stop");
  ASSERT_TRUE(r.failed);
  EXPECT_NE(r.failure.find("coupling 'gate' (aitken): step 1 (t = 0 s -> 0.0005 s) did not converge in 2 sub-iterations"),
            std::string::npos)
      << r.failure;
  EXPECT_NE(r.failure.find("per sub-iteration: "), std::string::npos) << r.failure;
}

TEST(sceneSubiteration, TheRateFloorIsReadFromTheCaseFile) {
  // The set-up of NonConvergedStepStopsTheRunWithItsHistory (2 sub-iterations, an unreachable
  // relative test). A floor of 1 m/s (0.5 mm at the 0.5 ms step, far above any residual here)
  // takes every step; 1e-12 m/s (5e-16 m) takes none; the value's unit is checked. How it scales
  // with dt: interfaceAccelerator.ConvergenceFloorsInMetresAndInMetresPerSecond.
  const std::vector<std::string> capped = {"coupling.gate.max_subiterations=2", "coupling.gate.subiteration_tolerance=1e-12"};
  auto with = [&](const std::string& more) { auto v = capped; v.push_back(more); return v; };
  const auto loose = run(with("coupling.gate.subiteration_rate_tolerance=\"1 m/s\""), "rate_loose");
  ASSERT_FALSE(loose.failed) << loose.failure;
  EXPECT_EQ(loose.probes.at("free_end_x").y.size(), 5u);  // to the end
  for (double k : loose.probes.at("iterations").y) EXPECT_LE(k, 2.0);
  const auto tight = run(with("coupling.gate.subiteration_rate_tolerance=\"1e-12 m/s\""), "rate_tight");
  ASSERT_TRUE(tight.failed);
  EXPECT_NE(tight.failure.find("or RMS |r| per node <= 1e-12 m/s * dt"), std::string::npos) << tight.failure;
  EXPECT_THROW(run(with("coupling.gate.subiteration_rate_tolerance=\"1 mm\""), "rate_unit"), InputError);
  EXPECT_THROW(run(with("coupling.gate.subiteration_rate_tolerance=\"-1 m/s\""), "rate_sign"), InputError);
}

TEST(sceneSubiteration, AcceptResidualTakesANonConvergedStepAndCountsIt) {
  const std::vector<std::string> capped = {"coupling.gate.max_subiterations=2", "coupling.gate.subiteration_tolerance=1e-12",
                                           "probes.unconverged.kind=\"coupling_unconverged_steps\"",
                                           "probes.unconverged.coupling=\"gate\""};
  auto with = [&](const std::string& accept) {
    auto sets = capped;
    sets.push_back("coupling.gate.accept_residual=" + accept);
    return sets;
  };
  // A generous bound: every step ends after its 2 sub-iterations, is taken and counted, and the log
  // says so with its residual history (as for a halved step).
  testing::internal::CaptureStderr();
  const auto r = run(with("0.9"), "accept");
  const std::string log = testing::internal::GetCapturedStderr();
  ASSERT_FALSE(r.failed) << r.failure;
  EXPECT_NE(log.find("accepted-unconverged step #1: coupling 'gate' (aitken): step 1 (t = 0 s -> 0.0005 s) did not "
                     "converge in 2 sub-iterations"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("accepted within the accept_residual 0.9; |r|/|d - d_n| per sub-iteration: "), std::string::npos) << log;
  const auto& n = r.probes.at("unconverged").y;
  const auto& res = r.probes.at("residual").y;
  ASSERT_EQ(n.size(), 5u);
  for (std::size_t k = 1; k < n.size(); ++k) {
    EXPECT_EQ(n[k], static_cast<double>(k)) << "sample " << k;  // one probe sample per step
    EXPECT_GT(res[k], 1e-12) << "sample " << k;                  // not converged ...
    EXPECT_LE(res[k], 0.9) << "sample " << k;                    // ... but within the bound
  }
  // A bound below the first step's residual after 2 sub-iterations: the run stops as before.
  const auto stopped = run(with(std::to_string(0.5 * res[1])), "accept_stop");
  ASSERT_TRUE(stopped.failed);
  EXPECT_NE(stopped.failure.find("nor to the accept_residual"), std::string::npos) << stopped.failure;
}

TEST(sceneSubiteration, AFailedStepIsRetriedAsHalvesBeforeTheRunStops) {
  // Steps that cannot converge (2 sub-iterations to 1e-12): with step_halvings = 2 the first step
  // is tried at dt, dt/2 and dt/4 before the run stops, and the diagnostic says so.
  const auto r = run({"coupling.gate.max_subiterations=2", "coupling.gate.subiteration_tolerance=1e-12",
                      "coupling.gate.step_halvings=2"},
                     "halvings");
  ASSERT_TRUE(r.failed);
  EXPECT_NE(r.failure.find("step 1 (t = 0 s -> 0.000125 s) did not converge"), std::string::npos) << r.failure;
  EXPECT_NE(r.failure.find("in a step halved from dt = 0.000500 s, up to 2 times; at dt it had failed: coupling 'gate' "
                           "(aitken): step 1 (t = 0 s -> 0.0005 s)"),
            std::string::npos)
      << r.failure;
  // Steps that do not fail are not touched: identical probes with and without the option.
  const auto plain = run({"coupling.gate.subiteration_tolerance=1e-8"}, "plain");
  const auto armed = run({"coupling.gate.subiteration_tolerance=1e-8", "coupling.gate.step_halvings=2",
                          "probes.halved.kind=\"coupling_halved_steps\"", "probes.halved.coupling=\"gate\""},
                         "armed");
  ASSERT_FALSE(plain.failed) << plain.failure;
  ASSERT_FALSE(armed.failed) << armed.failure;
  EXPECT_EQ(plain.probes.at("free_end_x").y, armed.probes.at("free_end_x").y);
  EXPECT_EQ(armed.probes.at("halved").y.back(), 0.0);
}

TEST(sceneSubiteration, TrialVelocityModesReachTheirOwnFixedPoints) {
  // The trial velocity is part of the fixed-point map: both choices converge, to different steps.
  const auto m = run({"coupling.gate.subiteration_tolerance=1e-8"}, "mean");
  const auto n = run({"coupling.gate.subiteration_tolerance=1e-8", "coupling.gate.trial_velocity=\"newmark\""}, "newmark");
  ASSERT_FALSE(m.failed) << m.failure;
  ASSERT_FALSE(n.failed) << n.failure;
  const double xm = m.probes.at("free_end_x").y.back(), xn = n.probes.at("free_end_x").y.back();
  EXPECT_GT(xm, 0.0);
  EXPECT_GT(xn, 0.0);
  // why 1e-4: the two fixed points are each resolved to 1e-6 (test above); the mean velocity is
  // (v_n + v_n+1)/2, so the wall speed seen by the PPE, and with it the load, differ at O(1)
  EXPECT_GT(std::abs(xm - xn), 1e-4 * std::abs(xm));
}

TEST(sceneSubiteration, ADryInterfaceConvergesInOneSubiterationToTheStructuresOwnStep) {
  // The water 8 cm from the gate and the gate 2 cm above the floor (r_e,lap = 2 cm; on the floor,
  // its interface particles share pressure with the floor's wall particles), stretching under its
  // own weight: every interface pressure is zero, so the load does not depend on the trial and the
  // step is the structure's own, taken in one sub-iteration. The staggered scheme (the structure
  // under the fluid step's loads: zero) moves it the same way.
  const std::vector<std::string> dry = {"fluid.blocks.water.min=[\"0.15 m\", \"0 m\"]",
                                        "fluid.blocks.water.max=[\"0.2 m\", \"0.03 m\"]",
                                        "structure.gate.geometry_parameters.y0=\"0.02 m\"",
                                        "structure.gate.geometry_parameters.length=\"0.03 m\"",
                                        "probes.free_end_x.point=[\"0.06 m\", \"0.02 m\"]",
                                        "structure.gate.self_weight=true",
                                        "probes.free_end_y.kind=\"structure_displacement\"",
                                        "probes.free_end_y.structure=\"gate\"",
                                        "probes.free_end_y.point=[\"0.06 m\", \"0.02 m\"]",
                                        "probes.free_end_y.component=\"y\""};
  auto with = [&](const std::string& extra) {
    auto sets = dry;
    sets.push_back(extra);
    return sets;
  };
  const auto sub = run(with("coupling.gate.subiteration_tolerance=1e-8"), "dry");
  const auto css = run(with("coupling.gate.scheme=\"staggered\""), "dry_css");
  ASSERT_FALSE(sub.failed) << sub.failure;
  ASSERT_FALSE(css.failed) << css.failure;
  const auto& it = sub.probes.at("iterations").y;
  const auto &y = sub.probes.at("free_end_y").y, &y_css = css.probes.at("free_end_y").y;
  ASSERT_EQ(y.size(), 5u);
  for (std::size_t k = 1; k < y.size(); ++k) {
    EXPECT_EQ(it[k], 1.0) << "sample " << k;
    // the same structure steps under the same (zero) load: equal to round-off
    EXPECT_NEAR(y[k], y_css[k], 1e-12 * std::abs(y_css[k]) + 1e-18) << "sample " << k;
  }
  EXPECT_LT(y.back(), -1e-9);  // it moves: the free end sinks as the gate stretches
}

TEST(sceneSubiteration, PreconditionsAreInputErrors) {
  EXPECT_THROW(run({"coupling.gate.structure_step_every=2"}, "window"), InputError);
  EXPECT_THROW(run({"coupling.gate.scheme=\"newton\""}, "scheme"), InputError);
  EXPECT_THROW(run({"coupling.gate.relaxation_omega0=1.5"}, "omega"), InputError);
  EXPECT_THROW(run({"coupling.gate.accept_residual=1"}, "accept"), InputError);
  EXPECT_THROW(run({"coupling.gate.trial_velocity=\"end\""}, "velocity"), InputError);
  EXPECT_THROW(run({"coupling.gate.step_halvings=7"}, "halvings"), InputError);
}

// gmsh::initialize applies gmsh's General.NumThreads (1) with omp_set_num_threads, and meshing
// does again: before the fix every run with a structure ran its fluid on one thread whatever
// OMP_NUM_THREADS said (issue #16). Building and destroying a scene must leave the count as it was.
TEST(sceneThreads, BuildingASceneWithAStructureKeepsTheRequestedThreadCount) {
  const int before = omp_get_max_threads();
  for (const int requested : {2, 3}) {
    omp_set_num_threads(requested);
    {
      auto cf = CaseFile::load(case_file, "", {});
      auto sim = build(*cf);
      EXPECT_EQ(omp_get_max_threads(), requested) << "after building the scene";
    }
    EXPECT_EQ(omp_get_max_threads(), requested) << "after the scene (and gmsh) went away";
  }
  omp_set_num_threads(before);
}
