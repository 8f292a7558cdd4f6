#include "engine/scene/toml_reader.hpp"

#include <cmath>
#include <sstream>

namespace iksph {

namespace {

// The value as the message quotes it: one line, numbers as a user would write them.
std::string describe(const toml::node& n) {
  if (n.is_table()) return "a table";
  if (const auto* array = n.as_array()) {
    std::string out = "[";
    for (std::size_t k = 0; k < array->size(); ++k) {
      if (k) out += ", ";
      out += describe(*array->get(k));
    }
    return out + "]";
  }
  std::ostringstream out;
  if (n.is_floating_point()) {
    out.precision(10);
    out << n.value<double>().value();
  } else if (n.is_string()) {
    out << '\'' << n.value<std::string>().value() << '\'';
  } else {
    n.visit([&out](const auto& v) { out << v; });
  }
  return out.str();
}

}  // namespace

TomlReader::TomlReader(const toml::table& table, std::string path, std::string file)
    : table_(table), path_(std::move(path)), file_(std::move(file)) {}

std::string TomlReader::dotted(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

std::string TomlReader::where(const toml::node* n) const {
  const auto& src = n ? n->source() : table_.source();
  std::ostringstream out;
  out << file_;
  if (src.begin.line > 0) out << ":" << src.begin.line;
  return out.str();
}

void TomlReader::fail(std::string_view key, const std::string& message) const {
  const toml::node* n = table_.get(key);
  std::string text = where(n) + ": " + dotted(key);
  if (n) text += " = " + describe(*n);
  throw InputError(text + ": " + message);
}

void TomlReader::fail_here(const std::string& message) const {
  throw InputError(where(nullptr) + ": " + (path_.empty() ? "scene" : path_) + ": " + message);
}

void TomlReader::require(std::string_view key, bool ok, double, const std::string& allowed) const {
  if (!ok) fail(key, "must be " + allowed);
}

const toml::node& TomlReader::node(std::string_view key) const {
  read_.emplace(key);
  const toml::node* n = table_.get(key);
  if (!n) fail_here("missing required key '" + dotted(key) + "'");
  return *n;
}

double TomlReader::number(std::string_view key) const {
  const toml::node& n = node(key);
  if (!n.is_number()) fail(key, "expected a number");
  const double v = n.value<double>().value();
  if (!std::isfinite(v)) fail(key, "must be a finite number");
  return v;
}

double TomlReader::number(std::string_view key, double fallback) const {
  read_.emplace(key);
  return has(key) ? number(key) : fallback;
}

long TomlReader::integer(std::string_view key, long fallback) const {
  read_.emplace(key);
  if (!has(key)) return fallback;
  const toml::node& n = node(key);
  if (!n.is_integer()) fail(key, "expected an integer");
  return static_cast<long>(n.value<int64_t>().value());
}

bool TomlReader::boolean(std::string_view key, bool fallback) const {
  read_.emplace(key);
  if (!has(key)) return fallback;
  const toml::node& n = node(key);
  if (!n.is_boolean()) fail(key, "expected true or false");
  return n.value<bool>().value();
}

std::string TomlReader::string(std::string_view key) const {
  const toml::node& n = node(key);
  if (!n.is_string()) fail(key, "expected a string");
  return n.value<std::string>().value();
}

std::string TomlReader::string(std::string_view key, std::string fallback) const {
  read_.emplace(key);
  return has(key) ? string(key) : fallback;
}

std::string TomlReader::choice(std::string_view key, std::string fallback,
                               const std::vector<std::string>& allowed) const {
  const std::string v = string(key, std::move(fallback));
  for (const auto& a : allowed)
    if (a == v) return v;
  std::string list;
  for (const auto& a : allowed)
    list += (list.empty() ? "" : ", ") + a;
  fail(key, "must be one of: " + list);
}

std::vector<double> TomlReader::vector(std::string_view key, int size) const {
  const toml::node& n = node(key);
  const toml::array* a = n.as_array();
  if (!a || static_cast<int>(a->size()) != size)
    fail(key, "expected an array of " + std::to_string(size) + " numbers");
  std::vector<double> out;
  for (const auto& e : *a) {
    if (!e.is_number()) fail(key, "expected an array of " + std::to_string(size) + " numbers");
    const double v = e.value<double>().value();
    if (!std::isfinite(v)) fail(key, "must hold finite numbers");
    out.push_back(v);
  }
  return out;
}

std::vector<double> TomlReader::vector(std::string_view key, int size,
                                       std::vector<double> fallback) const {
  read_.emplace(key);
  return has(key) ? vector(key, size) : fallback;
}

std::vector<std::string> TomlReader::strings(std::string_view key) const {
  read_.emplace(key);
  std::vector<std::string> out;
  if (!has(key)) return out;
  const toml::array* a = node(key).as_array();
  if (!a) fail(key, "expected an array of strings");
  for (const auto& e : *a) {
    if (!e.is_string()) fail(key, "expected an array of strings");
    out.push_back(e.value<std::string>().value());
  }
  return out;
}

std::vector<std::vector<double>> TomlReader::points(std::string_view key, int size) const {
  const toml::array* a = node(key).as_array();
  const std::string expected =
      "expected an array of points, each of " + std::to_string(size) + " numbers";
  if (!a) fail(key, expected);
  std::vector<std::vector<double>> out;
  for (const auto& e : *a) {
    const toml::array* p = e.as_array();
    if (!p || static_cast<int>(p->size()) != size) fail(key, expected);
    std::vector<double> point;
    for (const auto& c : *p) {
      if (!c.is_number()) fail(key, expected);
      const double v = c.value<double>().value();
      if (!std::isfinite(v)) fail(key, "must hold finite numbers");
      point.push_back(v);
    }
    out.push_back(point);
  }
  return out;
}

TomlReader TomlReader::table(std::string_view key) const {
  static const toml::table empty;
  read_.emplace(key);
  if (!has(key)) return TomlReader(empty, dotted(key), file_);
  const toml::table* t = node(key).as_table();
  if (!t) fail(key, "expected a table");
  return TomlReader(*t, dotted(key), file_);
}

std::vector<TomlReader> TomlReader::tables(std::string_view key) const {
  read_.emplace(key);
  std::vector<TomlReader> out;
  if (!has(key)) return out;
  const toml::array* a = node(key).as_array();
  if (!a) fail(key, "expected an array of tables ([[" + dotted(key) + "]])");
  for (std::size_t k = 0; k < a->size(); ++k) {
    const toml::table* t = (*a)[k].as_table();
    if (!t) fail(key, "expected an array of tables ([[" + dotted(key) + "]])");
    out.emplace_back(*t, dotted(key) + "[" + std::to_string(k) + "]", file_);
  }
  return out;
}

void TomlReader::reject_unknown_keys() const {
  for (const auto& [key, value] : table_) {
    if (read_.count(key.str())) continue;
    std::string known;
    for (const auto& k : read_)
      known += (known.empty() ? "" : ", ") + k;
    throw InputError(where(&value) + ": unknown key '" + dotted(key.str()) + "'" +
                     (known.empty() ? "" : "; known here: " + known));
  }
}

}  // namespace iksph
