#include "core/units.hpp"

#include <cctype>
#include <cmath>
#include <numbers>
#include <sstream>
#include <utility>
#include <vector>

namespace mpsfem {
namespace {

struct Symbol {
  const char* name;
  Unit unit;
};

// Base symbols, tried before prefixes so that "m" is the metre and "mm" the millimetre.
const std::vector<Symbol>& symbols() {
  static const std::vector<Symbol> s = {
      {"m", {{0, 1, 0}, 1.0}},
      {"s", {{0, 0, 1}, 1.0}},
      {"min", {{0, 0, 1}, 60.0}},
      {"h", {{0, 0, 1}, 3600.0}},
      {"g", {{1, 0, 0}, 1e-3}},
      {"Pa", {{1, -1, -2}, 1.0}},
      {"N", {{1, 1, -2}, 1.0}},
      {"J", {{1, 2, -2}, 1.0}},
      {"Hz", {{0, 0, -1}, 1.0}},
      {"rad", {{0, 0, 0}, 1.0}},
      {"deg", {{0, 0, 0}, std::numbers::pi / 180.0}},
      {"1", {{0, 0, 0}, 1.0}},
  };
  return s;
}

const std::vector<std::pair<const char*, double>>& prefixes() {
  static const std::vector<std::pair<const char*, double>> p = {
      {"G", 1e9}, {"M", 1e6}, {"k", 1e3}, {"c", 1e-2}, {"m", 1e-3}, {"u", 1e-6}, {"n", 1e-9}};
  return p;
}

std::optional<Unit> parse_symbol(const std::string& sym) {
  for (const auto& s : symbols())
    if (sym == s.name) return s.unit;
  for (const auto& [p, f] : prefixes()) {
    const std::string ps(p);
    if (sym.size() > ps.size() && sym.compare(0, ps.size(), ps) == 0) {
      const std::string rest = sym.substr(ps.size());
      for (const auto& s : symbols())
        if (rest == s.name && rest != "1" && rest != "deg" && rest != "rad" && rest != "min" && rest != "h") {
          Unit u = s.unit;
          u.to_si *= f;
          return u;
        }
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<Unit> parse_unit(const std::string& text) {
  Unit result;
  int sign = +1;  // +1 before '/', -1 after
  std::size_t i = 0;
  bool expect_factor = true;
  while (i < text.size()) {
    const char c = text[i];
    if (std::isspace(static_cast<unsigned char>(c))) { ++i; continue; }
    if (c == '*' || c == '.') { if (expect_factor) return std::nullopt; expect_factor = true; ++i; continue; }
    if (c == '/') { if (expect_factor || sign < 0) return std::nullopt; sign = -1; expect_factor = true; ++i; continue; }
    if (!expect_factor) {
      // "kg m^-3" style: a space-separated product.
      expect_factor = true;
    }
    std::size_t j = i;
    while (j < text.size() && (std::isalnum(static_cast<unsigned char>(text[j])))) ++j;
    if (j == i) return std::nullopt;
    const std::string sym = text.substr(i, j - i);
    int power = 1;
    if (j < text.size() && text[j] == '^') {
      std::size_t k = j + 1;
      if (k < text.size() && (text[k] == '-' || text[k] == '+')) ++k;
      std::size_t e = k;
      while (e < text.size() && std::isdigit(static_cast<unsigned char>(text[e]))) ++e;
      if (e == k) return std::nullopt;
      power = std::stoi(text.substr(j + 1, e - j - 1));
      j = e;
    }
    auto u = parse_symbol(sym);
    if (!u) return std::nullopt;
    for (int d = 0; d < 3; ++d) result.dimension[d] += sign * power * u->dimension[d];
    result.to_si *= std::pow(u->to_si, sign * power);
    expect_factor = false;
    i = j;
  }
  if (expect_factor && !text.empty() && text.find_first_not_of(" ") != std::string::npos) return std::nullopt;
  return result;
}

std::string describe_dimension(const Unit& u) {
  static const char* names[3] = {"kg", "m", "s"};
  std::ostringstream os;
  bool any = false;
  for (int d = 0; d < 3; ++d) {
    if (u.dimension[d] == 0) continue;
    if (any) os << ' ';
    os << names[d];
    if (u.dimension[d] != 1) os << '^' << u.dimension[d];
    any = true;
  }
  return any ? os.str() : "dimensionless";
}

}  // namespace mpsfem
