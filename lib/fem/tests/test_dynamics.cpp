// Static bending against beam theory (and quad4 locking), Newmark energy conservation, and the
// dynamic cantilever plate of CASES.md (Gray et al. 2001; paper §4.1).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "cantilever_run.hpp"
#include "fem/structure.hpp"
#include "fem_test_paths.hpp"

using namespace mpsfem;
using namespace mpsfem::fem;
using mpsfem::fem::test::run_cantilever;

namespace {

Structure<2> plate(double lc, int order, const StVenantKirchhoff& mat, StructureOptions<2> so = {}) {
  MeshOptions mo;
  mo.element_size = lc;
  mo.order = order;
  so.clamps = {"clamp"};
  return Structure<2>(mesh_from_geo<2>(test::plate_geo, mo), mat, so);
}

double tip_deflection_under_load(int order, double lc, double P, const StVenantKirchhoff& mat) {
  StructureOptions<2> so;
  so.plane_model = PlaneModel::plane_stress;
  Structure<2> s = plate(lc, order, mat, so);
  s.set_external_forces(s.nodal_forces_from_traction("tip", Vec2(0.0, P / 0.02)));
  s.solve_static();
  return s.displacement_at(Vec2(0.2, 0.0)).y();
}

}  // namespace

TEST(FemBending, Quad9MatchesTimoshenkoQuad4Locks) {
  const StVenantKirchhoff mat{2.0e6, 0.3, 1000.0};
  const double L = 0.2, H = 0.02, P = 1e-3;  // [N per m depth]: deflection ~1e-6 L, linear regime
  const double I = H * H * H / 12, G = mat.young / (2 * (1 + mat.poisson)), kappa = 5.0 / 6;
  const double timoshenko = P * L * L * L / (3 * mat.young * I) + P * L / (kappa * G * H);
  // One element through the thickness, 10 along the span (lc = 0.02, square elements).
  const double q9 = tip_deflection_under_load(2, 0.02, P, mat);  // quad9, 3x3 Gauss
  const double q4 = tip_deflection_under_load(1, 0.02, P, mat);  // quad4, 2x2 Gauss (full integration)
  const double q4_fine = tip_deflection_under_load(1, 0.005, P, mat);  // 40 x 4 quad4
  std::printf("[fem bending] quad4 at 40 x 4: %+.2f %%\n", 100 * (q4_fine / timoshenko - 1));
  std::printf("[fem bending] Timoshenko %.6e m, quad9 %.6e (%+.2f %%), quad4 %.6e (%+.2f %%)\n", timoshenko, q9,
              100 * (q9 / timoshenko - 1), q4, 100 * (q4 / timoshenko - 1));
  // beam theory vs 2D elasticity with a fully clamped root at L/H = 10: ~1-2 % apart
  EXPECT_NEAR(q9 / timoshenko, 1.0, 0.02);
  // parasitic shear in full-integration bilinear elements: far too stiff at 1 element per thickness
  EXPECT_LT(q4 / timoshenko, 0.8);
}

TEST(FemNewmark, UndampedSmallAmplitudeKeepsEnergy) {
  const StVenantKirchhoff mat{2.0e6, 0.4, 1000.0};
  Structure<2> s = plate(0.01, 2, mat);
  const CantileverReference ref(mat, 0.2, 0.02, 1e-5);  // tip amplitude ~ 0.03 mm: linear regime
  s.set_initial_velocity([&](const Vec2& X) -> Vec2 { return Vec2(0.0, ref.initial_velocity(X.x())); });
  const double e0 = s.kinetic_energy() + s.strain_energy();
  ASSERT_GT(e0, 0.0);
  double worst = 0;
  for (int n = 0; n < 600; ++n) {  // ~2.4 periods with dt = 1 ms
    s.step(1e-3);
    worst = std::max(worst, std::abs(s.kinetic_energy() + s.strain_energy() - e0) / e0);
  }
  std::printf("[fem newmark] max relative energy drift over 600 steps: %.3e\n", worst);
  // average-acceleration Newmark conserves the energy of a linear system exactly; what remains is
  // the geometric nonlinearity (~ strain 1e-5) and the Newton tolerance 1e-8
  EXPECT_LT(worst, 1e-5);
}

