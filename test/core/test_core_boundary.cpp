// The layering rule of docs/architecture.md, checked on the source tree: nothing under
// include/harmonic_nav/core/ or src/core/ includes a ROS header (ros/, tf2*, actionlib,
// dynamic_reconfigure, *_msgs/, rosconsole ...), so the core builds and links without ROS; and the
// core's public headers include no library that the compiled .cpp files are there to hide
// (yaml-cpp, libpng, libccd, FCL, OctoMap).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Hit {
  std::string file;
  int line;
  std::string text;
};

std::vector<Hit> includesMatching(const fs::path& dir, const std::regex& re) {
  std::vector<Hit> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string ext = e.path().extension().string();
    if (ext != ".hpp" && ext != ".cpp" && ext != ".h") continue;
    std::ifstream in(e.path());
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      ++n;
      if (std::regex_search(line, re)) out.push_back({e.path().string(), n, line});
    }
  }
  return out;
}

std::string list(const std::vector<Hit>& hits) {
  std::string s;
  for (const Hit& h : hits)
    s += "  " + h.file + ":" + std::to_string(h.line) + ": " + h.text + "\n";
  return s;
}

const fs::path kRoot = HARMONIC_NAV_SOURCE_DIR;

}  // namespace

TEST(CoreBoundary, NoRosHeaderInTheCore) {
  const std::regex ros(
      R"(^\s*#\s*include\s*[<"](ros/|tf2|tf/|actionlib|dynamic_reconfigure|rosconsole|roscpp|xmlrpcpp|XmlRpc|message_filters|[a-z0-9_]+_msgs/|harmonic_nav/ros/))");
  std::vector<Hit> hits = includesMatching(kRoot / "include/harmonic_nav/core", ros);
  const std::vector<Hit> more = includesMatching(kRoot / "src/core", ros);
  hits.insert(hits.end(), more.begin(), more.end());
  EXPECT_TRUE(hits.empty()) << "ROS headers in the core:\n" << list(hits);
}

TEST(CoreBoundary, PublicHeadersHideTheCompiledDependencies) {
  const std::regex hidden(R"(^\s*#\s*include\s*[<"](yaml-cpp/|png\.h|ccd/|fcl/|octomap/))");
  const std::vector<Hit> hits = includesMatching(kRoot / "include/harmonic_nav/core", hidden);
  EXPECT_TRUE(hits.empty()) << "a public header includes a library the .cpp files hide:\n"
                            << list(hits);
}

TEST(CoreBoundary, TheCheckFindsWhatItLooksFor) {
  // The patterns themselves, on lines the tree must not contain (so the tests above can fail).
  const std::regex ros(R"(^\s*#\s*include\s*[<"](ros/|[a-z0-9_]+_msgs/))");
  EXPECT_TRUE(std::regex_search("#include <ros/ros.h>", ros));
  EXPECT_TRUE(std::regex_search("  #include \"nav_msgs/OccupancyGrid.h\"", ros));
  EXPECT_FALSE(std::regex_search("#include \"harmonic_nav/core/grid.hpp\"", ros));
  // And the ROS layer, which does include ROS, is seen by the scan.
  const std::regex any_ros(R"(^\s*#\s*include\s*[<"]ros/)");
  EXPECT_FALSE(includesMatching(kRoot / "src/ros", any_ros).empty());
}
