// The resolved scene as TOML: the values the scene reader read, given or defaulted, printed in
// the order a reader of a scene expects. It parses back to the same scene.
#include <toml++/toml.h>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string_view>

#include "engine/core/error.hpp"
#include "engine/scene/key_table.hpp"
#include "engine/scene/scene_writer.hpp"

namespace iksph {

namespace {

// Our own TOML printer for the resolved scene: toml++ 3.3's formatter casts log10 of a
// number below 0.1 to size_t when it sizes an inline array (undefined behaviour the fuzzer
// found). Top-level tables get headers; everything below them is written inline.
void print_string(std::ostream& out, const std::string& s) {
  out << '"';
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      out << '\\' << c;
    } else if (c < 0x20 || c == 0x7f) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\u%04x", c);
      out << escaped;
    } else {
      out << c;
    }
  }
  out << '"';
}

void print_number(std::ostream& out, double v) {
  if (std::isnan(v)) {
    out << "nan";
    return;
  }
  if (std::isinf(v)) {
    out << (v < 0 ? "-inf" : "inf");
    return;
  }
  // The shortest text that reads back to the same double.
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, v).ptr;
  const std::string_view written(text, end - text);
  out << written;
  // A TOML float needs a fraction or an exponent, or it would read back as an integer.
  if (written.find_first_of(".e") == std::string_view::npos) out << ".0";
}

void print_inline(std::ostream& out, const toml::node& n) {
  if (const auto* t = n.as_table()) {
    out << '{';
    const char* sep = " ";
    for (const auto& [key, value] : *t) {
      out << sep << key.str() << " = ";
      print_inline(out, value);
      sep = ", ";
    }
    out << (t->empty() ? "}" : " }");
  } else if (const auto* a = n.as_array()) {
    out << '[';
    for (std::size_t k = 0; k < a->size(); ++k) {
      if (k) out << ", ";
      print_inline(out, *a->get(k));
    }
    out << ']';
  } else if (const auto* str = n.as_string()) {
    print_string(out, str->get());
  } else if (const auto* f = n.as_floating_point()) {
    print_number(out, f->get());
  } else if (const auto* i = n.as_integer()) {
    out << i->get();
  } else if (const auto* b = n.as_boolean()) {
    out << (b->get() ? "true" : "false");
  }
}

bool is_table_array(const toml::node& n) {
  const auto* a = n.as_array();
  return a && !a->empty() && a->is_array_of_tables();
}

void print_entries(std::ostream& out, const toml::table& t) {
  for (const auto& [key, value] : t) {
    out << key.str() << " = ";
    print_inline(out, value);
    out << '\n';
  }
}

// Top-level tables in the order of their declarations (the skeleton's, then the modules'),
// the stages last, as a reader of a scene expects; not toml++'s alphabetical one.
void print_document(std::ostream& out, const toml::table& doc) {
  std::vector<std::string_view> order;
  for (const KeySpec& k : keys_of(""))
    if (k.name != "stages") order.push_back(k.name);
  order.push_back("stages");
  for (std::string_view key : order) {
    const toml::node* value = doc.get(key);
    if (!value) continue;
    if (const auto* t = value->as_table()) {
      out << "\n[" << key << "]\n";
      print_entries(out, *t);
    } else if (is_table_array(*value)) {
      for (const auto& element : *value->as_array()) {
        out << "\n[[" << key << "]]\n";
        print_entries(out, *element.as_table());
      }
    } else if (!value->as_array()) {
      throw InternalError("resolved scene: top-level key " + std::string(key) + " is not a table");
    }
  }
  for (const auto& [key, value] : doc)
    if (std::find(order.begin(), order.end(), key.str()) == order.end())
      throw InternalError("resolved scene: no place for top-level key " + std::string(key.str()));
}

}  // namespace

std::string print_resolved_scene(const toml::table& resolved) {
  std::ostringstream out;
  out << "# Resolved scene: every default filled in, overrides applied.\n";
  print_document(out, resolved);
  return out.str();
}

}  // namespace iksph
