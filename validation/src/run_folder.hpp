#pragma once
// The files of one run's folder that `validate --from` reads back instead of running: probes.csv
// (written by the scene), parameters.toml (the run's resolved parameters) and run.toml (the run's
// summary, written by the runner after the run).
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "core/time_series.hpp"
#include "scene/run_result.hpp"

namespace mpsfem::validation {

/// probes.csv: the header `time,<probe>...`, then one row of numbers per sample (SI). Throws
/// InputError naming the file (and line) when it is unreadable or a row is malformed.
std::map<std::string, TimeSeries> read_probes_csv(const std::filesystem::path& file);

/// The run's summary as stored in run.toml and in metrics.json "runs": steps, wall_time_s,
/// simulated_time_s, the sizes, peak_memory_mib, failed, failure.
toml::table run_summary(const scene::RunResult& r);
/// Those keys read back into a RunResult (keys absent keep its defaults).
scene::RunResult run_summary_from(const toml::table& t);
/// Writes run_summary(r) as dir/run.toml.
void write_run_summary(const std::filesystem::path& dir, const scene::RunResult& r);
/// Reads dir/run.toml back; InputError naming the file and line when it is not TOML.
scene::RunResult read_run_summary(const std::filesystem::path& file);

/// The dotted keys whose values differ between a and b (absent from one, or of another type or
/// value), a's first; the top-level table `skip` is left out of the comparison.
std::vector<std::string> differing_keys(const toml::table& a, const toml::table& b, const std::string& skip);

}  // namespace mpsfem::validation
