// What a scene's text goes through before it is read as a scene: the ASCII rule (the raw text
// made ASCII before toml++ sees it) and `--set KEY=VALUE` overrides (applied to the parsed
// document, before validation).
#pragma once

#include <toml++/toml.h>

#include <string>

namespace iksph {

// The scene's text in ASCII, line for line: non-ASCII characters in one-line strings become
// \u escapes (a literal string is written as the same basic string), in comments '?'. Throws
// InputError (file:line) for bytes that are not UTF-8 and for a non-ASCII character anywhere
// else (a unit after a number, a bare key, a multi-line string).
std::string ascii_scene_text(const std::string& text, const std::string& source_name);

// Throws InputError for an assignment that is not KEY=VALUE or names an array element it
// cannot replace.
void apply_override(toml::table& doc, const std::string& assignment);

}  // namespace iksph
