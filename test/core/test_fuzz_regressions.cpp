// Replays every kept fuzz input -- the seed corpora test/fuzz/corpus/<target>/ and the crash
// inputs test/fuzz/regressions/<target>/ of fuzz_map_yaml, fuzz_image, fuzz_movingai_map,
// fuzz_scenarios, fuzz_footprint and fuzz_task_command -- through the same entry points the
// libFuzzer targets drive (test/fuzz/fuzz_targets.hpp). Each input must either parse or be refused
// with InputError: no other exception, no broken invariant (and, under the sanitizer build, no
// memory error).
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "../fuzz/fuzz_targets.hpp"

namespace fs = std::filesystem;

namespace {

const std::map<std::string, std::function<bool(const std::uint8_t*, std::size_t)>>& entryPoints() {
  static const std::map<std::string, std::function<bool(const std::uint8_t*, std::size_t)>> m = {
      {"fuzz_map_yaml", hn_fuzz::mapYaml},
      {"fuzz_image", hn_fuzz::image},
      {"fuzz_movingai_map", hn_fuzz::movingAiMap},
      {"fuzz_scenarios", hn_fuzz::scenarios},
      {"fuzz_footprint", hn_fuzz::footprint},
      {"fuzz_task_command", hn_fuzz::taskCommand},
  };
  return m;
}

std::vector<std::uint8_t> readBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::vector<std::uint8_t>((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
}

struct Replay {
  std::size_t files = 0, parsed = 0;
  std::map<std::string, std::size_t> files_of, parsed_of;  ///< per target
};

Replay replayFolder(const std::string& kind) {
  Replay r;
  const fs::path root = fs::path(HARMONIC_NAV_SOURCE_DIR) / "test" / "fuzz" / kind;
  if (!fs::exists(root)) return r;
  for (const fs::directory_entry& target : fs::directory_iterator(root)) {
    if (!target.is_directory()) continue;
    const std::string name = target.path().filename().string();
    const auto it = entryPoints().find(name);
    EXPECT_NE(it, entryPoints().end())
        << "no replay entry point for the fuzz folder " << target.path();
    if (it == entryPoints().end()) continue;
    for (const fs::directory_entry& f : fs::directory_iterator(target.path())) {
      if (!f.is_regular_file()) continue;
      const std::vector<std::uint8_t> bytes = readBytes(f.path());
      ++r.files;
      ++r.files_of[name];
      bool ok = false;
      EXPECT_NO_THROW(ok = it->second(bytes.data(), bytes.size())) << f.path();
      r.parsed += ok;
      r.parsed_of[name] += ok;
    }
  }
  return r;
}

}  // namespace

TEST(FuzzRegressions, SeedCorporaParseOrRaiseInputError) {
  Replay r = replayFolder("corpus");
  // The seed corpora exist for every target and mostly hold valid files.
  EXPECT_GE(r.files, 20u);
  EXPECT_GE(r.parsed, r.files / 2) << r.parsed << " of " << r.files << " seeds parsed";
  // Every target has seeds, and at least one of them is accepted (else the fuzzer starts from
  // nothing that reaches past the parser).
  for (const auto& [name, fn] : entryPoints()) {
    EXPECT_GE(r.files_of[name], 1u) << name << " has no seed corpus";
    EXPECT_GE(r.parsed_of[name], 1u) << name << ": no seed parses";
  }
}

TEST(FuzzRegressions, KeptCrashInputsParseOrRaiseInputError) {
  const Replay r = replayFolder("regressions");
  if (r.files == 0) GTEST_SKIP() << "no kept crash inputs in test/fuzz/regressions";
  SUCCEED() << r.files << " kept inputs replayed, " << r.parsed << " parsed";
}

TEST(FuzzRegressions, EveryTargetHasASeedCorpus) {
  for (const auto& [name, entry] : entryPoints()) {
    const fs::path dir = fs::path(HARMONIC_NAV_SOURCE_DIR) / "test" / "fuzz" / "corpus" / name;
    EXPECT_TRUE(fs::is_directory(dir)) << dir;
    EXPECT_TRUE(
        fs::is_regular_file(fs::path(HARMONIC_NAV_SOURCE_DIR) / "test" / "fuzz" / (name + ".cpp")))
        << name << ".cpp";
  }
}
