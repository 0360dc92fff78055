#include "core/curve_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>
#include <vector>

#include "core/error.hpp"

namespace mpsfem {
namespace {

std::vector<std::string> fields_of(const std::string& line) {
  std::vector<std::string> out;
  std::string f;
  if (line.find(',') != std::string::npos) {
    std::istringstream is(line);
    while (std::getline(is, f, ',')) {
      const auto a = f.find_first_not_of(" \t\r"), b = f.find_last_not_of(" \t\r");
      out.push_back(a == std::string::npos ? "" : f.substr(a, b - a + 1));
    }
  } else {
    std::istringstream is(line);
    while (is >> f) out.push_back(f);
  }
  return out;
}

// The whole field as a number (strtod also reads "nan" and "inf", which the caller rejects).
std::optional<double> number(const std::string& f) {
  if (f.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(f.c_str(), &end);
  if (end != f.c_str() + f.size()) return std::nullopt;
  return v;
}

}  // namespace

TimeSeries read_curve(const std::string& path, int time_column, int value_column, double time_scale,
                      double value_scale, const std::string& what, int select_column,
                      double select_value) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", what + " missing or unreadable");
  TimeSeries s;
  std::string line;
  int line_no = 0;
  const std::size_t columns = static_cast<std::size_t>(std::max({time_column, value_column, select_column})) + 1;
  bool any_row = false;
  while (std::getline(in, line)) {
    ++line_no;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const auto f = fields_of(line);
    const auto fail = [&](const std::string& what) { throw InputError(path + ":" + std::to_string(line_no), "", what); };
    const auto t = f.size() > static_cast<std::size_t>(time_column) ? number(f[time_column]) : std::nullopt;
    if (!any_row && !t) continue;  // a header line
    any_row = true;
    if (f.size() < columns)
      fail("expected at least " + std::to_string(columns) + " columns, found " + std::to_string(f.size()));
    if (select_column >= 0) {
      const auto sel = number(f[select_column]);
      if (!sel) fail("'" + f[select_column] + "' is not a number");
      if (*sel != select_value) continue;
    }
    const auto y = number(f[value_column]);
    if (!t || !y) fail("'" + (t ? f[value_column] : f[time_column]) + "' is not a number");
    if (!std::isfinite(*t) || !std::isfinite(*y)) fail("value is not finite");
    if (!s.empty() && *t * time_scale <= s.t.back()) {
      std::ostringstream os;
      os << "times must increase from row to row: " << *t << " does not follow the previous row's "
         << s.t.back() / time_scale;
      fail(os.str());
    }
    s.t.push_back(*t * time_scale);
    s.y.push_back(*y * value_scale);
  }
  if (s.empty() && any_row && select_column >= 0) {
    std::ostringstream os;
    os << what << " holds no row whose column " << select_column << " equals " << select_value;
    throw InputError(path, "", os.str());
  }
  if (s.empty()) throw InputError(path, "", what + " holds no data rows (only text, headers or comments)");
  if (s.size() < 2) throw InputError(path, "", what + " holds a single data row: a curve needs at least two");
  return s;
}

}  // namespace mpsfem