TEST(FemCantilever, OscillatingPlatePeriodAndAmplitude) {
  const StVenantKirchhoff mat{2.0e6, 0.4, 1000.0};
  const CantileverReference ref(mat, 0.2, 0.02, 0.001);
  EXPECT_NEAR(ref.f(0.2), 6.0751, 1e-3);  // CASES.md's f(L), kL = 1.875
  EXPECT_NEAR(ref.period(), 0.2538, 1e-4);
  EXPECT_NEAR(ref.amplitude(), 2.856e-3, 1e-6);
  const auto result = run_cantilever(0.005, 1e-3, 1.0, 2, ref);
  std::printf("[fem cantilever] lc 0.005 quad9, dt 1e-3, 1 s: period %.5f s (%+.2f %%), amplitude %.4f mm (%+.2f %%), "
              "%d steps, %.2f Newton iterations/step, wall %.2f s\n",
              result.period, 100 * (result.period / ref.period() - 1), 1e3 * result.amplitude,
              100 * (result.amplitude / ref.amplitude() - 1), result.steps, result.mean_newton, result.wall_seconds);
  // CASES.md: 2D elasticity at H/L = 0.1 is ~0.5-1 % softer than thin-plate theory
  EXPECT_NEAR(result.period / ref.period(), 1.0, 0.015);
  EXPECT_NEAR(result.amplitude / ref.amplitude(), 1.0, 0.03);
}

TEST(FemBending, SelfWeightMatchesTimoshenkoAndReactionsBalanceWeight) {
  const StVenantKirchhoff mat{2.0e6, 0.3, 1000.0};
  const double L = 0.2, H = 0.02, g = 1e-3;  // tiny g: deflection ~1e-6 L, linear regime
  StructureOptions<2> so;
  so.plane_model = PlaneModel::plane_stress;
  so.gravity = Vec2(0.0, -g);
  Structure<2> s = plate(0.005, 2, mat, so);
  s.solve_static();
  const double q = mat.density * g * H;  // load per length
  const double I = H * H * H / 12, G = mat.young / (2 * (1 + mat.poisson)), kappa = 5.0 / 6;
  const double timoshenko = q * std::pow(L, 4) / (8 * mat.young * I) + q * L * L / (2 * kappa * G * H);
  const double tip = -s.displacement_at(Vec2(L, 0.0)).y();
  std::printf("[fem self-weight] tip %.6e m vs Timoshenko %.6e (%+.2f %%)\n", tip, timoshenko, 100 * (tip / timoshenko - 1));
  // beam theory vs 2D elasticity with a fully clamped root at L/H = 10: ~1-2 % apart
  EXPECT_NEAR(tip / timoshenko, 1.0, 0.02);
  // The clamp reactions (f_int - f_ext on the fixed dofs) carry the whole weight rho g L H.
  const Eigen::VectorXd reaction = s.internal_force() - s.external_force();
  double fy = 0;
  for (int n : s.mesh().node_groups.at("clamp")) fy += reaction[2 * n + 1];
  const double weight = mat.density * g * L * H;
  EXPECT_NEAR(fy, weight, 1e-7 * weight);  // Newton tolerance 1e-8 of the force scale
}

TEST(FemNewmark, MassProportionalDampingDecaysEnergyAsExpMinusAlphaT) {
  const StVenantKirchhoff mat{2.0e6, 0.4, 1000.0};
  StructureOptions<2> so;
  so.rayleigh_alpha = 1.0;  // [1/s]: dE/dt = -2 alpha KE, and KE averages E/2 over a period
  Structure<2> s = plate(0.01, 2, mat, so);
  const CantileverReference ref(mat, 0.2, 0.02, 1e-4);
  s.set_initial_velocity([&](const Vec2& X) -> Vec2 { return Vec2(0.0, ref.initial_velocity(X.x())); });
  const double e0 = s.kinetic_energy() + s.strain_energy();
  const int steps = static_cast<int>(std::lround(2 * 0.2546 / 1e-3));  // two periods
  for (int n = 0; n < steps; ++n) s.step(1e-3);
  const double ratio = (s.kinetic_energy() + s.strain_energy()) / e0;
  std::printf("[fem damping] E(t)/E0 = %.4f vs exp(-alpha t) = %.4f\n", ratio, std::exp(-s.time()));
  // over whole periods the KE = E/2 average holds to O(zeta) = alpha/(2 omega) ~ 2 %
  EXPECT_NEAR(ratio / std::exp(-s.time()), 1.0, 0.03);
}

