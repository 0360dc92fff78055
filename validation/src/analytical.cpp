#include "validation/src/analytical.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "core/error.hpp"
#include "fem/cantilever_reference.hpp"

namespace mpsfem::validation {
namespace {

double value_at(const toml::table& t, const std::string& path, const std::string& file) {
  const auto v = t.at_path(path).value<double>();
  if (!v) throw InputError(file, path, "the analytical solution needs this value, and the scene has none");
  return *v;
}

std::string text_at(const toml::table& t, const std::string& path, const std::string& file) {
  const auto v = t.at_path(path).value<std::string>();
  if (!v) throw InputError(file, path, "the analytical solution needs this value, and the scene has none");
  return *v;
}

// Thin-plate (Euler-Bernoulli, plane strain) cantilever started in its first mode, eq. (35):
// fem::CantileverReference holds the formulas, shared with the initial condition. beam = true:
// the Euler-Bernoulli beam instead (bending stiffness E I, not E I / (1 - nu^2): a strip whose
// free sides let the cross-section contract), omega_beam = omega_plate sqrt(1 - nu^2).
AnalyticalSolution thin_plate_cantilever(const std::string& s, const toml::table& r, double t_end,
                                         const std::string& file, bool beam = false) {
  const std::string p = "structure." + s + ".";
  fem::StVenantKirchhoff m;
  m.young = value_at(r, p + "youngs_modulus", file);
  m.poisson = value_at(r, p + "poisson_ratio", file);
  m.density = value_at(r, p + "density", file);
  const fem::CantileverReference ref(
      m, value_at(r, p + "geometry_parameters.length", file), value_at(r, p + "geometry_parameters.thickness", file),
      value_at(r, p + "initial_velocity.V0", file),
      text_at(r, p + "initial_velocity.sound_speed", file) == "eq36" ? fem::CantileverReference::SoundSpeed::paper_eq36
                                                                     : fem::CantileverReference::SoundSpeed::gray_bulk,
      value_at(r, p + "initial_velocity.kL", file));
  const double omega = beam ? ref.omega() * std::sqrt(1.0 - m.poisson * m.poisson) : ref.omega();
  const double A = ref.amplitude() * ref.omega() / omega;  // V0 c0 / omega
  AnalyticalSolution a;
  a.scalars["period"] = 2.0 * std::numbers::pi / omega;
  a.scalars["amplitude"] = A;
  a.scalars["omega"] = omega;
  const int n = 2000;
  for (int i = 0; i <= n; ++i) {
    const double t = t_end * i / n;
    a.curve.t.push_back(t);
    a.curve.y.push_back(A * std::sin(omega * t));
  }
  std::ostringstream os;
  os << (beam ? "beam (E I): " : "") << "y_tip = A sin(omega t), omega = " << omega << " rad/s (T = " << a.scalars["period"] << " s), A = " << A << " m";
  a.formula = os.str();
  return a;
}

double component(const toml::table& t, const std::string& path, int i, const std::string& file) {
  const auto* arr = t.at_path(path).as_array();
  if (!arr || static_cast<int>(arr->size()) <= i)
    throw InputError(file, path, "the analytical solution needs this vector, and the scene has none");
  return *arr->get(i)->value<double>();
}

double gravity_magnitude(const toml::table& r, const std::string& file) {
  const auto* g = r.at_path("physics.gravity").as_array();
  if (!g) throw InputError(file, "physics.gravity", "the analytical solution needs gravity");
  double s = 0;
  for (const auto& c : *g) s += std::pow(*c.value<double>(), 2);
  return std::sqrt(s);
}

// Still water: p = rho |g| (top - y) below the top of the block (vertical = last axis).
AnalyticalSolution hydrostatic_pressure(const std::string& block, const std::string& probe, const toml::table& r,
                                        double t_end, const std::string& file) {
  const std::string b = "fluid.blocks." + block + ".";
  const auto* max = r.at_path(b + "max").as_array();
  if (!max) throw InputError(file, b + "max", "the analytical solution needs this fluid block");
  const int v = static_cast<int>(max->size()) - 1;
  const double top = component(r, b + "max", v, file);
  const double y = component(r, "probes." + probe + ".point", v, file);
  const double rho = value_at(r, "fluid.density", file), g = gravity_magnitude(r, file);
  const double p = rho * g * (top - y);
  AnalyticalSolution a;
  a.scalars["value"] = p;
  a.curve = TimeSeries{{0.0, t_end}, {p, p}};
  std::ostringstream os;
  os << "p = rho g (h - y) = " << rho << " * " << g << " * " << (top - y) << " = " << p << " Pa";
  a.formula = os.str();
  return a;
}

AnalyticalSolution gravity_wave_speed(const std::string& block, const toml::table& r, const std::string& file) {
  const std::string b = "fluid.blocks." + block + ".";
  const auto* max = r.at_path(b + "max").as_array();
  if (!max) throw InputError(file, b + "max", "the analytical solution needs this fluid block");
  const int v = static_cast<int>(max->size()) - 1;
  const double h = component(r, b + "max", v, file) - component(r, b + "min", v, file);
  AnalyticalSolution a;
  a.scalars["value"] = std::sqrt(gravity_magnitude(r, file) * h);
  std::ostringstream os;
  os << "sqrt(g h) = " << a.scalars["value"] << " m/s";
  a.formula = os.str();
  return a;
}

// Clamped-clamped plate (plane strain) under a uniform load: d0 = -q S^4 / (384 D).
AnalyticalSolution clamped_plate_static(const std::string& s, const std::string& block, const toml::table& r,
                                        double t_end, const std::string& file) {
  const std::string p = "structure." + s + ".";
  const double E = value_at(r, p + "youngs_modulus", file), nu = value_at(r, p + "poisson_ratio", file);
  const double rho_s = value_at(r, p + "density", file);
  const double S = value_at(r, p + "geometry_parameters.length", file);
  const double e = value_at(r, p + "geometry_parameters.thickness", file);
  const bool self_weight = r.at_path(p + "self_weight").value_or(false);
  const double g = gravity_magnitude(r, file);
  const std::string b = "fluid.blocks." + block + ".";
  const auto* max = r.at_path(b + "max").as_array();
  if (!max) throw InputError(file, b + "max", "clamped_plate_static needs the water block (key 'block')");
  const int v = static_cast<int>(max->size()) - 1;
  const double Hw = component(r, b + "max", v, file) - component(r, b + "min", v, file);
  const double q = value_at(r, "fluid.density", file) * g * Hw + (self_weight ? rho_s * g * e : 0.0);
  const double D = E * e * e * e / (12.0 * (1.0 - nu * nu));
  const double d0 = -q * std::pow(S, 4) / (384.0 * D);
  AnalyticalSolution a;
  a.scalars["steady_value"] = a.scalars["value"] = d0;
  a.curve = TimeSeries{{0.0, t_end}, {d0, d0}};
  std::ostringstream os;
  os << "d0 = -q S^4 / (384 D) = " << d0 << " m (q = " << q << " Pa, D = " << D << " N m)";
  a.formula = os.str();
  return a;
}

// The first sloshing mode of a rectangular tank (linear theory): omega1^2 = g k tanh(k h), k = pi / W,
// W the tank's length (walls.<tank>) and h the depth of the fluid block (its mean top).
AnalyticalSolution sloshing_first_mode(const std::string& tank, const std::string& block, const toml::table& r,
                                       const std::string& file) {
  const std::string w = "walls." + tank + ".", b = "fluid.blocks." + block + ".";
  if (!r.at_path(w + "max").as_array()) throw InputError(file, w + "max", "sloshing_first_mode needs the tank (target = its wall)");
  if (!r.at_path(b + "max").as_array()) throw InputError(file, b + "max", "sloshing_first_mode needs the fluid block (key 'block')");
  const int v = static_cast<int>(r.at_path(b + "max").as_array()->size()) - 1;
  const double W = component(r, w + "max", 0, file) - component(r, w + "min", 0, file);
  const double h = component(r, b + "max", v, file) - component(r, b + "min", v, file);
  const double g = gravity_magnitude(r, file), k = std::numbers::pi / W;
  const double omega = std::sqrt(g * k * std::tanh(k * h));
  AnalyticalSolution a;
  a.scalars["omega"] = omega;
  a.scalars["period"] = 2.0 * std::numbers::pi / omega;
  a.scalars["value"] = omega / (2.0 * std::numbers::pi);
  std::ostringstream os;
  os << "omega1^2 = g k tanh(k h), k = pi / W: W = " << W << " m, h = " << h << " m, f1 = " << a.scalars["value"]
     << " Hz, T1 = " << a.scalars["period"] << " s";
  a.formula = os.str();
  return a;
}

// The forcing of a rolling frame, theta0 sin(2 pi f t): a periodic response repeats with 1 / f.
AnalyticalSolution roll_period(const toml::table& r, const std::string& file) {
  const double f = value_at(r, "frame.frequency", file);
  AnalyticalSolution a;
  a.scalars["period"] = 1.0 / f;
  a.scalars["value"] = f;
  std::ostringstream os;
  os << "T = 1 / f = " << 1.0 / f << " s (the roll's frequency f = " << f << " Hz)";
  a.formula = os.str();
  return a;
}

}  // namespace

AnalyticalSolution analytical_solution(const std::string& name, const std::string& target, const std::string& block,
                                       const std::string& probe,
                                       const toml::table& resolved, double t_end, const std::string& case_file) {
  if (name == "thin_plate_cantilever") return thin_plate_cantilever(target, resolved, t_end, case_file);
  if (name == "beam_cantilever") return thin_plate_cantilever(target, resolved, t_end, case_file, true);
  if (name == "hydrostatic_pressure") return hydrostatic_pressure(target, probe, resolved, t_end, case_file);
  if (name == "gravity_wave_speed") return gravity_wave_speed(target, resolved, case_file);
  if (name == "clamped_plate_static") return clamped_plate_static(target, block, resolved, t_end, case_file);
  if (name == "sloshing_first_mode") return sloshing_first_mode(target, block, resolved, case_file);
  if (name == "roll_period") return roll_period(resolved, case_file);
  throw InputError(case_file, "solution",
                   "unknown analytical solution '" + name +
                       "' (known: thin_plate_cantilever, beam_cantilever, hydrostatic_pressure, gravity_wave_speed, clamped_plate_static, sloshing_first_mode, roll_period, static_structure)");
}

}  // namespace mpsfem::validation
