#pragma once
#include <string>

#include "core/curve_file.hpp"
#include "core/time_series.hpp"
#include "validation/src/plan.hpp"

namespace mpsfem::validation {

/// The curve of a [validation.references.<name>] of kind "curve" from `path`: its columns and
/// scales, and with zero_at_start its first row's value subtracted from every value.
TimeSeries read_reference_curve(const std::string& path, const ReferenceSpec& spec);

}  // namespace mpsfem::validation