TEST(FemNewmark, ConsistentAndLumpedMassCarryTheBodyMass) {
  const StVenantKirchhoff mat{2.0e6, 0.4, 1000.0};
  for (bool lumped : {false, true}) {
    StructureOptions<2> so;
    so.lumped_mass = lumped;
    MeshOptions mo;
    mo.element_size = 0.01;
    Structure<2> s(mesh_from_geo<2>(test::plate_geo, mo), mat, so);  // no clamp: every node moves
    s.set_initial_velocity([](const Vec2&) -> Vec2 { return Vec2(0.3, -0.4); });  // |v| = 0.5 m/s
    // KE = rho L H |v|^2 / 2 exactly for a rigid translation (partition of unity); round-off only
    EXPECT_NEAR(s.kinetic_energy(), 0.5 * 1000.0 * 0.2 * 0.02 * 0.25, 1e-12) << (lumped ? "lumped" : "consistent");
  }
  // The lumped-mass cantilever still has the right period (lumping shifts it by < 1 % at this mesh).
  StructureOptions<2> so;
  so.lumped_mass = true;
  so.clamps = {"clamp"};
  MeshOptions mo;
  mo.element_size = 0.005;
  Structure<2> s(mesh_from_geo<2>(test::plate_geo, mo), mat, so);
  const CantileverReference ref(mat, 0.2, 0.02, 1e-4);
  s.set_initial_velocity([&](const Vec2& X) -> Vec2 { return Vec2(0.0, ref.initial_velocity(X.x())); });
  // first upward-to-downward zero crossing of the tip velocity is at T/4
  double t_quarter = 0, v_prev = ref.initial_velocity(0.2);
  while (s.time() < 0.2) {
    s.step(1e-3);
    const double vt = [&] {
      const PointLocation at = s.locate(Vec2(0.2, 0.0));
      const Eigen::VectorXd N = s.shape_functions(at);
      double y = 0;
      const auto& conn = s.mesh().element_nodes[at.element];
      for (std::size_t i = 0; i < conn.size(); ++i) y += N[i] * s.velocity(conn[i]).y();
      return y;
    }();
    if (v_prev > 0 && vt <= 0) {
      t_quarter = s.time() - 1e-3 * vt / (vt - v_prev);
      break;
    }
    v_prev = vt;
  }
  std::printf("[fem lumped] period from the first quarter: %.5f s (%+.2f %%)\n", 4 * t_quarter,
              100 * (4 * t_quarter / ref.period() - 1));
  // thin-plate reference + 2D softening ~0.3 % + lumping; 1.5 % as for the consistent mass
  EXPECT_NEAR(4 * t_quarter / ref.period(), 1.0, 0.015);
}

