// Runs harmonic_nav_plan as a user does, for the CLI tests: the binary is $HARMONIC_NAV_CLI when
// set, else the one built beside the test (HARMONIC_NAV_CLI_PATH). Standard output and error go
// to files named after the test binary's process and the current test, so that tests running in
// parallel (ctest -j) never share them.
#pragma once

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace harmonic_nav_test {

struct CliRun {
  int code = -1;
  std::string out, err;
  nlohmann::json json() const { return nlohmann::json::parse(out); }
};

inline std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

inline CliRun runCli(const std::string& args) {
  const char* env = std::getenv("HARMONIC_NAV_CLI");
  const std::string cli = env ? env : HARMONIC_NAV_CLI_PATH;
  const ::testing::TestInfo* t = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string base = ::testing::TempDir() + "hn_cli_" + std::to_string(::getpid()) + "_" +
                           t->test_suite_name() + "_" + t->name();
  CliRun r;
  const int status = std::system((cli + " " + args + " >" + base + ".out 2>" + base + ".err").c_str());
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(base + ".out");
  r.err = slurp(base + ".err");
  return r;
}

}  // namespace harmonic_nav_test
