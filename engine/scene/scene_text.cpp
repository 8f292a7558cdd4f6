#include "engine/scene/scene_text.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdio>
#include <optional>
#include <sstream>
#include <string_view>

#include "engine/core/error.hpp"

namespace iksph {

namespace {

// The code point of the UTF-8 sequence at text[k] and its length in bytes, or nothing where the
// bytes are not UTF-8 (a stray continuation byte, a truncated, overlong or surrogate sequence).
struct CodePoint {
  char32_t value;
  std::size_t length;
};
std::optional<CodePoint> decode_utf8(std::string_view text, std::size_t k) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  const unsigned char lead = byte(k);
  std::size_t length = 0;
  char32_t value = 0;
  if (lead >= 0xC2 && lead <= 0xDF)
    length = 2, value = lead & 0x1F;
  else if (lead >= 0xE0 && lead <= 0xEF)
    length = 3, value = lead & 0x0F;
  else if (lead >= 0xF0 && lead <= 0xF4)
    length = 4, value = lead & 0x07;
  else
    return std::nullopt;
  if (k + length > text.size()) return std::nullopt;
  for (std::size_t i = 1; i < length; ++i) {
    if ((byte(k + i) & 0xC0) != 0x80) return std::nullopt;
    value = (value << 6) | (byte(k + i) & 0x3F);
  }
  constexpr std::array<char32_t, 5> smallest{0, 0, 0x80, 0x800, 0x10000};
  if (value < smallest[length] || value > 0x10FFFF || (value >= 0xD800 && value <= 0xDFFF))
    return std::nullopt;
  return CodePoint{value, length};
}

std::string escaped(char32_t value) {
  std::array<char, 12> out{};
  if (value <= 0xFFFF)
    std::snprintf(out.data(), out.size(), "\\u%04X", static_cast<unsigned>(value));
  else
    std::snprintf(out.data(), out.size(), "\\U%08X", static_cast<unsigned>(value));
  return out.data();
}

bool at(std::string_view text, std::size_t k, std::string_view what) {
  return text.substr(k, what.size()) == what;
}

// Where the reader is, as far as non-ASCII text is concerned. A quote opens a string only where
// a key or value may begin (after a line break or one of = [ , { .); inside a bare value it is
// another character of the value to toml++.
enum class In { code, comment, basic, literal, multiline_basic, multiline_literal };

class AsciiTranscoder {
 public:
  AsciiTranscoder(std::string_view text, const std::string& source_name)
      : text_(text), source_name_(source_name) {}

  std::string run() {
    if (at(text_, 0, "\xEF\xBB\xBF")) k_ = 3;  // a byte-order mark, as some editors write
    while (k_ < text_.size())
      step();
    return std::move(out_);
  }

 private:
  void step() {
    const char c = text_[k_];
    if (static_cast<unsigned char>(c) >= 0x80) return non_ascii();
    if (c == '\n') {
      ++line_;
      last_token_ = '\n';
      if (in_ != In::multiline_basic && in_ != In::multiline_literal)
        in_ = In::code;  // comments and one-line strings end here (an open string is toml++'s)
      return copy(1);
    }
    switch (in_) {
      case In::code:
        return code(c);
      case In::comment:
        return copy(1);
      case In::basic:
        if (c == '\\') return escape();
        if (c == '"') in_ = In::code;
        return copy(1);
      case In::literal:
        // Written out as a basic string (below), so its backslashes and quotes are escaped.
        if (c == '\'') {
          in_ = In::code;
          out_ += '"';
        } else {
          if (c == '\\' || c == '"') out_ += '\\';
          out_ += c;
        }
        ++k_;
        return;
      case In::multiline_basic:
        if (c == '\\') return escape();
        if (at(text_, k_, "\"\"\"")) in_ = In::code;
        return copy(in_ == In::code ? 3 : 1);
      case In::multiline_literal:
        if (at(text_, k_, "'''")) in_ = In::code;
        return copy(in_ == In::code ? 3 : 1);
    }
  }

  void code(char c) {
    const bool string_may_begin =
        std::string_view("\n=[,{.").find(last_token_) != std::string_view::npos;
    if (c != ' ' && c != '\t') last_token_ = c;
    if (c == '#') {
      in_ = In::comment;
    } else if (string_may_begin && at(text_, k_, "\"\"\"")) {
      in_ = In::multiline_basic;
      return copy(3);
    } else if (string_may_begin && at(text_, k_, "'''")) {
      in_ = In::multiline_literal;
      return copy(3);
    } else if (string_may_begin && c == '"') {
      in_ = In::basic;
    } else if (string_may_begin && c == '\'') {
      in_ = In::literal;
      out_ += '"';
      ++k_;
      return;
    }
    copy(1);
  }

  // A backslash and the character it escapes, copied as they are. A non-ASCII character cannot
  // be escaped in TOML; copying it would hand toml++ non-ASCII, and spelling it as \u would
  // turn the invalid escape into a backslash.
  void escape() {
    if (k_ + 1 == text_.size() || text_[k_ + 1] == '\n') return copy(1);
    if (static_cast<unsigned char>(text_[k_ + 1]) >= 0x80)
      refuse("a backslash before a non-ASCII character (not a TOML escape)");
    copy(2);
  }

  void non_ascii() {
    const auto cp = decode_utf8(text_, k_);
    if (!cp) refuse("bytes that are not UTF-8 text");
    if (in_ == In::basic || in_ == In::literal)
      out_ += escaped(cp->value);  // the same string, spelt in ASCII
    else if (in_ == In::comment)
      out_ += '?';  // a comment's words do not matter to the reader
    else
      refuse("a non-ASCII character outside a comment or a one-line string");
    k_ += cp->length;
  }

  void copy(std::size_t count) {
    count = std::min(count, text_.size() - k_);
    out_.append(text_.substr(k_, count));
    k_ += count;
  }

  [[noreturn]] void refuse(const std::string& what) const {
    throw InputError(source_name_ + ":" + std::to_string(line_) + ": " + what);
  }

  std::string_view text_;
  const std::string& source_name_;
  std::string out_;
  std::size_t k_ = 0;
  int line_ = 1;
  char last_token_ = '\n';  // the last character of code that is not a blank
  In in_ = In::code;
};

}  // namespace

// toml++ 3.3 (Debian 12) reaches __builtin_unreachable in its whitespace test for many
// non-ASCII characters (U+00A1..U+0499 among them; found by fuzzing), and it tests for
// whitespace wherever a key or value may end and while it records a bad value for its message.
// Handing it ASCII only keeps it off that path whatever the text is, without our having to
// read TOML exactly as it does: a mistake of ours changes what toml++ refuses, never its safety.
std::string ascii_scene_text(const std::string& text, const std::string& source_name) {
  return AsciiTranscoder(text, source_name).run();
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
