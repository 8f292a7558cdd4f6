// `iksph keys`: the scene key reference, generated from the declarations of every key.
#pragma once

#include <string>
#include <vector>

namespace iksph::app {

// No argument: prints the reference. --check FILE: exit 1 naming the sections of FILE that
// differ from the declarations or lack their markers. --write FILE: brings them up to date.
int keys(const std::vector<std::string>& args);

}  // namespace iksph::app
