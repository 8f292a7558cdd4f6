// What a scene's text goes through before it is read as a scene: the ASCII rule (checked on
// the raw text, before toml++ sees it) and `--set KEY=VALUE` overrides (applied to the parsed
// document, before validation).
#pragma once

#include <toml++/toml.h>

#include <string>

namespace iksph {

// Throws InputError (file:line) for a non-ASCII character outside a comment or a one-line
// string.
void refuse_stray_non_ascii(const std::string& text, const std::string& source_name);

// Throws InputError for an assignment that is not KEY=VALUE or names an array element it
// cannot replace.
void apply_override(toml::table& doc, const std::string& assignment);

}  // namespace iksph
