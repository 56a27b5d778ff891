// Runs harmonic_nav_plan and the other tools as a user does, for the CLI tests: harmonic_nav_plan
// is $HARMONIC_NAV_CLI when set, else the one built beside the test (HARMONIC_NAV_CLI_PATH); the
// other tools (harmonic_nav_swarm, harmonic_nav_dynamic, ...) are looked for beside it. A tool
// that is not there fails the test (CMake builds it before the test that runs it). Standard
// output and error go to files named after the test binary's process and the current test, so
// that tests running in parallel (ctest -j) never share them.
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
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

inline std::string cliPath() {
  const char* env = std::getenv("HARMONIC_NAV_CLI");
  return env ? env : HARMONIC_NAV_CLI_PATH;
}

/// The path of tool `name` (e.g. "harmonic_nav_swarm"), beside harmonic_nav_plan.
inline std::string toolPath(const std::string& name) {
  const std::string cli = cliPath();
  const auto slash = cli.rfind('/');
  return (slash == std::string::npos ? std::string() : cli.substr(0, slash + 1)) + name;
}

/// Runs `program` with `args` (a shell command line's arguments).
inline CliRun runProgram(const std::string& program, const std::string& args) {
  CliRun r;
  if (::access(program.c_str(), X_OK) != 0) {
    ADD_FAILURE() << program
                  << " is not there or not executable: build it (cmake --build build/core)";
    return r;
  }
  const ::testing::TestInfo* t = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string base = ::testing::TempDir() + "hn_cli_" + std::to_string(::getpid()) + "_" +
                           t->test_suite_name() + "_" + t->name();
  const int status =
      std::system((program + " " + args + " >" + base + ".out 2>" + base + ".err").c_str());
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(base + ".out");
  r.err = slurp(base + ".err");
  return r;
}

inline CliRun runCli(const std::string& args) { return runProgram(cliPath(), args); }
inline CliRun runTool(const std::string& name, const std::string& args) {
  return runProgram(toolPath(name), args);
}

}  // namespace harmonic_nav_test
