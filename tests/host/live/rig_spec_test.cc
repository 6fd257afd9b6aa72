// gazeflow live's rig arguments: sim:// URIs with their parameters, session directories, rig
// files with relative paths, and the errors that name what is wrong.
#include "host/live/rig_spec.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace gazeflow {
namespace {
namespace fs = std::filesystem;

TEST(RigSpec, SimUriTakesItsParameters) {
  RigSpec r;
  ASSERT_TRUE(parse_rig_spec("sim://driving?seed=7&seconds=3&name=cab-2&stall_at=1&stall_for=2.5", 3, &r).ok());
  EXPECT_EQ(r.kind, RigSpec::Kind::kSim);
  EXPECT_EQ(r.scenario, "driving");
  EXPECT_EQ(r.seed, 7);
  EXPECT_EQ(r.seconds, 3);
  EXPECT_EQ(r.name, "cab-2");
  EXPECT_EQ(r.stall_at_s, 1);
  EXPECT_EQ(r.stall_for_s, 2.5);
  EXPECT_FALSE(r.wait_when_late);
  ASSERT_TRUE(parse_rig_spec("sim://night?late=wait", 3, &r).ok());
  EXPECT_EQ(r.name, "rig3");
  EXPECT_EQ(r.repeat, 0);
  EXPECT_TRUE(r.wait_when_late);
}

TEST(RigSpec, ErrorsNameTheArgumentAndTheProblem) {
  RigSpec r;
  for (const auto& [arg, what] : std::vector<std::pair<std::string, std::string>>{
           {"sim://nowhere", "unknown scenario 'nowhere'"},
           {"sim://driving?colour=red", "unknown parameter 'colour'"},
           {"sim://driving?seed=-1", "seed must be"},
           {"sim://driving?late=never", "late must be skip or wait"},
           {"sim://driving?stall_at=1", "stall_at and stall_for go together"},
           {"sim://driving?name=a/b", "name 'a/b'"},
           {"/no/such/rig", "neither sim://SCENARIO"}}) {
    const Status s = parse_rig_spec(arg, 1, &r);
    ASSERT_FALSE(s.ok()) << arg;
    EXPECT_NE(s.message().find(arg), std::string::npos) << s.message();
    EXPECT_NE(s.message().find(what), std::string::npos) << s.message();
  }
  RigSpec a;
  a.name = "a";
  const Status dup = check_rig_names({a, a});
  EXPECT_NE(dup.message().find("two rigs are named 'a'"), std::string::npos);
}

TEST(RigSpec, RigFileNamesCamerasAndResolvesPathsBesideIt) {
  const fs::path dir = fs::temp_directory_path() / ("gazeflow_rigspec_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "rig.yml") << "%YAML:1.0\n";
  std::ofstream(dir / "left.avi") << "x";
  std::ofstream(dir / "cab1.yml") << "%YAML:1.0\nright: 0\nleft: left.avi\ncalibration: rig.yml\n"
                                     "pair_tolerance_ms: 5\n";
  RigSpec r;
  const Status s = parse_rig_spec((dir / "cab1.yml").string(), 1, &r);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(r.kind, RigSpec::Kind::kCameras);
  EXPECT_EQ(r.name, "cab1");
  EXPECT_EQ(r.right, "0");  // a device number stays one
  EXPECT_EQ(r.left, (dir / "left.avi").string());
  EXPECT_EQ(r.calibration, (dir / "rig.yml").string());
  EXPECT_EQ(r.pair_tolerance_ms, 5);
  std::ofstream(dir / "bad.yml") << "%YAML:1.0\nright: 0\ncalibration: rig.yml\n";
  const Status missing = parse_rig_spec((dir / "bad.yml").string(), 1, &r);
  EXPECT_NE(missing.message().find("bad.yml: 'left' is missing"), std::string::npos) << missing.message();
  fs::remove_all(dir);
}

}  // namespace
}  // namespace gazeflow
