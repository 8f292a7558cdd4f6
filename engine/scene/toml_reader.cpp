#include "engine/scene/toml_reader.hpp"

#include <algorithm>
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

const toml::table& empty_table() {
  static const toml::table empty;
  return empty;
}

std::vector<std::string> split_choices(std::string_view list) {
  std::vector<std::string> out;
  while (!list.empty()) {
    const auto comma = list.find(',');
    std::string_view item = list.substr(0, comma);
    while (!item.empty() && item.front() == ' ')
      item.remove_prefix(1);
    out.emplace_back(item);
    if (comma == std::string_view::npos) break;
    list.remove_prefix(comma + 1);
  }
  return out;
}

std::string allowed_text(const KeySpec& k) {
  std::string text = "must be " + range_text(k);
  if (k.unit != "-" && k.range_note.empty()) text += " (" + std::string(k.unit) + ")";
  return text;
}

}  // namespace

void SceneErrors::raise_if_any() const {
  if (!messages_.empty()) throw InputErrors(messages_);
}

TomlReader::TomlReader(const toml::table& table, std::string path, std::string file,
                       SceneErrors& errors, toml::table& resolved)
    : table_(table),
      path_(std::move(path)),
      file_(std::move(file)),
      errors_(errors),
      resolved_(&resolved) {}

TomlReader::TomlReader(const toml::table& table, std::string path, std::string file,
                       SceneErrors& errors)
    : table_(table),
      path_(std::move(path)),
      file_(std::move(file)),
      errors_(errors),
      unrecorded_(std::make_shared<toml::table>()) {
  resolved_ = unrecorded_.get();
}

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
  errors_.add(text + ": " + message);
}

void TomlReader::fail_here(const std::string& message) const {
  errors_.add(where(nullptr) + ": " + (path_.empty() ? "scene" : path_) + ": " + message);
}

const toml::node* TomlReader::lookup(const KeySpec& k) const {
  if (const toml::node* n = table_.get(k.name)) return n;
  if (k.required()) {
    fail_here("missing required key '" + dotted(k.name) + "'");
    return nullptr;
  }
  if (k.optional()) return nullptr;
  auto doc = std::make_shared<toml::table>(toml::parse("v = " + std::string(k.fallback)));
  defaults_.push_back(doc);
  return doc->get("v");
}

void TomlReader::record(const KeySpec& k, const toml::node& value) const {
  resolved_->insert_or_assign(k.name, value);
}

void TomlReader::check_range(const KeySpec& k, double value) const {
  if (!k.admits(value)) fail(k.name, allowed_text(k));
}

double TomlReader::number(const KeySpec& k) const {
  const toml::node* n = lookup(k);
  if (!n) return std::nan("");
  if (!n->is_number()) {
    fail(k.name, "expected a number");
    return std::nan("");
  }
  const double v = n->value<double>().value();
  if (!std::isfinite(v)) {
    fail(k.name, "must be a finite number");
    return v;
  }
  check_range(k, v);
  record(k, toml::value<double>(v));
  return v;
}

long TomlReader::integer(const KeySpec& k) const {
  const toml::node* n = lookup(k);
  if (!n) return 0;
  if (!n->is_integer()) {
    fail(k.name, "expected an integer");
    return 0;
  }
  const auto v = n->value<int64_t>().value();
  check_range(k, static_cast<double>(v));
  record(k, toml::value<int64_t>(v));
  return static_cast<long>(v);
}

bool TomlReader::boolean(const KeySpec& k) const {
  const toml::node* n = lookup(k);
  if (!n) return false;
  if (!n->is_boolean()) {
    fail(k.name, "expected true or false");
    return false;
  }
  record(k, *n);
  return n->value<bool>().value();
}

std::string TomlReader::string(const KeySpec& k) const {
  const toml::node* n = lookup(k);
  if (!n) return {};
  if (!n->is_string()) {
    fail(k.name, "expected a string");
    return {};
  }
  const std::string v = n->value<std::string>().value();
  if (k.kind == KeyKind::choice && !k.choices.empty()) {
    const auto allowed = split_choices(k.choices);
    if (std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
      fail(k.name, "must be one of: " + std::string(k.choices));
      return {};
    }
  }
  record(k, *n);
  return v;
}

std::vector<double> TomlReader::vector(const KeySpec& k, int size) const {
  if (!has(k) && k.fallback == "0") {
    toml::array zeros;
    for (int d = 0; d < size; ++d)
      zeros.push_back(0.0);
    record(k, zeros);
    return std::vector<double>(size, 0.0);
  }
  const toml::node* n = lookup(k);
  if (!n) return {};
  const toml::array* a = n->as_array();
  const std::string expected = "expected an array of " + std::to_string(size) + " numbers";
  if (!a || static_cast<int>(a->size()) != size) {
    fail(k.name, expected);
    return {};
  }
  std::vector<double> out;
  toml::array written;
  for (const auto& e : *a) {
    if (!e.is_number()) {
      fail(k.name, expected);
      return {};
    }
    const double v = e.value<double>().value();
    if (!std::isfinite(v)) {
      fail(k.name, "must hold finite numbers");
      return {};
    }
    out.push_back(v);
    written.push_back(v);
  }
  record(k, written);
  return out;
}

