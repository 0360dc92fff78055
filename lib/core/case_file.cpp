#include "core/case_file.hpp"

#include <cmath>
#include <functional>
#include <sstream>

#include "core/error.hpp"
#include "core/units.hpp"

namespace mpsfem {

std::vector<std::string> split_dotted(const std::string& key) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : key) {
    if (c == '.') {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  parts.push_back(cur);
  return parts;
}

// ---------------------------------------------------------------- Range
bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  const bool lo = min_inclusive ? v >= min : v > min;
  const bool hi = max_inclusive ? v <= max : v < max;
  return lo && hi;
}

std::string Range::describe() const {
  std::ostringstream os;
  os << (min_inclusive ? '[' : '(') << min << ", " << max << (max_inclusive ? ']' : ')');
  return os.str();
}

// ---------------------------------------------------------------- CaseFile
std::unique_ptr<CaseFile> CaseFile::load(const std::filesystem::path& file, const std::string& tier,
                                         const std::vector<std::string>& overrides) {
  std::unique_ptr<CaseFile> cf(new CaseFile());
  cf->file_ = file;
  cf->tier_ = tier;
  if (!std::filesystem::exists(file)) throw InputError(file.string(), "", "case file not found");
  try {
    cf->tree_ = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    throw InputError(file.string() + ":" + std::to_string(e.source().begin.line), "",
                     std::string("not valid TOML: ") + std::string(e.description()));
  }
  // Tier overrides: [tiers.<name>] holds dotted keys -> values.
  if (auto* tiers = cf->tree_.get("tiers")) {
    if (!tiers->is_table()) throw InputError(cf->where("tiers", tiers), "tiers", "must be a table");
    const toml::table tiers_table = *tiers->as_table();
    for (auto&& [name, node] : tiers_table) cf->tiers_.emplace_back(name.str());
    cf->tree_.erase("tiers");
    if (!tier.empty()) {
      auto* t = tiers_table.get(tier);
      if (!t || !t->is_table())
        throw InputError(file.string(), "tiers." + tier, "no such tier in this case");
      for (auto&& [key, value] : *t->as_table()) {
        std::ostringstream os;
        if (value.is_string())
          os << *value.value<std::string>();
        else
          os << toml::toml_formatter{value};
        // Strings are re-quoted so that "5 mm" stays a string.
        std::string text = os.str();
        if (value.is_string()) text = '"' + text + '"';
        cf->apply_override(std::string(key.str()), text, "tier '" + tier + "'");
      }
    }
  } else if (!tier.empty()) {
    throw InputError(file.string(), "tiers." + tier, "this case defines no tiers");
  }
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError(file.string(), o, "--set expects key=value");
    cf->apply_override(o.substr(0, eq), o.substr(eq + 1), "--set");
  }
  return cf;
}

void CaseFile::apply_override(const std::string& key, const std::string& value, const std::string& origin) {
  toml::table parsed;
  toml::node_view<toml::node> node;
  bool ok = true;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    ok = false;
  }
  if (!ok) {  // a bare word such as 4mm or SFBI is taken as a string
    parsed = toml::table{};
    parsed.insert("v", value);
  }
  const auto parts = split_dotted(key);
  toml::table* t = &tree_;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    auto* child = t->get(parts[i]);
    if (!child) {
      t->insert(parts[i], toml::table{});
      child = t->get(parts[i]);
    }
    if (!child->is_table())
      throw InputError(file_.string(), key, origin + ": '" + parts[i] + "' is a value, not a table");
    t = child->as_table();
  }
  t->insert_or_assign(parts.back(), *parsed.get("v"));
  override_origin_[key] = origin;
}

std::string CaseFile::where(const std::string& full_key, const toml::node* node) const {
  auto it = override_origin_.find(full_key);
  if (it != override_origin_.end()) return file_.string() + " (" + it->second + ")";
  if (node && node->source().begin.line > 0)
    return file_.string() + ":" + std::to_string(node->source().begin.line);
  return file_.string();
}

void CaseFile::record(const std::string& full_key, toml::node&& value, const std::string& unit) {
  const auto parts = split_dotted(full_key);
  toml::table* t = &resolved_;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    auto* child = t->get(parts[i]);
    if (!child || !child->is_table()) {
      t->insert_or_assign(parts[i], toml::table{});
      child = t->get(parts[i]);
    }
    t = child->as_table();
  }
  t->insert_or_assign(parts.back(), std::move(value));
  if (!unit.empty() && unit != "1") units_[full_key] = unit;
  read_.insert(full_key);
}

void CaseFile::check_table(const toml::table& t, const std::string& prefix) const {
  for (auto&& [k, node] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (read_.count(key)) continue;
    if (node.is_table()) {
      if (!entered_.count(key))
        throw InputError(where(key, &node), key, "unknown table (not used by this scene; check its spelling)");
      check_table(*node.as_table(), key);
      continue;
    }
    throw InputError(where(key, &node), key, "unknown key (not used by this scene; check its spelling and section)");
  }
}

void CaseFile::check_all_read() const { check_table(tree_, ""); }

