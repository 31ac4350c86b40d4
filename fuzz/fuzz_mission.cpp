// libFuzzer target: the mission.json reader (io::parse_mission) on arbitrary text. A parse either
// succeeds, or throws io::InputError with a message that names the origin; anything else (another
// exception, a crash, a hang, undefined behaviour under the sanitizers) is a bug.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "vigil/io/io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const vigil::mission::MissionResult r = vigil::io::parse_mission(text, "fuzz.json");
    if (auto why = r.scenario.validate()) {
      std::fprintf(stderr, "parsed a mission whose scenario fails validate(): %s\n", why->c_str());
      std::abort();
    }
  } catch (const vigil::io::InputError& e) {
    const std::string what = e.what();
    if (what.rfind("fuzz.json", 0) != 0 || what.size() <= 11) {
      std::fprintf(stderr, "unclear message: '%s'\n", what.c_str());
      std::abort();
    }
  }
  return 0;
}
