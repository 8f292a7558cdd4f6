// Forced into every source of the fuzz build (-include): toml++'s internal assertions compiled
// out, as in the Debian build (g++, NDEBUG) that iksph links. toml++ 3.3 asserts on some
// invalid keys ("[/x]") that its error path then reports properly as a parse error.
#pragma once
#define TOML_HEADER_ONLY 1
#define TOML_ASSERT(expr) static_cast<void>(0)
