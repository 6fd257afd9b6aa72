// zones.yml checks (docs/formats.md "zones.yml", docs/guarantees.md "Strict input"): names that fit
// a CSV column and are unique, finite centres, radii in (0, 180), a non-empty list; malformed YAML
// is one line naming the file.
#include "host/io/zones_yaml.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

namespace gazeflow {
namespace {

Status load_text(const std::string& text, std::vector<Zone>* zones) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("gazeflow_zones_test_" + std::to_string(::getpid()) + ".yml"))
                               .string();
  std::ofstream(path) << text;
  const Status s = load_zones(path, zones);
  std::filesystem::remove(path);
  return s;
}

std::string zone(const std::string& name, const std::string& center, const std::string& radius) {
  return "  - { name: " + name + ", center: " + center + ", radius_deg: " + radius + " }\n";
}

TEST(ZonesYaml, RoundTripOfTheDefaultCabin) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("gazeflow_zones_rt_" + std::to_string(::getpid()) + ".yml"))
                               .string();
  ASSERT_TRUE(save_zones(path, default_cabin_zones()).ok());
  std::vector<Zone> back;
  const Status s = load_zones(path, &back);
  std::filesystem::remove(path);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(back.size(), default_cabin_zones().size());
  EXPECT_EQ(back[0].name, "road_center");
}

TEST(ZonesYaml, BadZonesNameTheEntryAndTheProblem) {
  const std::string head = "%YAML:1.0\nzones:\n";
  const std::string ok = zone("road", "[0, 0, -3000]", "9");
  const std::pair<std::string, std::string> cases[] = {
      {head + ok + zone("\"a,b\"", "[0, 0, 1]", "5"), "zones[1]: name 'a,b' must be"},
      {head + ok + zone("road", "[0, 0, 1]", "5"), "zones[1]: name 'road' is used twice"},
      {head + zone("x", "[.nan, 0, 1]", "5"), "zones[0]: 'center' must be finite"},
      {head + zone("x", "[.inf, 0, 1]", "5"), "zones[0]: 'center' must be finite"},
      {head + zone("x", "[0, 0]", "5"), "zones[0]: 'center' must be [x, y, z]"},
      {head + zone("x", "[0, 0, 1]", ".nan"), "zones[0]: 'radius_deg' must be in (0, 180)"},
      {head + zone("x", "[0, 0, 1]", "0"), "zones[0]: 'radius_deg' must be in (0, 180)"},
      {head + zone("x", "[0, 0, 1]", "\"wide\""), "zones[0]: missing 'radius_deg'"},
      {"%YAML:1.0\nzones: []\n", "'zones' is empty"},
      {"%YAML:1.0\nother: 1\n", "missing sequence 'zones'"},
      {"%YAML:1.0\nzones: [ {name: x, center: [1, 2\n", "not a valid OpenCV YAML file"},
  };
  for (const auto& [text, expected] : cases) {
    std::vector<Zone> zones;
    const Status s = load_text(text, &zones);
    EXPECT_FALSE(s.ok()) << text;
    EXPECT_NE(s.message().find(expected), std::string::npos) << s.message() << "\n" << text;
    EXPECT_NE(s.message().find("gazeflow_zones_test_"), std::string::npos) << s.message();
    EXPECT_EQ(s.message().find('\n'), std::string::npos) << s.message();
  }
  std::vector<Zone> zones;
  const Status s = load_text(head + ok + zone("mirror_left.2", "[900, 0, -600]", "8"), &zones);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(zones.size(), 2u);
}

// A name that YAML would need quoted (a quote, a colon, a newline) is refused when written, so
// zones.yml always reads back as written.
TEST(ZonesYaml, NamesTheReaderWouldRefuseAreNotWritten) {
  const std::string path = ::testing::TempDir() + "/zones_bad_name.yml";
  std::remove(path.c_str());
  for (const char* name : {"a\"b", "x: y", "line\nbreak", ""}) {
    std::vector<Zone> zones = default_cabin_zones();
    zones[1].name = name;
    const Status s = save_zones(path, zones);
    EXPECT_FALSE(s.ok()) << name;
    EXPECT_NE(s.message().find("zones[1]"), std::string::npos) << s.message();
  }
  std::ifstream in(path);
  EXPECT_FALSE(in.good());  // nothing written
}

}  // namespace
}  // namespace gazeflow
