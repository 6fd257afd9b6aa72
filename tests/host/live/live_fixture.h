// The fixture of the gazeflow live tests: the CLI fixture's short session, a simulated session
// with gaze zones and two blinks rendered once per binary into the sim:// cache, a lab broker
// with the documented ACL, and helpers to read what the rigs published and wrote.
#pragma once
#include <nlohmann/json.hpp>

#include "host/io/poses_csv.h"
#include "host/live/rig_spec.h"
#include "host/live/sim_rig_cache.h"
#include "tests/host/live/mosquitto_broker.h"
#include "tests/host/live/mqtt_subscriber.h"
#include "tests/host/run/cli_fixture.h"

namespace gazeflow {
namespace {

// A session with two blinks (frames 86 and 89 in an offline run): rendered once per binary.
constexpr const char* kSimRig = "sim://driving?seconds=4.5&seed=10";

class LiveFixture : public CliFixture {
 protected:
  static void SetUpTestSuite() {
    CliFixture::SetUpTestSuite();
    // sim:// rigs render into this cache; the binary finds them there already rendered.
    const std::string cache = fs::path(session_).parent_path().string() + "/live_sim";
    ::setenv("GAZEFLOW_SIM_CACHE", cache.c_str(), 1);
    RigSpec spec;
    ASSERT_TRUE(parse_rig_spec(kSimRig, 1, &spec).ok());
    const Status s = prepare_sim_rig(&spec, cache);
    ASSERT_TRUE(s.ok()) << s.message();
    sim_session_ = spec.session_dir;
  }

  // Users a, b (rigs) and instructor; credentials files DIR/mqtt-a and DIR/mqtt-b.
  static testing::MosquittoBroker* lab_broker(bool websockets = false) {
    auto* b = new testing::MosquittoBroker({{"a", "pa"}, {"b", "pb"}, {"instructor", "pi"}},
                                           std::string(GAZEFLOW_SOURCE_DIR) + "/docs/examples/mosquitto.acl",
                                           websockets);
    EXPECT_TRUE(b->start().ok());
    std::ofstream(b->dir() + "/mqtt-a") << "a:pa\n";
    std::ofstream(b->dir() + "/mqtt-b") << "b:pb\n";
    return b;
  }
  static std::string mqtt_args(const testing::MosquittoBroker& b) {
    return " --mqtt mqtt://127.0.0.1:" + std::to_string(b.port()) + " --mqtt-credentials " +
           b.dir() + "/mqtt-{rig}";
  }

  static std::vector<nlohmann::json> payloads(const std::vector<testing::Received>& got, const std::string& topic) {
    std::vector<nlohmann::json> out;
    for (const auto& m : got)
      if (m.topic == topic) out.push_back(nlohmann::json::parse(m.payload));
    return out;
  }
  static std::vector<std::string> csv_rows(const fs::path& p) {
    std::istringstream in(slurp(p));
    std::vector<std::string> rows;
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) rows.push_back(line);
    return rows;
  }
  static nlohmann::json live_json(const fs::path& dir) {
    return nlohmann::json::parse(slurp(dir / "live.json"));
  }

  // Pose messages of a rig: each poses.csv row once, in order (QoS 0 on loopback: none lost
  // while the broker is up), with the row's values.
  static void expect_rows_published(const std::vector<testing::Received>& got, const std::string& rig,
                                    const fs::path& out) {
    std::vector<PoseRow> rows;
    ASSERT_TRUE(read_poses_csv((out / "poses.csv").string(), &rows).ok());
    const auto poses = payloads(got, "gazeflow/" + rig + "/pose");
    ASSERT_EQ(poses.size(), rows.size()) << rig;
    for (size_t i = 0; i < rows.size(); ++i) {
      EXPECT_EQ(poses[i]["frame"], rows[i].frame) << rig << " message " << i;
      EXPECT_EQ(poses[i]["success"], rows[i].success ? 1 : 0);
      if (rows[i].success) {
        EXPECT_NEAR(poses[i]["yaw_deg"].get<double>(), rows[i].yaw_deg, 1e-6);
        EXPECT_TRUE(poses[i].contains("latency_ms"));
      }
    }
  }

  static inline std::string sim_session_;
};

}  // namespace
}  // namespace gazeflow
