#pragma once
#include <string>

#include "core/time_series.hpp"
#include "validation/src/plan.hpp"

namespace mpsfem::validation {

/// Reads a curve from a delimited text file: CSV (a line holding a comma is split at its commas)
/// or whitespace-separated columns (spaces or tabs, trailing ones allowed). Lines starting with
/// '#' and header lines before the first data row (whose time field is not a number) are skipped.
/// Takes two columns and scales them. Throws InputError naming the file (and line) when it is
/// missing, holds no or only one data row, a data row lacks a column or holds a value that is not
/// a finite number, or the times do not increase from row to row.
TimeSeries read_curve(const std::string& path, int time_column, int value_column, double time_scale,
                      double value_scale);

/// The curve of a [validation.references.<name>] of kind "curve" from `path`: its columns and
/// scales, and with zero_at_start its first row's value subtracted from every value.
TimeSeries read_reference_curve(const std::string& path, const ReferenceSpec& spec);

}  // namespace mpsfem::validation
