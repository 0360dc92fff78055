#pragma once
// Strict reading of a two-column curve from a delimited text file (a digitized reference, a
// tabulated motion law). Errors are InputError naming the file and the line.
#include <string>

#include "core/time_series.hpp"

namespace mpsfem {

/// Reads a curve from a delimited text file: CSV (a line holding a comma is split at its commas)
/// or whitespace-separated columns (spaces or tabs, trailing ones allowed). Lines starting with
/// '#' and header lines before the first data row (whose time field is not a number) are skipped.
/// Takes two columns and scales them. Throws InputError naming the file (and line) when it is
/// missing, holds no or only one data row, a data row lacks a column or holds a value that is not
/// a finite number, or the times do not increase from row to row. `what` names the file's role
/// in the messages ("reference file", "motion table"). With select_column >= 0 only the data rows
/// whose value in that column equals select_value are taken (a file holding several curves).
TimeSeries read_curve(const std::string& path, int time_column, int value_column, double time_scale,
                      double value_scale, const std::string& what = "reference file", int select_column = -1,
                      double select_value = 0.0);

}  // namespace mpsfem
