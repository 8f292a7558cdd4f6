#include "engine/scene/scene_text.hpp"

#include <algorithm>
#include <cctype>
#include <sstream>
#include <string_view>

#include "engine/core/error.hpp"

namespace iksph {

// Scene files are ASCII outside comments and one-line strings. Beyond the rule's own
// clarity, it keeps toml++ 3.3 (Debian 12) off a path that is undefined behaviour: its
// whitespace test reaches __builtin_unreachable for characters U+00A1..U+0499 (found by
// fuzzing), and it tests for whitespace wherever a value or key may end.
void refuse_stray_non_ascii(const std::string& text, const std::string& source_name) {
  enum class In { code, comment, basic, literal } in = In::code;
  int line = 1;
  char last_token = '\n';  // the last character of code that is not a blank
  for (std::size_t k = 0; k < text.size(); ++k) {
    const char c = text[k];
    if (c == '\n') {
      ++line;
      last_token = '\n';
      in = In::code;  // comments and one-line strings end here (an open string is toml++'s)
      continue;
    }
    const bool triple_quote = text.compare(k, 3, "\"\"\"") == 0 || text.compare(k, 3, "'''") == 0;
    if (in == In::code && triple_quote) {
      k += 2;  // a multi-line string's text is held to the rule for code: ASCII only
      continue;
    }
    if (in == In::code) {
      // A quote opens a string only where a key or value may begin; inside a bare value it is
      // just another character of it to toml++.
      const bool string_may_begin =
          std::string_view("\n=[,{.").find(last_token) != std::string_view::npos;
      if (c == '#') in = In::comment;
      if (c == '"' && string_may_begin) in = In::basic;
      if (c == '\'' && string_may_begin) in = In::literal;
      if (c != ' ' && c != '\t') last_token = c;
    } else if (in == In::basic) {
      if (c == '\\' && k + 1 < text.size() && text[k + 1] != '\n')
        ++k;  // an escaped character, the quote included
      else if (c == '"')
        in = In::code;
    } else if (in == In::literal && c == '\'') {
      in = In::code;
    }
    if (in == In::code && static_cast<unsigned char>(c) >= 0x80) {
      throw InputError(source_name + ":" + std::to_string(line) +
                       ": a non-ASCII character outside a comment or a one-line string");
    }
  }
}

// Applies KEY=VALUE to the document: the key is dotted, array elements are named by index or,
// for arrays of tables, by their `name` (materials.soil.youngs_modulus). Keys and tables the
// file leaves out are created (a default made explicit); validation refuses unknown ones.
void apply_override(toml::table& doc, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set " + assignment + ": expected KEY=VALUE");
  const std::string key = assignment.substr(0, eq);
  const std::string value_text = assignment.substr(eq + 1);
  toml::table parsed;
  try {
    parsed = toml::parse("value = " + value_text);
  } catch (const toml::parse_error&) {
    // Bare words are strings: --set failure.coupling=pairwise
    parsed = toml::table{{"value", value_text}};
  }
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string part; std::getline(ss, part, '.');)
    parts.push_back(part);
  toml::node* current = &doc;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const std::string& part = parts[k];
    toml::node* next = nullptr;
    if (auto* t = current->as_table()) {
      next = t->get(part);
    } else if (auto* a = current->as_array()) {
      for (auto& e : *a)
        if (auto* et = e.as_table();
            et && et->get("name") && et->get("name")->value<std::string>() == part)
          next = &e;
      if (!next && !part.empty() && std::all_of(part.begin(), part.end(), ::isdigit) &&
          std::stoul(part) < a->size())
        next = a->get(std::stoul(part));
    }
    if (k + 1 == parts.size()) {
      if (auto* parent = current->as_table())
        parent->insert_or_assign(part, *parsed.get("value"));
      else
        throw InputError("--set " + assignment + ": cannot replace an array element");
      return;
    }
    // A table the file leaves out (its keys at their defaults) is created; if the schema
    // then finds it incomplete or unknown, the error is the override's (parse_scene_text).
    if (!next && current->is_table())
      next = current->as_table()->insert_or_assign(part, toml::table{}).first->second.as_table();
    if (!next) throw InputError("--set " + assignment + ": the scene has no key '" + key + "'");
    current = next;
  }
}

}  // namespace iksph
