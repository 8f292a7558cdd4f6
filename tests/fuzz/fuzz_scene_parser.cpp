// libFuzzer target for the scene parser: any bytes either parse to a scene or are refused with
// InputError. A crash, a hang, another exception or a sanitizer report is a bug. A scene that
// parses must also write a resolved scene that parses again (what `iksph run` relies on).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "engine/core/error.hpp"
#include "engine/scene/scene_parser.hpp"
#include "engine/scene/scene_text.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // What toml++ is handed must be ASCII, line for line, whatever the bytes were.
  try {
    const std::string ascii = iksph::ascii_scene_text(text, "fuzz.toml");
    const auto is_ascii = [](char c) { return static_cast<unsigned char>(c) < 0x80; };
    if (!std::all_of(ascii.begin(), ascii.end(), is_ascii) ||
        std::count(ascii.begin(), ascii.end(), '\n') !=
            std::count(text.begin(), text.end(), '\n')) {
      std::fprintf(stderr, "the text handed to toml++ is not ASCII line for line\n");
      std::abort();
    }
  } catch (const iksph::InputError&) {
    return 0;
  }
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