// Newton's start: the constant-acceleration predictor u_n + dt v_n + dt^2/2 a_n carries a large
// a_n (e.g. from a staggered coupling's alternating load) straight into an inverted element, while
// the step's solution is a tiny displacement (dt far above the plate's periods: the stiffness holds
// it). The step must then start from constant velocity / u_n and reach the same solution: linear in
// a_n here, so a_n scaled by 1e-3 (whose predictor is valid) must give 1e-3 of the displacement.
TEST(FemNewmark, InvertingPredictorFallsBackToAValidStart) {
  const StVenantKirchhoff mat{2.0e6, 0.3, 1000.0};
  const double dt = 0.05;
  // The step is stiffness-dominated (a0 M << K at dt = 0.05 s), and its Newton residual floors at
  // ~5e-8 of the force scale (round-off in K u = M a_n with cond(K) of a cantilever): the default
  // 1e-8 is not reachable, 1e-6 is (and still 1e-2 of the comparison's tolerance below).
  StructureOptions<2> so;
  so.residual_tolerance = 1e-6;
  auto step_with_tip_acceleration = [&](double scale) {
    Structure<2> s = plate(0.01, 2, mat, so);
    auto st = s.state();
    st.a.setZero();
    // tip nodes (x = 0.2): a_n along -x such that dt^2/2 a_n = 2 element lengths (0.02 m)
    for (int n = 0; n < s.num_nodes(); ++n)
      if (s.mesh().nodes[n].x() > 0.2 - 1e-9) st.a[2 * n] = -scale * 2 * 0.02 / (dt * dt);
    s.restore_state(st);
    s.step(dt);
    return Eigen::VectorXd(s.displacements());
  };
  EXPECT_NO_THROW(step_with_tip_acceleration(1e-3));
  const Eigen::VectorXd small = step_with_tip_acceleration(1e-3);
  Eigen::VectorXd big;
  ASSERT_NO_THROW(big = step_with_tip_acceleration(1.0));  // threw "det F = ..." at the predictor before
  std::printf("[fem predictor] |u| = %.3e m (predictor would move the tip 2e-2 m), |u_big - 1e3 u_small| / |u_big| = %.2e\n",
              big.norm(), (big - 1e3 * small).norm() / big.norm());
  EXPECT_LT(big.lpNorm<Eigen::Infinity>(), 1e-4);  // far from the predictor's 0.02 m
  // 1e-4: the displacement is ~2e-3 of the element size (measured nonlinearity 1.8e-5),
  // and both solutions are exact to the 1e-6 residual tolerance
  EXPECT_LT((big - 1e3 * small).norm() / big.norm(), 1e-4);
}

