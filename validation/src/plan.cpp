#include "validation/src/plan.hpp"

#include "core/units.hpp"

#include <algorithm>
#include <set>
#include <sstream>

namespace mpsfem::validation {

std::string MetricSpec::definition() const {
  if (kind == "period_rel_error")
    return "|T - T_ref| / T_ref, T the mean period of the whole cycles between upward crossings of the whole-cycle mean of '" +
           probe + "'";
  if (kind == "amplitude_rel_error")
    return "|A - A_ref| / A_ref, A = mean half peak-to-peak over the same whole cycles of '" + probe + "'";
  if (kind == "rmse") return "sqrt(mean_i (d(t_i) - ref(t_i))^2) over the output samples of '" + probe + "' (eq. 37 form)";
  if (kind == "rmse_to_value") return "sqrt(mean_i (d(t_i) - d0)^2) over the output samples of '" + probe + "' (eq. 37)";
  if (kind == "epsilon_percent")
    return "100 * sqrt(mean_k (d(t_k) - ref_k)^2) / max_k |ref_k| at the reference instants t_k of '" + probe + "'";
  if (kind == "peak_rel_error") return "|max d - max ref| / |max ref| of '" + probe + "'";
  if (kind == "tail_mean_rel_error")
    return "|mean d over the last " + std::to_string(tail_fraction) + " of the run - d0| / |d0| of '" + probe + "'";
  if (kind == "tail_std")
    return "standard deviation of '" + probe + "' over the last " + std::to_string(tail_fraction) + " of the run";
  if (kind == "tail_mean") return "mean of '" + probe + "' over the last " + std::to_string(tail_fraction) + " of the run";
  if (kind == "mean_rel_error") return "|mean of '" + probe + "' over the window - ref| / |ref|";
  if (kind == "max") return "max of '" + probe + "' over the window";
  if (kind == "min") return "min of '" + probe + "' over the window";
  if (kind == "min_time") return "time [s] of the min of '" + probe + "' over the window";
  if (kind == "max_abs") return "max of |'" + probe + "'| over the window";
  if (kind == "max_over_reference") return "max of '" + probe + "' over the window / ref";
  if (kind == "range") return "max - min of '" + probe + "' over the window";
  if (kind == "arrival_time_error")
    return "|t_arrival - t_arrival,ref| / t_arrival,ref, first time '" + probe + "' exceeds " + std::to_string(threshold);
  if (kind == "impulse_rel_error") return "|int p dt - int p_ref dt| / int p_ref dt of '" + probe + "' over the window";
  if (kind == "peak_time") return "time [s] of the max of '" + probe + "' over the window";
  if (kind == "peak_time_rel_error")
    return "|t_peak - t_peak,ref| / t_peak,ref, t_peak the time of the max of '" + probe + "' and of the reference curve over the window";
  if (kind == "band_fraction")
    return "fraction of the samples of '" + probe + "' over the window (inside both curves' spans) lying between '" +
           reference + "' (lower) and '" + reference_upper + "' (upper), interpolated at the sample times";
  if (kind == "count_per_step")
    return "final value of the counter '" + probe + "' / the run's steps (e.g. halved or accepted-unconverged steps)";
  if (kind == "first_crossing_time")
    return "first time [s] '" + probe + "' exceeds " + std::to_string(threshold) + " (linear between samples)";
  if (kind == "tail_growth")
    return "mean of '" + probe + "' over the last " + std::to_string(tail_fraction) +
           " of the window / its mean over the equally long part just before (1: no growth)";
  if (kind == "peak_over_reference_peak")
    return "max of '" + probe + "' over the window / max of the reference curve over the same window";
  if (kind == "cycle_drift")
    return "mean of '" + probe + "' over the last whole cycle of the reference's period (counted back from the "
           "window's end) / its mean over the cycle before - 1 (> 0: growing from cycle to cycle)";
  if (kind == "energy_created")
    return "(max of '" + probe + "' over the last " + std::to_string(tail_fraction) +
           " of the window - its value where that part starts) / max of the reference curve over the window "
           "(energy created after the start-up, over an energy of the scene)";
  return kind;
}

const std::vector<std::string>& metric_kinds() {
  static const std::vector<std::string> kinds{
      "period_rel_error", "amplitude_rel_error", "rmse", "rmse_to_value", "epsilon_percent", "peak_rel_error",
      "tail_mean_rel_error", "tail_mean", "tail_std", "mean_rel_error", "max", "min", "min_time", "max_abs", "max_over_reference", "range",
      "arrival_time_error", "impulse_rel_error", "peak_time", "peak_time_rel_error", "band_fraction",
      "peak_over_reference_peak", "count_per_step", "first_crossing_time", "tail_growth", "energy_created", "cycle_drift"};
  return kinds;
}

bool is_time_error(const std::string& kind) {
  return kind == "period_rel_error" || kind == "arrival_time_error" || kind == "peak_time_rel_error";
}

bool is_relative_error(const std::string& kind) {
  return is_time_error(kind) || kind == "amplitude_rel_error" || kind == "peak_rel_error" ||
         kind == "tail_mean_rel_error" || kind == "mean_rel_error" || kind == "impulse_rel_error";
}

const ReferenceSpec* Plan::reference(const std::string& name) const {
  for (const auto& r : references)
    if (r.name == name) return &r;
  return nullptr;
}

Plan Plan::read(Section v) {
  Plan plan;
  if (auto refs = v.optional_section("references")) {
    for (const auto& name : refs->table_keys()) {
      auto s = refs->section(name);
      ReferenceSpec r;
      r.name = name;
      r.kind = s.text("kind", {}, {"analytical", "curve", "value", "probe"});
      r.source = s.text("source", std::string());
      if (r.kind == "analytical") {
        r.solution = s.text("solution");
        r.target = s.text("target");
        r.block = s.text("block", std::string());
      } else if (r.kind == "curve") {
        r.file = s.text("file");
        r.time_column = static_cast<int>(s.integer("time_column", 0, Range::non_negative()));
        r.value_column = static_cast<int>(s.integer("value_column", 1, Range::non_negative()));
        r.time_scale = s.quantity("time_scale", "1", 1.0, Range::positive());
        r.value_scale = s.quantity("value_scale", "1", 1.0);
        r.style = s.text("style", std::string(), {"", "points", "line"});
        r.zero_at_start = s.flag("zero_at_start", false);
        // A file holding several curves: the rows whose select_column equals select_value.
        if (s.has("select_column") != s.has("select_value"))
          s.fail(s.has("select_column") ? "select_value" : "select_column", "select_column and select_value go together");
        if (s.has("select_column")) {
          r.select_column = static_cast<int>(s.integer("select_column", {}, Range::non_negative()));
          r.select_value = s.quantity("select_value", "1");
        }
      } else if (r.kind == "probe") {
        r.probe = s.text("probe");
        // run = "<variant>": the same probe of another run of this validation (e.g. the 2D model
        // a 3D one must reproduce)
        r.run = s.text("run", std::string());
      } else {
        const std::string unit = s.text("unit", std::string("1"));
        r.value = s.quantity("value", unit);
      }
      plan.references.push_back(r);
    }
  }
  if (auto ms = v.optional_section("metrics")) {
    for (const auto& name : ms->table_keys()) {
      auto s = ms->section(name);
      // enabled = false: a metric that does not apply at a tier (e.g. a window past its end).
      if (!s.flag("enabled", true)) {
        ms->skip(name);
        continue;
      }
      MetricSpec m;
      m.name = name;
      m.kind = s.text("kind", {}, metric_kinds());
      m.probe = s.text("probe");
      // Kinds that read the probe alone
      static const std::set<std::string> probe_only{"tail_mean", "tail_std", "max", "min", "min_time", "max_abs", "range",
                                                     "peak_time", "count_per_step", "first_crossing_time", "tail_growth"};
      const bool needs_reference = !probe_only.count(m.kind);
      m.reference = s.text("reference", needs_reference ? std::nullopt : std::optional<std::string>(""));
      if (m.kind == "band_fraction") m.reference_upper = s.text("reference_upper");
      m.t_start = s.quantity("t_start", "s", 0.0, Range::non_negative());
      m.t_end = s.quantity("t_end", "s", 1e300, Range::positive());
      if (m.kind == "arrival_time_error" || m.kind == "first_crossing_time") m.threshold = s.quantity("threshold", "1");
      if (m.kind == "tail_growth" && s.has("tail_fraction") && s.quantity("tail_fraction", "1") > 0.5)
        s.fail("tail_fraction", "tail_growth compares the last part with the part before it: at most 0.5");
      m.run = s.text("run", std::string("base"));
      m.minus_run = s.text("minus_run", std::string());
      m.tail_fraction = s.quantity("tail_fraction", "1", 0.2, Range{0.0, 1.0, false, true});
      if (s.has("limit")) m.limit = s.quantity("limit", "1");
      if (s.has("range")) {
        const auto r = s.quantities("range", "1", 2);
        m.range = std::make_pair(r[0], r[1]);
      }
      if (m.limit && m.range) s.fail("range", "give either limit or range, not both");
      m.why = s.text("why");
      // stability = true: a numerical-stability criterion (energy created), not an accuracy gate:
      // `sweep --stability` classes a run failing it unstable, not wrong (issue #19).
      m.stability = s.flag("stability", false);
      // Kinds that read the reference's curve: a published scalar ("value") has none.
      const bool needs_curve = m.kind == "epsilon_percent" || m.kind == "arrival_time_error" ||
                               m.kind == "impulse_rel_error" || m.kind == "peak_time_rel_error" ||
                               m.kind == "band_fraction" || m.kind == "peak_over_reference_peak" ||
                               m.kind == "energy_created";
      using KeyName = std::pair<std::string, std::string>;
      for (const auto& [key, name] : {KeyName{"reference", m.reference}, KeyName{"reference_upper", m.reference_upper}}) {
        if (name.empty()) continue;
        const auto* r = plan.reference(name);
        if (!r) s.fail(key, "no reference named '" + name + "' in [validation.references]");
        if (needs_curve && r->kind == "value") s.fail(key, "kind '" + m.kind + "' needs a curve; '" + name + "' is a value");
      }
      plan.metrics.push_back(m);
    }
  }
  auto c = v.optional_section("convergence");
  if (c && c->has("slack"))
    c->fail("slack", "replaced by relative_slack (dimensionless): the gate now passes when every next finer value "
                     "q_{i+1} <= q_i * (1 + relative_slack); rename the key and give a relative tolerance");
  if (c && !c->flag("enabled", true)) {
    c->skip("parameter"), c->skip("linked"), c->skip("linked_values"), c->skip("values"), c->skip("labels"), c->skip("metrics"), c->skip("finest"),
        c->skip("finest_label"), c->skip("relative_slack"), c->skip("absolute_slack"), c->skip("why");
    c.reset();
  }
  if (c) {
    ConvergenceSpec cs;
    cs.parameter = c->text("parameter");
    cs.linked = c->text_list("linked", std::vector<std::string>{});
    cs.values = c->literal_list("values");
    // Default labels: the values as written, without the TOML quotes ("5 mm", not "'5 mm'"): they
    // name the run folders and the table rows.
    std::vector<std::string> unquoted = cs.values;
    for (auto& l : unquoted)
      if (l.size() >= 2 && (l.front() == '\'' || l.front() == '"') && l.back() == l.front()) l = l.substr(1, l.size() - 2);
    cs.labels = c->text_list("labels", unquoted);
    if (cs.labels.size() != cs.values.size()) c->fail("labels", "needs one label per value");
    if (c->has("finest")) {
      cs.finest = c->literal_list("finest").front();
      cs.finest_label = c->text("finest_label", cs.finest);
    }
    // One linked value per convergence value, and with a finest run one more for it (the last).
    const std::size_t linked_count = cs.values.size() + (cs.finest.empty() ? 0 : 1);
    if (auto lv = c->optional_section("linked_values"))
      for (const auto& k : lv->value_keys()) {
        if (std::find(cs.linked.begin(), cs.linked.end(), k) == cs.linked.end())
          lv->fail(k, "not one of the linked keys");
        cs.linked_values[k] = lv->literal_list(k);
        if (cs.linked_values[k].size() != linked_count)
          lv->fail(k, cs.finest.empty() ? "needs one value per convergence value"
                                        : "needs one value per convergence value and one more, the last, for the finest run");
      }
    cs.metrics = c->text_list("metrics");
    cs.relative_slack = c->quantity("relative_slack", "1", std::nullopt, Range::non_negative());
    // [validation.convergence.absolute_slack]: per metric, in the metric's own unit, a floor for
    // quantities that level off near zero (a relative slack alone fails 0.005 -> 0.007).
    if (auto a = c->optional_section("absolute_slack"))
      for (const auto& m : a->value_keys()) {
        if (std::find(cs.metrics.begin(), cs.metrics.end(), m) == cs.metrics.end())
          a->fail(m, "not a metric of this convergence study");
        cs.absolute_slack[m] = a->quantity(m, "1", std::nullopt, Range::non_negative());
      }
    cs.why = c->text("why");
    for (const auto& m : cs.metrics) {
      bool found = false;
      for (const auto& spec : plan.metrics) found = found || spec.name == m;
      if (!found) c->fail("metrics", "no metric named '" + m + "'");
    }
    plan.convergence = cs;
  }
  if (auto vs = v.optional_section("variants")) {
    for (const auto& name : vs->table_keys()) {
      auto s = vs->section(name);
      // enabled = false: a variant a tier does not run (its metrics must then be disabled too).
      if (!s.flag("enabled", true)) {
        vs->skip(name);
        continue;
      }
      VariantSpec var;
      var.name = name;
      var.overrides = s.text_list("set");
      var.description = s.text("description", std::string());
      var.model_uncertainty = s.flag("model_uncertainty", false);
      plan.variants.push_back(var);
    }
  }
  // "base" or an enabled variant
  const auto is_run = [&plan](const std::string& name) {
    return name == "base" || std::any_of(plan.variants.begin(), plan.variants.end(),
                                         [&](const VariantSpec& var) { return var.name == name; });
  };
  const std::string no_variant = "' (or it is disabled: enabled = false)";
  for (const auto& m : plan.metrics) {
    if (!is_run(m.run)) v.section("metrics").section(m.name).fail("run", "no variant named '" + m.run + no_variant);
    if (m.minus_run.empty()) continue;
    if (!is_run(m.minus_run) || m.minus_run == m.run)
      v.section("metrics").section(m.name).fail(
          "minus_run", is_run(m.minus_run) ? "must differ from run" : "no variant named '" + m.minus_run + no_variant);
  }
  for (const auto& r : plan.references)
    if (!r.run.empty() && !is_run(r.run))
      v.section("references").section(r.name).fail("run", "no variant named '" + r.run + no_variant);
  if (auto fs = v.optional_section("figures")) {
    for (const auto& name : fs->table_keys()) {
      auto s = fs->section(name);
      FigureSpec f;
      f.name = name;
      f.title = s.text("title");
      f.probe = s.text("probe");
      f.runs = s.text_list("runs", std::vector<std::string>{"base"});
      f.references = s.text_list("references", std::vector<std::string>{});
      f.x_label = s.text("x_label", std::string("t [s]"));
      f.y_label = s.text("y_label", f.probe);
      f.y_scale = s.quantity("y_scale", "1", 1.0);
      for (const auto& r : f.references)
        if (!plan.reference(r)) s.fail("references", "no reference named '" + r + "'");
      plan.figures.push_back(f);
    }
  }
  if (auto pt = v.optional_section("parameter_table")) {
    ParameterTableSpec t;
    t.table = pt->text("table");
    t.paper = pt->existing_file("paper").string();
    t.columns = pt->text_list("columns");
    for (const auto& c : t.columns)
      if (!is_run(c)) pt->fail("columns", "no variant named '" + c + no_variant);
    // rows: quantity = "key" or "key [unit]" (the value shown in that unit)
    auto rows = pt->section("rows");
    for (const auto& q : rows.value_keys()) {
      std::string key = rows.text(q), unit;
      if (const auto b = key.find(" ["); b != std::string::npos && key.back() == ']') {
        unit = key.substr(b + 2, key.size() - b - 3);
        key = key.substr(0, b);
        if (!parse_unit(unit)) rows.fail(q, "unknown unit '" + unit + "'");
      }
      t.rows.push_back({q, key, unit});
    }
    plan.parameter_table = t;
  }
  if (auto ss = v.optional_section("snapshots")) {
    for (const auto& name : ss->table_keys()) {
      auto s = ss->section(name);
      SnapshotSpec sn;
      sn.name = name;
      sn.title = s.text("title", std::string());
      sn.run = s.text("run", std::string("base"));
      sn.times = s.quantity_list("times", "s", Range::non_negative());
      if (s.has("xlim")) sn.xlim = s.quantities("xlim", "m", 2);
      if (s.has("ylim")) sn.ylim = s.quantities("ylim", "m", 2);
      sn.stress = s.text("stress", std::string("von_mises"), {"von_mises", "sxx", "syy", "sxy"});
      if (!is_run(sn.run)) s.fail("run", "no variant named '" + sn.run + no_variant);
      plan.snapshots.push_back(sn);
    }
  }
  return plan;
}

}  // namespace mpsfem::validation