std::string CaseFile::resolved_toml() const {
  // One line per value: dotted key = SI value  # unit
  std::ostringstream os;
  std::function<void(const toml::table&, const std::string&)> walk = [&](const toml::table& t, const std::string& p) {
    for (auto&& [k, node] : t) {
      const std::string key = p.empty() ? std::string(k.str()) : p + "." + std::string(k.str());
      if (node.is_table()) {
        walk(*node.as_table(), key);
        continue;
      }
      os << key << " = " << toml::toml_formatter{node};
      auto u = units_.find(key);
      if (u != units_.end()) os << "  # " << u->second;
      os << '\n';
    }
  };
  walk(resolved_, "");
  return os.str();
}

std::string CaseFile::resolved_json() const {
  std::ostringstream os;
  os << toml::json_formatter{resolved_};
  return os.str();
}

// ---------------------------------------------------------------- Section
Section::Section(CaseFile& file, std::string path, const toml::table* table)
    : file_(file), path_(std::move(path)), table_(table) {}

const toml::node* Section::lookup(const std::string& key) const { return table_ ? table_->get(key) : nullptr; }

bool Section::has(const std::string& key) const { return lookup(key) != nullptr; }

std::vector<std::string> Section::table_keys() const {
  std::vector<std::string> keys;
  if (!table_) return keys;
  for (auto&& [k, node] : *table_)
    if (node.is_table()) keys.emplace_back(k.str());
  return keys;
}

std::vector<std::string> Section::value_keys() const {
  std::vector<std::string> keys;
  if (!table_) return keys;
  for (auto&& [k, node] : *table_)
    if (!node.is_table()) keys.emplace_back(k.str());
  return keys;
}

void Section::fail(const std::string& key, const std::string& what) const {
  throw InputError(file_.where(full(key), lookup(key)), full(key), what);
}

const toml::node& Section::require(const std::string& key) const {
  const auto* n = lookup(key);
  if (!n) throw InputError(file_.where(full(key), nullptr), full(key), "missing value (required)");
  return *n;
}

void Section::record(const std::string& key, toml::node&& value, const std::string& unit) {
  file_.record(full(key), std::move(value), unit);
}

double Section::to_quantity(const std::string& key, const toml::node& node, const std::string& unit,
                            std::optional<double> dp) const {
  const auto expected = parse_unit(unit);
  if (!expected) throw std::logic_error("unknown expected unit '" + unit + "' for " + full(key));
  if (node.is_number()) return *node.value<double>() * expected->to_si;
  if (node.is_string()) {
    const std::string s = *node.value<std::string>();
    std::size_t used = 0;
    double number = 0.0;
    try {
      number = std::stod(s, &used);
    } catch (const std::exception&) {
      fail(key, "'" + s + "' is not a number with a unit (expected e.g. \"1.5 " + unit + "\")");
    }
    const std::string unit_text = s.substr(used);
    const auto first = unit_text.find_first_not_of(' ');
    if (first == std::string::npos) return number * expected->to_si;
    if (dp && unit_text.substr(first) == "dp") return number * *dp;  // a length in particle spacings
    const auto given = parse_unit(unit_text);
    if (!given) fail(key, "unknown unit '" + unit_text.substr(first) + "'");
    if (!given->same_dimension(*expected))
      fail(key, "wrong unit: '" + s + "' is " + describe_dimension(*given) + ", expected " +
                    describe_dimension(*expected) + " (" + unit + ")");
    return number * given->to_si;
  }
  fail(key, std::string("wrong type: expected a number or a \"<number> <unit>\" string in ") + unit);
}

double Section::quantity(const std::string& key, const std::string& unit, std::optional<double> fallback,
                         Range range) {
  return checked_quantity(key, unit, fallback, range, std::nullopt);
}

double Section::checked_quantity(const std::string& key, const std::string& unit, std::optional<double> fallback,
                                 Range range, std::optional<double> dp) {
  double v;
  if (const auto* n = lookup(key)) {
    v = to_quantity(key, *n, unit, dp);
  } else if (fallback) {
    v = *fallback;
  } else {
    require(key);
    v = 0.0;
  }
  if (!range.contains(v)) {
    std::ostringstream os;
    os << "unphysical value " << v << " " << unit << ": must lie in " << range.describe();
    fail(key, os.str());
  }
  record(key, toml::value<double>(v), unit);
  return v;
}

double Section::length_or_dp(const std::string& key, double dp, std::optional<double> fallback, Range range) {
  return checked_quantity(key, "m", fallback, range, dp);
}

std::vector<double> Section::quantities(const std::string& key, const std::string& unit, std::size_t length,
                                        std::optional<std::vector<double>> fallback) {
  std::vector<double> out;
  if (const auto* n = lookup(key)) {
    if (!n->is_array()) fail(key, "wrong type: expected an array of " + std::to_string(length) + " values");
    const auto& arr = *n->as_array();
    if (arr.size() != length)
      fail(key, "expected " + std::to_string(length) + " values, got " + std::to_string(arr.size()));
    for (const auto& e : arr) out.push_back(to_quantity(key, e, unit));
  } else if (fallback) {
    out = *fallback;
  } else {
    require(key);
  }
  toml::array a;
  for (double v : out) a.push_back(v);
  record(key, std::move(a), unit);
  return out;
}

