// libFuzzer target for the scene parser: any bytes either parse to a scene or are refused with
// InputError. A crash, a hang, another exception or a sanitizer report is a bug. A scene that
// parses must also write a resolved scene that parses again (what `iksph run` relies on).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "engine/core/error.hpp"
#include "engine/scene/scene_parser.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  iksph::Scene scene;
  try {
    scene = iksph::parse_scene_text(text, "fuzz.toml");
  } catch (const iksph::InputError&) {
    return 0;
  }
  (void)iksph::estimated_particle_count(scene);
  try {
    (void)iksph::parse_scene_text(iksph::resolved_scene_toml(scene), "resolved.toml");
  } catch (const iksph::InputError& e) {
    // The resolved form of an accepted scene was refused: the writer and reader disagree.
    std::fprintf(stderr, "resolved scene refused: %s\n", e.what());
    std::abort();
  }
  return 0;
}
