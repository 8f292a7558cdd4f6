#include "apps/iksph/keys.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "engine/core/error.hpp"
#include "engine/io/atomic_file.hpp"
#include "engine/scene/key_reference.hpp"

namespace iksph::app {

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names)
    out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

int keys(const std::vector<std::string>& args) {
  if (args.empty()) {
    for (const auto& [section, table] : key_reference_sections())
      std::printf("## %s\n\n%s\n", section.c_str(), table.c_str());
    return 0;
  }
  if (args.size() != 2 || (args[0] != "--check" && args[0] != "--write"))
    throw InputError("keys: expected no argument, --check FILE or --write FILE");
  const std::string& path = args[1];
  std::vector<std::string> stale, missing;
  const std::string updated = with_key_reference(read_text(path), stale, missing);
  if (!missing.empty())
    throw InputError(path + ": no markers for the key sections " + joined(missing) +
                     " (<!-- keys: SECTION --> ... <!-- end keys -->)");
  if (args[0] == "--write") {
    if (!stale.empty()) {
      AtomicFile out(path);
      out.stream() << updated;
      out.commit();
    }
    std::printf("%s: %s\n", path.c_str(),
                stale.empty() ? "up to date" : ("updated " + joined(stale)).c_str());
    return 0;
  }
  if (stale.empty()) {
    std::printf("%s: the key reference matches the declarations\n", path.c_str());
    return 0;
  }
  std::fprintf(stderr,
               "iksph: %s: the key reference differs from the declarations in %s; run "
               "`iksph keys --write %s`\n",
               path.c_str(), joined(stale).c_str(), path.c_str());
  return 1;
}

}  // namespace iksph::app
