// A seeded mutation fuzzer of the two readers of outside input, io::parse_scenario and
// io::parse_mission, over the corpus in fuzz/corpus/ (the libFuzzer targets in fuzz/ use the same
// corpus for the long runs). Each input is a corpus file mutated by byte flips, insertions of
// bytes and YAML/JSON tokens, deletions, truncations, duplications and splices with another
// file, all drawn from vigil's Rng with a fixed seed. Every parse must either succeed (and the
// result pass validate()) or throw io::InputError whose message starts with the origin and says
// something; any other exception fails the test (a crash or sanitizer report fails it too).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "vigil/core/random.hpp"
#include "vigil/io/io.hpp"

namespace io = vigil::io;
namespace fs = std::filesystem;

namespace {

#ifdef VIGIL_POISON_WORKSPACES  // the sanitizer build: fewer inputs, same seeds
constexpr int kScenarioInputs = 1500, kMissionInputs = 300;
#else
constexpr int kScenarioInputs = 6000, kMissionInputs = 1500;
#endif

std::vector<std::string> corpus(const char* kind) {
  std::vector<fs::path> paths;
  for (const auto& e : fs::directory_iterator(fs::path(VIGIL_SOURCE_DIR) / "fuzz/corpus" / kind))
    if (e.is_regular_file()) paths.push_back(e.path());
  std::sort(paths.begin(), paths.end());  // directory order is not deterministic
  std::vector<std::string> files;
  for (const auto& p : paths) files.push_back(io::read_file(p));
  return files;
}

/// Tokens that make mutations reach deeper than random bytes do.
const std::vector<std::string>& tokens() {
  static const std::vector<std::string> kTokens = {"[",
                                                   "]",
                                                   "{",
                                                   "}",
                                                   ": ",
                                                   ", ",
                                                   "\n",
                                                   "\n  ",
                                                   "- ",
                                                   "\"",
                                                   "'",
                                                   "#",
                                                   "&a ",
                                                   "*a",
                                                   "!!",
                                                   "!",
                                                   "null",
                                                   "~",
                                                   "true",
                                                   "false",
                                                   ".inf",
                                                   "-.inf",
                                                   ".nan",
                                                   "1e999",
                                                   "-1",
                                                   "0",
                                                   "1e-320",
                                                   "-0",
                                                   "2.5",
                                                   "1e308",
                                                   "nan",
                                                   "inf",
                                                   "\"inf\"",
                                                   "18446744073709551616",
                                                   "-9223372036854775809",
                                                   "2147483648",
                                                   "<<: ",
                                                   "? ",
                                                   "|",
                                                   ">",
                                                   "%YAML 1.2\n",
                                                   "---\n",
                                                   "...\n",
                                                   "\t",
                                                   "\\u0000",
                                                   "\xff",
                                                   "\xc3\x28",
                                                   "[[[[[[[[[[",
                                                   "{\"a\":{\"a\":{\"a\":"};
  return kTokens;
}

std::string mutate(std::string s, const std::vector<std::string>& files, vigil::Rng& rng) {
  const auto pick = [&](std::size_t n) {
    return n == 0 ? std::size_t{0} : static_cast<std::size_t>(rng.next() % n);
  };
  const int count = 1 + static_cast<int>(pick(4));
  for (int m = 0; m < count; ++m) {
    const std::size_t at = pick(s.size() + 1);
    switch (pick(8)) {
      case 0:  // flip a bit
        if (!s.empty()) s[pick(s.size())] ^= static_cast<char>(1u << pick(8));
        break;
      case 1:  // insert a random byte
        s.insert(at, 1, static_cast<char>(pick(256)));
        break;
      case 2:  // insert a token
      case 3:
        s.insert(at, tokens()[pick(tokens().size())]);
        break;
      case 4:  // delete a range
        s.erase(at, pick(std::min<std::size_t>(32, s.size() - std::min(at, s.size()) + 1)));
        break;
      case 5:  // truncate
        s.resize(at);
        break;
      case 6: {  // duplicate a chunk
        const std::size_t from = pick(s.size() + 1);
        const std::string chunk = s.substr(from, pick(64));
        s.insert(at, chunk);
        break;
      }
      default: {  // splice: the head of this file, the tail of another
        const std::string& other = files[pick(files.size())];
        s = s.substr(0, at) + other.substr(pick(other.size() + 1));
        break;
      }
    }
  }
  return s;
}

std::string shown(const std::string& s) {
  std::string out;
  for (const char c : s.substr(0, 400)) {
    if (c == '\n')
      out += "\\n";
    else if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126)
      out += "\\x" + std::to_string(static_cast<unsigned char>(c));
    else
      out += c;
  }
  return out;
}

}  // namespace