std::vector<double> Section::quantity_list(const std::string& key, const std::string& unit, Range range) {
  const auto& n = require(key);
  if (!n.is_array() || n.as_array()->empty()) fail(key, "wrong type: expected a non-empty array");
  std::vector<double> out;
  toml::array a;
  for (const auto& e : *n.as_array()) {
    const double v = to_quantity(key, e, unit);
    if (!range.contains(v)) fail(key, "value " + std::to_string(v) + " must lie in " + range.describe());
    out.push_back(v);
    a.push_back(v);
  }
  record(key, std::move(a), unit);
  return out;
}

long Section::integer(const std::string& key, std::optional<long> fallback, Range range) {
  long v;
  if (const auto* n = lookup(key)) {
    if (!n->is_integer()) fail(key, "wrong type: expected an integer");
    v = static_cast<long>(*n->value<int64_t>());
  } else if (fallback) {
    v = *fallback;
  } else {
    require(key);
    v = 0;
  }
  if (!range.contains(static_cast<double>(v)))
    fail(key, "value " + std::to_string(v) + " must lie in " + range.describe());
  record(key, toml::value<int64_t>(v));
  return v;
}

bool Section::flag(const std::string& key, std::optional<bool> fallback) {
  bool v;
  if (const auto* n = lookup(key)) {
    if (!n->is_boolean()) fail(key, "wrong type: expected true or false");
    v = *n->value<bool>();
  } else if (fallback) {
    v = *fallback;
  } else {
    require(key);
    v = false;
  }
  record(key, toml::value<bool>(v));
  return v;
}

std::string Section::text(const std::string& key, std::optional<std::string> fallback,
                          const std::vector<std::string>& choices) {
  std::string v;
  if (const auto* n = lookup(key)) {
    if (!n->is_string()) fail(key, "wrong type: expected a string");
    v = *n->value<std::string>();
  } else if (fallback) {
    v = *fallback;
  } else {
    require(key);
  }
  if (!choices.empty()) {
    bool ok = false;
    std::string list;
    for (const auto& c : choices) {
      ok = ok || c == v;
      list += (list.empty() ? "" : ", ") + c;
    }
    if (!ok) fail(key, "'" + v + "' is not one of: " + list);
  }
  record(key, toml::value<std::string>(v));
  return v;
}

std::vector<std::string> Section::text_list(const std::string& key,
                                            std::optional<std::vector<std::string>> fallback) {
  std::vector<std::string> out;
  if (const auto* n = lookup(key)) {
    if (!n->is_array()) fail(key, "wrong type: expected an array of strings");
    for (const auto& e : *n->as_array()) {
      if (!e.is_string()) fail(key, "wrong type: expected an array of strings");
      out.push_back(*e.value<std::string>());
    }
  } else if (fallback) {
    out = *fallback;
  } else {
    require(key);
  }
  toml::array a;
  for (const auto& s : out) a.push_back(s);
  record(key, std::move(a));
  return out;
}

std::vector<std::string> Section::literal_list(const std::string& key) {
  const auto& n = require(key);
  if (!n.is_array() || n.as_array()->empty()) fail(key, "wrong type: expected a non-empty array");
  std::vector<std::string> out;
  for (const auto& e : *n.as_array()) {
    std::ostringstream os;
    os << toml::toml_formatter{e};
    out.push_back(os.str());
  }
  record(key, toml::array(*n.as_array()));
  return out;
}

std::filesystem::path Section::existing_file(const std::string& key) {
  const std::string rel = text(key);
  const auto p = file_.directory() / rel;
  if (!std::filesystem::exists(p)) fail(key, "file not found: " + p.string());
  return p;
}

std::filesystem::path Section::reference_file(const std::string& key) {
  const std::string rel = text(key);
  if (file_.reference_dir().empty())
    fail(key, "'" + rel + "' is in the reference data: pass --reference-dir or set MPSFEM_REFERENCE_DIR");
  const auto p = file_.reference_dir() / rel;
  if (!std::filesystem::exists(p)) fail(key, "reference file not found: " + p.string());
  return p;
}

Section Section::section(const std::string& key) {
  const auto& n = require(key);
  if (!n.is_table()) fail(key, "wrong type: expected a table [" + full(key) + "]");
  file_.mark_entered(full(key));
  return Section(file_, full(key), n.as_table());
}

std::optional<Section> Section::optional_section(const std::string& key) {
  const auto* n = lookup(key);
  if (!n) return std::nullopt;
  if (!n->is_table()) fail(key, "wrong type: expected a table [" + full(key) + "]");
  file_.mark_entered(full(key));
  return Section(file_, full(key), n->as_table());
}

void Section::derived(const std::string& key, double value, const std::string& unit) {
  record(key, toml::value<double>(value), unit);
}

void Section::skip(const std::string& key) { file_.mark_read(full(key)); }

}  // namespace mpsfem
