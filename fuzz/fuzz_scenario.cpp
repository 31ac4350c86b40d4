// libFuzzer target: the scenario loader (io::parse_scenario) on arbitrary text. A parse either
// succeeds with a scenario that passes validate(), or throws io::InputError with a message that
// names the origin; anything else (another exception, a crash, a hang, undefined behaviour under
// the sanitizers) is a bug. Build: -DVIGIL_BUILD_FUZZERS=ON with clang (fuzz/README.md).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "vigil/io/io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const vigil::mission::Scenario s = vigil::io::parse_scenario(text, "fuzz.yaml");
    if (auto why = s.validate()) {
      std::fprintf(stderr, "parsed a scenario that fails validate(): %s\n", why->c_str());
      std::abort();
    }
    // The resolved scenario must read back.
    (void)vigil::io::parse_scenario(vigil::io::scenario_json(s), "fuzz.json");
  } catch (const vigil::io::InputError& e) {
    const std::string what = e.what();
    if (what.rfind("fuzz.", 0) != 0 || what.size() <= 10) {
      std::fprintf(stderr, "unclear message: '%s'\n", what.c_str());
      std::abort();
    }
  }
  return 0;
}
