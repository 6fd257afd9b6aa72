// The instructor page in a real browser: `gazeflow live --http` serves it, headless Chromium
// (Debian's chromium, driven by puppeteer-core from npm) signs in to the broker over
// MQTT-over-WebSockets, and every rig's card shows a live pose that keeps updating.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/host/live/live_fixture.h"

namespace gazeflow {
namespace {

using nlohmann::json;
using testing::MosquittoBroker;

using LivePage = LiveFixture;

TEST_F(LivePage, ShowsEachRigsLivePoseAndZoneInChromium) {
  ASSERT_EQ(::access("/usr/bin/chromium", X_OK), 0) << "scripts/setup installs chromium";
  std::unique_ptr<MosquittoBroker> b(lab_broker(true));
  const MosquittoBroker& broker = *b;
  const fs::path out = root_ / "live_page";
  // The simulated session: its gaze zones show from about frame 40 on.
  const pid_t pid = spawn("live '" + std::string(kSimRig) + "&name=a' '" + sim_session_ + "?name=b' -o " + out.string() +
                              " --duration 60 --http 0 --mqtt mqtt://127.0.0.1:" +
                              std::to_string(broker.port()) + " --mqtt-credentials " + broker.dir() +
                              "/mqtt-{rig} --broker-ws ws://127.0.0.1:" + std::to_string(broker.ws_port()),
                          "page");
  std::string url;
  ASSERT_TRUE(wait_until([&] {
    const std::string err = slurp(root_ / "page.err");
    const size_t at = err.find("instructor page: ");
    if (at == std::string::npos) return false;
    url = err.substr(at + 17, err.find(' ', at + 17) - at - 17);
    return true;
  }, pid)) << slurp(root_ / "page.err");
  EXPECT_EQ(url.rfind("http://127.0.0.1:", 0), 0u) << url;

  const fs::path shot = fs::path(GAZEFLOW_BINARY).parent_path() / "live_page.png";
  const fs::path seen = root_ / "page.json";
  const std::string cmd = "NODE_PATH='" + std::string(GAZEFLOW_WEB_NODE_MODULES) + "' node '" +
                          GAZEFLOW_SOURCE_DIR + "/tests/host/live/web/drive_page.js' '" + url +
                          "' instructor pi a,b '" + shot.string() + "' >" + seen.string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  ::kill(pid, SIGINT);  // the normal way to stop a live run
  EXPECT_EQ(wait_exit(pid), 0) << slurp(root_ / "page.err");
  ASSERT_EQ(rc, 0) << slurp(seen);
  const json j = json::parse(slurp(seen));
  ASSERT_FALSE(j.contains("error")) << j.dump(2);
  EXPECT_TRUE(j["console_errors"].empty()) << j["console_errors"].dump();
  EXPECT_EQ(j["connection"], "connected to ws://127.0.0.1:" + std::to_string(broker.ws_port()));
  for (const char* rig : {"a", "b"}) {
    SCOPED_TRACE(rig);
    const json& first = j["first"][rig];
    const json& later = j["later"][rig];
    EXPECT_GE(j["yaw_seen"][rig].size(), 2u) << "the yaw shown did not change: " << j.dump();
    EXPECT_GE(later["frame"].get<int>(), first["frame"].get<int>() + 30);
    EXPECT_EQ(later["state"], "running");
    EXPECT_NE(later["zone"], "–");  // a gaze zone name
  }
  EXPECT_GT(fs::file_size(shot), 10000u);
  std::fprintf(stderr, "page: %s\n", j.dump().c_str());
}

}  // namespace
}  // namespace gazeflow
