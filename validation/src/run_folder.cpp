#include "validation/src/run_folder.hpp"

#include <cctype>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace mpsfem::validation {
namespace {

std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> out;
  std::string f;
  std::istringstream is(line);
  while (std::getline(is, f, ',')) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

void collect_differences(const toml::table& a, const toml::table& b, const std::string& prefix, const std::string& skip,
                         std::vector<std::string>& out) {
  for (auto&& [k, na] : a) {
    const std::string key = prefix + std::string(k.str());
    if (key == skip) continue;
    const toml::node* nb = b.get(k);
    if (na.is_table() && nb && nb->is_table())
      collect_differences(*na.as_table(), *nb->as_table(), key + ".", skip, out);
    else if (!nb || toml::node_view<const toml::node>(&na) != toml::node_view<const toml::node>(nb))
      out.push_back(key);
  }
  for (auto&& [k, nb] : b)
    if (!a.contains(k.str()) && prefix + std::string(k.str()) != skip) out.push_back(prefix + std::string(k.str()));
}

}  // namespace

std::map<std::string, TimeSeries> read_probes_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), "", "cannot be read");
  std::string line;
  std::getline(in, line);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const auto names = split_commas(line);
  if (names.empty() || names.front() != "time")
    throw InputError(file.string() + ":1", "", "expected the header 'time,<probe>,...'");
  std::map<std::string, TimeSeries> probes;
  for (std::size_t k = 1; k < names.size(); ++k) probes[names[k]];
  for (int line_no = 2; std::getline(in, line); ++line_no) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const auto f = split_commas(line);
    const auto fail = [&](const std::string& what) { throw InputError(file.string() + ":" + std::to_string(line_no), "", what); };
    if (f.size() != names.size())
      fail(std::to_string(f.size()) + " fields, the header has " + std::to_string(names.size()));
    std::vector<double> v;
    for (const auto& field : f) {
      char* end = nullptr;
      v.push_back(std::strtod(field.c_str(), &end));
      if (field.empty() || end != field.c_str() + field.size()) fail("'" + field + "' is not a number");
    }
    for (std::size_t k = 1; k < names.size(); ++k) {
      probes[names[k]].t.push_back(v[0]);
      probes[names[k]].y.push_back(v[k]);
    }
  }
  return probes;
}

toml::table run_summary(const scene::RunResult& r) {
  toml::table t{{"steps", r.steps},
                {"wall_time_s", r.wall_time_s},
                {"simulated_time_s", r.simulated_time_s},
                {"structure_nodes", r.size.structure_nodes},
                {"structure_elements", r.size.structure_elements},
                {"structure_dofs", r.size.structure_dofs},
                {"fluid_particles", r.size.fluid_particles},
                {"peak_memory_mib", r.peak_memory_mib},
                {"fluid_solves", r.fluid_solves},
                {"ppe_iterations", r.ppe_iterations},
                {"newton_iterations", r.newton_iterations},
                {"failed", r.failed}};
  if (r.failed) t.insert("failure", r.failure);
  if (!r.revision.empty()) t.insert("revision", r.revision);
  if (r.restarted_at_step >= 0) t.insert("restarted_at_step", r.restarted_at_step);  // wall_time_s: all its parts
  return t;
}

scene::RunResult run_summary_from(const toml::table& t) {
  scene::RunResult r;
  const auto count = [&](const char* key, long fallback) {
    return static_cast<long>(t[key].value<double>().value_or(static_cast<double>(fallback)));
  };
  r.steps = count("steps", r.steps);
  r.wall_time_s = t["wall_time_s"].value<double>().value_or(r.wall_time_s);
  r.simulated_time_s = t["simulated_time_s"].value<double>().value_or(r.simulated_time_s);
  r.size.structure_nodes = count("structure_nodes", r.size.structure_nodes);
  r.size.structure_elements = count("structure_elements", r.size.structure_elements);
  r.size.structure_dofs = count("structure_dofs", r.size.structure_dofs);
  r.size.fluid_particles = count("fluid_particles", r.size.fluid_particles);
  r.peak_memory_mib = t["peak_memory_mib"].value<double>().value_or(r.peak_memory_mib);
  r.fluid_solves = count("fluid_solves", 0);
  r.ppe_iterations = count("ppe_iterations", 0);
  r.newton_iterations = count("newton_iterations", 0);
  r.failed = t["failed"].value<bool>().value_or(false);
  r.failure = t["failure"].value<std::string>().value_or("");
  r.restarted_at_step = count("restarted_at_step", -1);
  r.revision = t["revision"].value<std::string>().value_or("");
  return r;
}

void write_run_summary(const std::filesystem::path& dir, const scene::RunResult& r) {
  std::ofstream out(dir / "run.toml");
  if (!out) throw std::runtime_error("cannot write " + (dir / "run.toml").string());
  out << toml::toml_formatter{run_summary(r)} << "\n";
}

scene::RunResult read_run_summary(const std::filesystem::path& file) {
  try {
    return run_summary_from(toml::parse_file(file.string()));
  } catch (const toml::parse_error& e) {
    throw InputError(file.string() + ":" + std::to_string(e.source().begin.line), "", std::string(e.description()));
  }
}

std::vector<std::string> differing_keys(const toml::table& a, const toml::table& b, const std::string& skip) {
  std::vector<std::string> out;
  collect_differences(a, b, "", skip, out);
  return out;
}

}  // namespace mpsfem::validation