TEST(FemNewmark, StepFromANearbyStartConvergesToTheSameStateInFewerIterations) {
  // A coupling sub-iteration repeats a step under a slightly different load; its Newton may start
  // from the last try's result. Plate under a tip load large enough for a nonlinear response.
  const StVenantKirchhoff mat{2.0e6, 0.3, 1000.0};
  const double dt = 1e-3;
  Structure<2> s = plate(0.01, 2, mat);
  const auto f = s.nodal_forces_from_traction("tip", Vec2(0.0, -500.0));
  s.set_external_forces(f);
  for (int k = 0; k < 20; ++k) s.step(dt);  // in motion: v, a nonzero
  const auto n = s.state();
  // try 1 under the load, then try 2 under 0.1 % more, from the predictor and from try 1's result
  s.step(dt);
  const Eigen::VectorXd try1 = s.displacements();
  s.restore_state(n);
  s.set_external_forces(1.001 * f);
  const int from_predictor = s.step(dt).newton_iterations;
  const Eigen::VectorXd a = s.displacements();
  s.restore_state(n);
  s.set_external_forces(1.001 * f);
  const int from_try1 = s.step(dt, try1).newton_iterations;
  const Eigen::VectorXd b = s.displacements();
  std::printf("[fem start] Newton iterations from the predictor %d, from the last try %d; |a - b| / |a| = %.2e\n",
              from_predictor, from_try1, (a - b).norm() / a.norm());
  EXPECT_LT(from_try1, from_predictor);
  // 1e-6: both are converged to the residual tolerance (1e-8 of the force scale); the difference
  // of two such solutions is bounded by cond(Keff) times it (Keff = K + M / (beta dt^2) is
  // well-conditioned at dt = 1e-3 s: mass-dominated)
  EXPECT_LT((a - b).norm() / a.norm(), 1e-6);
  EXPECT_THROW(s.step(dt, Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

// Kelvin-Voigt material damping (StructureOptions::kelvin_voigt_time): in the linear regime the
// same as stiffness-proportional Rayleigh damping with beta = tau; under a finite rigid rotation it
// dissipates nothing, where Rayleigh's beta K0 v brakes the spin (K0 is the undeformed stiffness).
TEST(FemKelvinVoigt, IsStiffnessProportionalDampingInTheLinearRegime) {
  const StVenantKirchhoff mat{2.0e6, 0.4, 1000.0};
  const CantileverReference ref(mat, 0.2, 0.02, 1e-5);  // tip amplitude ~ 0.03 mm: linear regime
  const double tau = 2 * 0.02 / (2 * M_PI / 0.2546);    // zeta_1 = tau omega_1 / 2 = 2 %
  double energy[2];
  for (int kv = 0; kv < 2; ++kv) {
    StructureOptions<2> so;
    (kv ? so.kelvin_voigt_time : so.rayleigh_beta) = tau;
    Structure<2> s = plate(0.01, 2, mat, so);
    s.set_initial_velocity([&](const Vec2& X) -> Vec2 { return Vec2(0.0, ref.initial_velocity(X.x())); });
    const double e0 = s.kinetic_energy() + s.strain_energy();
    for (int n = 0; n < 509; ++n) s.step(1e-3);  // two periods
    energy[kv] = (s.kinetic_energy() + s.strain_energy()) / e0;
  }
  std::printf("[fem kelvin-voigt] E/E0 after two periods: Rayleigh beta = tau %.5f, Kelvin-Voigt %.5f, exp(-2 zeta omega t) %.5f\n",
              energy[0], energy[1], std::exp(-2 * 0.02 * 2 * M_PI / 0.2546 * 0.509));
  // the two differ by the geometric nonlinearity (strain ~1e-5) and the Newton tolerance
  EXPECT_NEAR(energy[1] / energy[0], 1.0, 1e-4);
  // and it damps: zeta = 2 % takes ~40 % of the energy in two periods (higher modes more)
  EXPECT_LT(energy[1], 0.7);
}

TEST(FemKelvinVoigt, ARigidSpinKeepsItsEnergy) {
  const StVenantKirchhoff mat{2.0e6, 0.4, 1000.0};
  const double tau = 1.6e-3, omega = 5.0;  // [s], [rad/s]: 0.6 rad (34 degrees) in 0.12 s
  double loss[3];                          // undamped, Rayleigh beta = tau, Kelvin-Voigt tau
  for (int kind = 0; kind < 3; ++kind) {
    StructureOptions<2> so;
    if (kind == 1) so.rayleigh_beta = tau;
    if (kind == 2) so.kelvin_voigt_time = tau;
    // Rayleigh brakes the spin: its forces fall to ~1e-4 N, and Newton's round-off floor (2.5e-10 N)
    // is above 1e-8 of them. 1e-4 is ample for a loss measured against 5 %.
    if (kind == 1) so.residual_tolerance = 1e-4;
    MeshOptions mo;
    mo.element_size = 0.01;
    mo.order = 2;
    Structure<2> s(mesh_from_geo<2>(test::plate_geo, mo), mat, so);  // no clamp: a free body
    s.set_initial_velocity([&](const Vec2& X) -> Vec2 { return Vec2(-omega * X.y(), omega * (X.x() - 0.1)); });
    const double e0 = s.kinetic_energy() + s.strain_energy();
    for (int n = 0; n < 120; ++n) s.step(1e-3);
    loss[kind] = 1 - (s.kinetic_energy() + s.strain_energy()) / e0;
  }
  std::printf("[fem kelvin-voigt] energy lost by a free plate spun 34 degrees: undamped %.2e, Rayleigh %.3f, Kelvin-Voigt %.2e\n",
              loss[0], loss[1], loss[2]);
  EXPECT_GT(loss[1], 0.05);  // Rayleigh's K0 sees the rotated velocity field as a strain rate
  // Kelvin-Voigt: only the stretch the sudden spin rings up (strain ~ rho omega^2 L^2 / E ~ 1e-4) is a
  // rate, and damping it is right
  EXPECT_LT(std::abs(loss[2] - loss[0]), 1e-4);
}