TEST(IoFuzz, ScenarioReaderAcceptsOrRejectsClearly) {
  const auto files = corpus("scenario");
  ASSERT_GE(files.size(), 5u);
  vigil::Rng rng(20261213, 1);
  int accepted = 0, rejected = 0;
  for (int k = 0; k < kScenarioInputs; ++k) {
    const std::string input = mutate(files[static_cast<std::size_t>(k) % files.size()], files, rng);
    try {
      const auto s = io::parse_scenario(input, "fuzz.yaml");
      ASSERT_FALSE(s.validate()) << "input " << k << ": " << *s.validate();
      // The resolved scenario reads back to the same text.
      const std::string json = io::scenario_json(s);
      ASSERT_EQ(io::scenario_json(io::parse_scenario(json, "fuzz.json")), json) << "input " << k;
      ++accepted;
    } catch (const io::InputError& e) {
      const std::string what = e.what();
      ASSERT_EQ(what.rfind("fuzz.yaml", 0), 0u) << "input " << k << ": " << what;
      ASSERT_GT(what.size(), std::string("fuzz.yaml: ").size() + 5) << "input " << k;
      ++rejected;
    } catch (const std::exception& e) {
      FAIL() << "input " << k << " threw " << typeid(e).name() << ": " << e.what()
             << "\ninput: " << shown(input);
    }
  }
  // The mutations must exercise both paths.
  EXPECT_GT(accepted, kScenarioInputs / 50);
  EXPECT_GT(rejected, kScenarioInputs / 2);
}

TEST(IoFuzz, MissionReaderAcceptsOrRejectsClearly) {
  const auto files = corpus("mission");
  ASSERT_GE(files.size(), 2u);
  vigil::Rng rng(20261213, 2);
  int accepted = 0, rejected = 0;
  // The corpus files as they are first (its valid missions must read, its bad ones must not),
  // then the mutations: the accepting path is exercised even in the sanitizer build's short run,
  // where few mutated missions stay valid.
  const int n = static_cast<int>(files.size());
  for (int k = 0; k < n + kMissionInputs; ++k) {
    const std::string input =
        k < n ? files[static_cast<std::size_t>(k)]
              : mutate(files[static_cast<std::size_t>(k - n) % files.size()], files, rng);
    try {
      const auto r = io::parse_mission(input, "fuzz.json");
      ASSERT_FALSE(r.scenario.validate()) << "input " << k;
      ++accepted;
    } catch (const io::InputError& e) {
      const std::string what = e.what();
      ASSERT_EQ(what.rfind("fuzz.json", 0), 0u) << "input " << k << ": " << what;
      ASSERT_GT(what.size(), std::string("fuzz.json: ").size() + 5) << "input " << k;
      ++rejected;
    } catch (const std::exception& e) {
      FAIL() << "input " << k << " threw " << typeid(e).name() << ": " << e.what()
             << "\ninput: " << shown(input);
    }
  }
  EXPECT_GT(accepted, 0);
  EXPECT_GT(rejected, kMissionInputs / 2);
}

// Found by the mutation fuzzer: a scenario name with invalid UTF-8 was accepted, and writing the
// mission.json then threw nlohmann's type_error 316 (vigil run: "cannot write the results").
TEST(IoFuzz, RegressionInvalidUtf8InTheNameIsAnInputError) {
  const std::string text =
      "name: \"j\x88\"\nseed: 1\nduration: 100\nuav: {initial: [{position: [0, 0]}, {position: "
      "[0, 25]}]}\nmonitoring: {window: 15}\ntarget: {initial: {position: [25, 25]}}\n";
  try {
    io::parse_scenario(text, "utf8.yaml");
    FAIL() << "accepted";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("utf8.yaml:1:7: name: expected UTF-8 text"),
              std::string::npos)
        << e.what();
  }
  // Valid multi-byte text is kept.
  std::string ok = text;
  ok.replace(ok.find("j\x88"), 2, "j\xc3\xbc");
  EXPECT_EQ(io::parse_scenario(ok, "utf8.yaml").name, "j\xc3\xbc");
}

// Found by the mutation fuzzer: a number beyond a double in mission.json escaped as nlohmann's
// out_of_range 406 instead of an InputError.
TEST(IoFuzz, RegressionNumberOverflowInMissionJsonIsAnInputError) {
  try {
    io::parse_mission("[1e9991,", "overflow.json");
    FAIL() << "accepted";
  } catch (const io::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("overflow.json: not valid JSON: ", 0), 0u) << e.what();
  }
}
