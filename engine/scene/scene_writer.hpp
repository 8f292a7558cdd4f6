// Prints the resolved scene (the reader's record of every value, given or defaulted) as TOML.
#pragma once

#include <toml++/toml.h>

#include <string>

namespace iksph {

std::string print_resolved_scene(const toml::table& resolved);

}  // namespace iksph
