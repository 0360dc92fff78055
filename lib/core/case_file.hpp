#pragma once
// Strict reading of a case file (TOML, SI units). Every value is read through a Section getter,
// which checks its type, unit and range and records the resolved value (defaults included).
// After the scene is built, `check_all_read()` rejects any key nobody asked for.
// Errors are InputError naming the file, the line, the dotted key and what is wrong.
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <toml++/toml.h>

namespace mpsfem {

/// Allowed interval of a numeric value.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_inclusive = true;
  bool max_inclusive = true;

  static Range any() { return {}; }
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), false, true}; }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), true, true}; }
  static Range open(double lo, double hi) { return {lo, hi, false, false}; }
  static Range closed(double lo, double hi) { return {lo, hi, true, true}; }
  bool contains(double v) const;
  std::string describe() const;
};

class CaseFile;

/// A table of the case file at a dotted path ("" is the root).
class Section {
public:
  Section(CaseFile& file, std::string path, const toml::table* table);

  const std::string& path() const { return path_; }
  bool has(const std::string& key) const;
  /// Names of the sub-tables (e.g. the structures under [structure]), in file order.
  std::vector<std::string> table_keys() const;
  /// Names of the plain values (not tables), in file order.
  std::vector<std::string> value_keys() const;

  /// A physical quantity converted to SI. `unit` is the SI unit the key expects ("Pa", "m",
  /// "kg/m^3", "1" for dimensionless); the file may give a bare number in that unit or a
  /// string with any unit of the same dimension ("10 MPa").
  double quantity(const std::string& key, const std::string& unit, std::optional<double> fallback = {},
                  Range range = Range::any());
  /// A length [m] that the file may also give in particle spacings, "1e-4 dp" (a tolerance that
  /// keeps its share of the resolution when dp is refined); stored resolved, in metres.
  double length_or_dp(const std::string& key, double dp, std::optional<double> fallback = {},
                      Range range = Range::any());
  /// A fixed-length vector of quantities, e.g. a point [0.2, 0.0] or ["0.2 m", "0 m"].
  std::vector<double> quantities(const std::string& key, const std::string& unit, std::size_t length,
                                 std::optional<std::vector<double>> fallback = {});
  /// A list of quantities of any length >= 1.
  std::vector<double> quantity_list(const std::string& key, const std::string& unit,
                                    Range range = Range::any());
  long integer(const std::string& key, std::optional<long> fallback = {}, Range range = Range::any());
  bool flag(const std::string& key, std::optional<bool> fallback = {});
  std::string text(const std::string& key, std::optional<std::string> fallback = {},
                   const std::vector<std::string>& choices = {});
  std::vector<std::string> text_list(const std::string& key,
                                     std::optional<std::vector<std::string>> fallback = {});
  /// The elements of an array as TOML text (strings quoted), for values handed on as overrides.
  std::vector<std::string> literal_list(const std::string& key);
  /// A path relative to the case directory; must exist.
  std::filesystem::path existing_file(const std::string& key);
  /// A path relative to the reference-data directory (CaseFile::set_reference_dir: the public
  /// curves are read from there, never copied into the repository); must exist.
  std::filesystem::path reference_file(const std::string& key);

  Section section(const std::string& key);                 // required sub-table
  std::optional<Section> optional_section(const std::string& key);
  /// Records a value the scene derived from others (e.g. a wave speed), so that it is printed and
  /// stored with the resolved parameters.
  void derived(const std::string& key, double value, const std::string& unit);
  /// Marks a whole sub-table as read without checking it (for tables read by another pass).
  void skip(const std::string& key);

  /// Throws InputError at this key (for checks across several values).
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

private:
  const toml::node* lookup(const std::string& key) const;
  const toml::node& require(const std::string& key) const;
  std::string full(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  void record(const std::string& key, toml::node&& value, const std::string& unit = "");
  /// `dp`, when given, also admits "<number> dp" (a length in particle spacings).
  double to_quantity(const std::string& key, const toml::node& node, const std::string& unit,
                     std::optional<double> dp = std::nullopt) const;
  /// quantity(), with the range check and the record; `dp` as in to_quantity.
  double checked_quantity(const std::string& key, const std::string& unit, std::optional<double> fallback, Range range,
                          std::optional<double> dp);

  CaseFile& file_;
  std::string path_;
  const toml::table* table_;
};

class CaseFile {
public:
  /// Loads `file`, applies the overrides of [tiers.<tier>] (if the tier is not empty) and then
  /// the `key=value` overrides in order. The [tiers] table itself is not part of the scene.
  static std::unique_ptr<CaseFile> load(const std::filesystem::path& file, const std::string& tier,
                                        const std::vector<std::string>& overrides);

  Section root() { return Section(*this, "", &tree_); }
  const std::filesystem::path& file() const { return file_; }
  std::filesystem::path directory() const { return file_.parent_path(); }
  const std::string& tier() const { return tier_; }
  /// Where Section::reference_file looks (--reference-dir or $MPSFEM_REFERENCE_DIR); empty: none.
  void set_reference_dir(std::filesystem::path dir) { reference_dir_ = std::move(dir); }
  const std::filesystem::path& reference_dir() const { return reference_dir_; }
  std::vector<std::string> tiers() const { return tiers_; }

  /// Every key in the file must have been read; otherwise InputError naming the first stray one.
  void check_all_read() const;
  /// The resolved values as TOML (SI numbers; units in a comment) and as JSON.
  std::string resolved_toml() const;
  std::string resolved_json() const;
  const toml::table& resolved() const { return resolved_; }

  // Used by Section.
  std::string where(const std::string& full_key, const toml::node* node) const;
  void mark_read(const std::string& full_key) { read_.insert(full_key); }
  void mark_entered(const std::string& full_key) { entered_.insert(full_key); }
  void record(const std::string& full_key, toml::node&& value, const std::string& unit);

private:
  CaseFile() = default;
  void apply_override(const std::string& key, const std::string& value, const std::string& origin);
  void check_table(const toml::table& t, const std::string& prefix) const;

  std::filesystem::path file_;
  std::filesystem::path reference_dir_;
  std::string tier_;
  std::vector<std::string> tiers_;
  toml::table tree_;
  toml::table resolved_;
  std::map<std::string, std::string> units_;
  std::map<std::string, std::string> override_origin_;
  std::set<std::string> read_;
  std::set<std::string> entered_;
};

/// Splits "a.b.c" into its parts.
std::vector<std::string> split_dotted(const std::string& key);

}  // namespace mpsfem
