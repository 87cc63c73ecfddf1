// libFuzzer target: any text given to the scene parser either parses into a
// scene that passes validate() or is refused with hopperflow::Error.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/error.h"
#include "scene/scene_check.h"
#include "scene/scene_parser.h"

// Undefined behaviour stops the run with a report, as the address errors do.
extern "C" const char* __ubsan_default_options() { return "halt_on_error=1:print_stacktrace=1"; }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const hopperflow::SceneDesc s = hopperflow::scene::parse_scene_text(text, "fuzz.toml");
    hopperflow::scene::validate(s);           // what the parser accepted is valid
    hopperflow::scene::memory_estimate(s);    // and can be costed
  } catch (const hopperflow::Error&) {
  }
  return 0;
}