std::vector<std::string> TomlReader::strings(const KeySpec& k) const {
  const toml::node* n = lookup(k);
  std::vector<std::string> out;
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (!a || (!a->empty() && !a->is_homogeneous<std::string>())) {
    fail(k.name, "expected an array of strings");
    return out;
  }
  for (const auto& e : *a)
    out.push_back(e.value<std::string>().value());
  record(k, *n);
  return out;
}

std::vector<std::vector<double>> TomlReader::points(const KeySpec& k, int size) const {
  const toml::node* n = lookup(k);
  if (!n) return {};
  const toml::array* a = n->as_array();
  const std::string expected =
      "expected an array of points, each of " + std::to_string(size) + " numbers";
  if (!a) {
    fail(k.name, expected);
    return {};
  }
  std::vector<std::vector<double>> out;
  toml::array written;
  for (const auto& e : *a) {
    const toml::array* p = e.as_array();
    if (!p || static_cast<int>(p->size()) != size) {
      fail(k.name, expected);
      return {};
    }
    std::vector<double> point;
    toml::array written_point;
    for (const auto& c : *p) {
      if (!c.is_number()) {
        fail(k.name, expected);
        return {};
      }
      const double v = c.value<double>().value();
      if (!std::isfinite(v)) {
        fail(k.name, "must hold finite numbers");
        return {};
      }
      point.push_back(v);
      written_point.push_back(v);
    }
    out.push_back(point);
    written.push_back(written_point);
  }
  record(k, written);
  return out;
}

std::pair<std::vector<double>, std::vector<double>> TomlReader::box(const KeySpec& k,
                                                                    int size) const {
  static constexpr KeySpec lower{.table = "box", .name = "lower", .kind = KeyKind::vector};
  static constexpr KeySpec upper{.table = "box", .name = "upper", .kind = KeyKind::vector};
  static constexpr KeySpec corners[] = {lower, upper};
  if (!has(k) && !k.required()) return {};
  const TomlReader t = table(k);
  if (!has(k) || !table_.get(k.name)->is_table()) return {};
  const std::size_t before = errors_.size();
  auto b = std::make_pair(t.vector(lower, size), t.vector(upper, size));
  t.reject_unknown_keys({corners});
  if (errors_.size() != before) return {};
  for (int d = 0; d < size; ++d)
    if (!(b.second[d] > b.first[d])) {
      t.fail("upper", "must exceed lower in every component");
      return {};
    }
  return b;
}

TomlReader TomlReader::table(const KeySpec& k) const {
  const toml::node* n = table_.get(k.name);
  if (!n) {
    if (k.required()) fail_here("missing required key '" + dotted(k.name) + "'");
    if (k.optional() || k.required())
      return TomlReader(empty_table(), dotted(k.name), file_, errors_);
    resolved_->insert_or_assign(k.name, toml::table{});
    return TomlReader(empty_table(), dotted(k.name), file_, errors_,
                      *resolved_->get_as<toml::table>(k.name));
  }
  const toml::table* t = n->as_table();
  if (!t) {
    fail(k.name, "expected a table");
    return TomlReader(empty_table(), dotted(k.name), file_, errors_);
  }
  resolved_->insert_or_assign(k.name, toml::table{});
  return TomlReader(*t, dotted(k.name), file_, errors_, *resolved_->get_as<toml::table>(k.name));
}

std::vector<TomlReader> TomlReader::tables(const KeySpec& k) const {
  std::vector<TomlReader> out;
  const toml::node* n = table_.get(k.name);
  const std::string needed = "the scene needs at least one [[" + dotted(k.name) + "]]";
  if (!n) {
    if (k.required()) fail_here(needed);
    return out;
  }
  const toml::array* a = n->as_array();
  const std::string expected = "expected an array of tables ([[" + dotted(k.name) + "]])";
  if (!a) {
    fail(k.name, expected);
    return out;
  }
  if (a->empty() && k.required()) fail(k.name, needed);
  resolved_->insert_or_assign(k.name, toml::array{});
  toml::array& written = *resolved_->get_as<toml::array>(k.name);
  for (std::size_t e = 0; e < a->size(); ++e) {
    const toml::table* t = (*a)[e].as_table();
    if (!t) {
      fail(k.name, expected);
      return {};
    }
    written.push_back(toml::table{});
    out.emplace_back(*t, dotted(k.name) + "[" + std::to_string(e) + "]", file_, errors_,
                     *written.back().as_table());
  }
  return out;
}

std::vector<std::string> TomlReader::keys() const {
  std::vector<std::string> out;
  for (const auto& [key, value] : table_)
    out.emplace_back(key.str());
  return out;
}

void TomlReader::reject_unknown_keys(std::initializer_list<KeySpecs> declared) const {
  for (const auto& [key, value] : table_) {
    bool known = false;
    std::string names;
    for (const KeySpecs group : declared)
      for (const KeySpec& k : group) {
        known = known || k.name == key.str();
        names += (names.empty() ? "" : ", ") + std::string(k.name);
      }
    if (known) continue;
    errors_.add(where(&value) + ": unknown key '" + dotted(key.str()) + "'" +
                (names.empty() ? "" : "; known here: " + names));
  }
}

}  // namespace iksph
