#include "validation/src/curve_file.hpp"

namespace mpsfem::validation {

TimeSeries read_reference_curve(const std::string& path, const ReferenceSpec& spec) {
  auto c = read_curve(path, spec.time_column, spec.value_column, spec.time_scale, spec.value_scale, "reference file",
                      spec.select_column, spec.select_value);
  if (spec.zero_at_start)
    for (double first = c.y.front(); auto& y : c.y) y -= first;
  return c;
}

}  // namespace mpsfem::validation
