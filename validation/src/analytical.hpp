#pragma once
// Closed-form reference solutions, evaluated from the resolved scene so that they follow any
// --set change of material or geometry. Formulas and the numbers they give: reference_data/README.md.
#include <map>
#include <string>

#include <toml++/toml.h>

#include "core/time_series.hpp"

namespace mpsfem::validation {

struct AnalyticalSolution {
  std::map<std::string, double> scalars;  // e.g. period, amplitude, steady_value (SI)
  TimeSeries curve;                        // sampled over the run, where it has one
  std::string formula;                     // one line, for reports
};

/// `name` is one of:
///  - thin_plate_cantilever (target: a structure): period, amplitude, y_tip(t);
///  - beam_cantilever (target: a structure): the same for an Euler-Bernoulli beam, stiffness E I
///    instead of E I / (1 - nu^2) (a narrow strip with free sides): omega x sqrt(1 - nu^2);
///  - hydrostatic_pressure (target: a fluid block): rho |g| (top - y) at the probe's point;
///  - gravity_wave_speed (target: a fluid block): sqrt(|g| h), h the block's height;
///  - clamped_plate_static (target: a structure, block: the water on it): mid-span deflection
///    d0 = -q S^4 / (384 D), q = rho_f g H_w (+ rho_s g e with self weight), D = E e^3 / (12 (1 - nu^2));
///  - static_structure (target: a coupled structure, block: the water on it): the FE model's own
///    static answer, see static_reference.hpp (handled by the runner, which has the case file).
/// `probe` is the probe the metric looks at (for point-wise solutions).
/// Throws InputError (file = `case_file`) when the name is unknown or a needed value is absent.
AnalyticalSolution analytical_solution(const std::string& name, const std::string& target, const std::string& block,
                                       const std::string& probe,
                                       const toml::table& resolved, double t_end, const std::string& case_file);

}  // namespace mpsfem::validation
