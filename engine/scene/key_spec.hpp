// One scene key as its owner declares it: the table it lives in, its type, its default, its
// unit, its allowed range and one line of help. The scene reader checks every key against its
// declaration, the resolved scene is written from what the reader filled in, and the key
// reference in cases/README.md is generated from the same declarations (`iksph keys`), so the
// four cannot drift apart.
#pragma once

#include <charconv>
#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <string_view>

namespace iksph {

enum class KeyKind {
  number,   // a finite float (an integer is accepted)
  integer,  // a whole number
  boolean,
  string,
  choice,   // a string from `choices`
  vector,   // `dimension` finite numbers (a vector's default "0" means all zero)
  strings,  // an array of strings
  points,   // an array of points, each of `dimension` finite numbers
  box,      // { lower = [..], upper = [..] }, upper above lower in every component
  table,    // an inline table whose keys are declared under "<table>.<name>"
  tables,   // an array of tables ([[name]]), keys declared under "<name>"
};

// A range end; NaN: unbounded on that side.
struct Bound {
  double value = std::numeric_limits<double>::quiet_NaN();
  bool inclusive = false;
  constexpr bool set() const { return value == value; }
  constexpr bool admits_from_below(double v) const {  // v above a lower bound
    return !set() || (inclusive ? v >= value : v > value);
  }
  constexpr bool admits_from_above(double v) const {  // v below an upper bound
    return !set() || (inclusive ? v <= value : v < value);
  }
};
constexpr Bound above(double v) {
  return {v, false};
}
constexpr Bound at_least(double v) {
  return {v, true};
}
constexpr Bound below(double v) {
  return {v, false};
}
constexpr Bound at_most(double v) {
  return {v, true};
}

// What the reader does when a key is absent.
inline constexpr std::string_view kRequired = "";      // an error
inline constexpr std::string_view kOptional = "\x01";  // nothing: absent has a meaning of its own

struct KeySpec {
  std::string_view table;  // dotted: "scene", "physics.viscosity", "materials", "bodies.stress"
  std::string_view name;
  KeyKind kind;
  // The default as a TOML value ("1.3", "\"linear\"", "true", "[]"), kRequired or kOptional.
  std::string_view fallback = kRequired;
  std::string_view unit = "-";
  std::string_view help = "";
  Bound lower = {}, upper = {};
  std::string_view choices = "";       // comma-separated, for KeyKind::choice
  std::string_view range_note = "";    // said after the range in errors and the reference
  std::string_view default_note = "";  // the reference's default column for kOptional keys

  constexpr bool required() const { return fallback == kRequired; }
  constexpr bool optional() const { return fallback == kOptional; }
  constexpr bool admits(double v) const {
    return lower.admits_from_below(v) && upper.admits_from_above(v);
  }
  constexpr bool bounded() const { return lower.set() || upper.set(); }
};

// "in (-1, 0.5)", "> 0", ">= 1": the allowed range as messages and the reference say it.
inline std::string number_text(double v) {
  if (std::isinf(v)) return v < 0 ? "-inf" : "inf";
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, v).ptr;  // shortest exact text
  return std::string(text, end);
}

inline std::string range_text(const KeySpec& k) {
  std::string text;
  if (k.lower.set() && k.upper.set()) {
    text = "in " + std::string(k.lower.inclusive ? "[" : "(") + number_text(k.lower.value) + ", " +
           number_text(k.upper.value) + (k.upper.inclusive ? "]" : ")");
  } else if (k.lower.set()) {
    text = std::string(k.lower.inclusive ? ">= " : "> ") + number_text(k.lower.value);
  } else if (k.upper.set()) {
    text = std::string(k.upper.inclusive ? "<= " : "< ") + number_text(k.upper.value);
  }
  if (!k.range_note.empty()) {
    if (!text.empty()) text += ' ';
    text += k.range_note;
  }
  return text;
}

// A group of declarations, as a module or the scene's core hands them to the key table.
using KeySpecs = std::span<const KeySpec>;

}  // namespace iksph
