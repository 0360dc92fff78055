#pragma once
// The validation plan of a case: its references, metrics with their gates, convergence study,
// variants and figures, read strictly from the case file's [validation] table.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/case_file.hpp"

namespace mpsfem::validation {

struct ReferenceSpec {
  std::string name;
  std::string kind;       // "analytical" | "curve" | "value" | "probe"
  std::string probe;      // probe: another probe of the same run (e.g. what a force must add up to)
  std::string run;        // probe: of this run (a variant) instead of the metric's own; empty: the same run
  std::string solution;   // analytical: solution name
  std::string target;     // analytical: the [structure.<name>] or [fluid.blocks.<name>] it is of
  std::string block;      // analytical: a fluid block it also needs (e.g. the water on a plate)
  std::string file;       // curve: path relative to the reference directory
  int time_column = 0, value_column = 1;
  double time_scale = 1.0, value_scale = 1.0;
  double value = 0.0;     // value: a published scalar (SI)
  std::string source;     // citation, for reports
  std::string style;      // curve: "points" | "line" in figures; empty: points below 30 samples
  bool zero_at_start = false;  // curve: subtract the first row's value (a digitization's offset)
  int select_column = -1;      // curve: only the rows whose value in this column ...
  double select_value = 0.0;   // ... equals this (several curves in one file); -1: every row
};

struct MetricSpec {
  std::string name;
  std::string kind;  // one of metric_kinds()
  std::string probe;
  std::string reference;
  std::string reference_upper;  // band_fraction: the upper curve (`reference` is the lower one)
  std::string run = "base";  // "base" or a variant name
  std::string minus_run;     // if set: the value on `run` minus the same metric on this run (a shift)
  std::optional<double> limit;                 // pass when value <= limit
  std::optional<std::pair<double, double>> range;  // pass when value within [lo, hi]
  double tail_fraction = 0.2;
  double t_start = 0.0, t_end = 1e300;  // the probe's samples used (all by default) [s]
  double threshold = 0.0;               // arrival_time_error, first_crossing_time: level (probe unit)
  std::string why;  // where the tolerance comes from
  bool stability = false;  // a stability criterion: failing it makes a `sweep --stability` run unstable
  std::string definition() const;
};

/// Every metric kind the plan accepts.
const std::vector<std::string>& metric_kinds();
/// Kinds whose value is |measured - reference| / |reference| of a time (early / late) or of
/// another quantity (above / below).
bool is_relative_error(const std::string& kind);
bool is_time_error(const std::string& kind);

struct ConvergenceSpec {
  std::string parameter;                // dotted key varied, coarse to fine
  std::vector<std::string> linked;      // further keys that take the same value (e.g. L = dp)
  // [validation.convergence.linked_values]: a linked key's own value at each step (e.g. L = 2 dp),
  // TOML text, one per value and, with a finest value, one more for it (the last); linked keys not
  // listed take the varied value itself.
  std::map<std::string, std::vector<std::string>> linked_values;
  std::vector<std::string> values;      // TOML text of each value, e.g. "\"6 mm\""
  std::vector<std::string> labels;      // for tables and legends
  std::vector<std::string> metrics;     // which metrics must not grow as the parameter is refined
  // With a finest value, the gate is self-convergence: q = |m(h) - m(finest)| / |m(finest)| of each
  // metric's measured quantity m (the reference solution's own model error, e.g. thin-plate vs 2D
  // elasticity, then does not mask convergence); without one, q is the metric's value. The gate
  // passes when every next finer q satisfies q_{i+1} <= q_i (1 + relative_slack).
  std::string finest;                   // TOML text; empty: gate on the metrics' values themselves
  std::string finest_label;
  double relative_slack = 0.0;          // tolerated relative growth from one value to the next finer
  std::map<std::string, double> absolute_slack;  // per metric, in its unit: the growth always tolerated
  std::string why;
};

struct VariantSpec {
  std::string name;
  std::vector<std::string> overrides;  // key=value
  std::string description;
  // Another reading of an uncertain model input (e.g. a gate's motion): every gated base metric is
  // also evaluated on this run and their spread reported beside it (not gated).
  bool model_uncertainty = false;
};

/// Snapshots of one run (particles by pressure, structures by stress) at chosen times, rendered by
/// validation/plots/plot_snapshots.py from the run's results.h5.
struct SnapshotSpec {
  std::string name, title, run = "base", stress = "von_mises";
  std::vector<double> times;            // [s]; the nearest stored output is drawn
  std::vector<double> xlim, ylim;       // [m], empty: the whole scene
};

struct FigureSpec {
  std::string name, title, probe, x_label, y_label;
  std::vector<std::string> runs;        // "base", "convergence", variant names
  std::vector<std::string> references;
  double y_scale = 1.0;
};

/// [validation.parameter_table]: a paper's parameter table (e.g. Table 4) beside the resolved
/// parameters of the runs that stand for its columns.
struct ParameterTableSpec {
  std::string table;                 // [<table>] of the paper's file
  std::string paper;                 // that file (reference_data/paper_tables.toml)
  std::vector<std::string> columns;  // run names, in the paper's column order
  // rows: the paper's quantity, our key ("fluid.density", "@fluid_particles", "@structure_elements")
  // and the unit shown ("" = SI)
  struct Row {
    std::string quantity, key, unit;
  };
  std::vector<Row> rows;
};

struct Plan {
  std::optional<ParameterTableSpec> parameter_table;
  std::vector<ReferenceSpec> references;
  std::vector<MetricSpec> metrics;
  std::optional<ConvergenceSpec> convergence;
  std::vector<VariantSpec> variants;
  std::vector<FigureSpec> figures;
  std::vector<SnapshotSpec> snapshots;

  static Plan read(Section validation);
  const ReferenceSpec* reference(const std::string& name) const;
};

}  // namespace mpsfem::validation
