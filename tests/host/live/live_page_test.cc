// The instructor page in a real browser: `gazeflow live --http` serves it, headless Chromium
// (Debian's chromium, driven by puppeteer-core from npm) signs in to the broker over
// MQTT-over-WebSockets, and every rig's card shows a live pose that keeps updating, with the
// driver state; a drowsy rig's messages, handed to the page, show its driver state in its
// colour, the lid closure and the fatigue events in the card's history.
#include <gtest/gtest.h>

#include <algorithm>

#include <nlohmann/json.hpp>

#include "tests/host/live/live_fixture.h"

namespace gazeflow {
namespace {

using nlohmann::json;
using testing::MosquittoBroker;

using LivePage = LiveFixture;

// The events a card lists, newest first.
std::vector<std::string> event_texts(const json& card) {
  std::vector<std::string> t;
  for (const json& e : card["events"]) t.push_back(e["text"]);
  return t;
}

// What drive_page.js read of the drowsy rig's card after each step of its messages.
void expect_fatigue_card(const json& steps) {
  ASSERT_TRUE(steps.is_array()) << steps.dump();
  ASSERT_EQ(steps.size(), 7u) << steps.dump(2);
  auto card = [&](size_t i, const char* label) -> const json& {
    EXPECT_EQ(steps[i]["label"], label);
    return steps[i]["card"];
  };
  const json& alert = card(0, "alert");
  EXPECT_EQ(alert["driver"], "alert");
  EXPECT_EQ(alert["driver_class"], "driver alert");
  EXPECT_EQ(alert["closure"], "5 %");
  EXPECT_EQ(alert["closure_width"], "5%");
  EXPECT_TRUE(alert["events"].empty());

  // Asleep, in red on the card; the microsleep outlives six blinks in the history of six.
  const json& asleep = card(1, "asleep");
  EXPECT_EQ(asleep["driver"], "asleep");
  EXPECT_EQ(asleep["driver_class"], "driver asleep");
  EXPECT_NE(asleep["card_class"].get<std::string>().find("driver-asleep"), std::string::npos);
  EXPECT_EQ(asleep["closure"], "92 %");
  EXPECT_EQ(asleep["closure_width"], "92%");
  ASSERT_EQ(asleep["events"].size(), 6u) << asleep.dump();
  EXPECT_EQ(asleep["events"][0]["text"], "blink at 5.3 s, 0.10 s");
  EXPECT_EQ(asleep["events"][5]["text"], "microsleep at 1.3 s, 1.17 s");
  EXPECT_EQ(asleep["events"][5]["class"], "fatigue microsleep");

  // The unresponsive onset and its escalation are one entry, still open.
  const json& onset = card(2, "unresponsive onset");
  EXPECT_EQ(onset["driver"], "unresponsive");
  EXPECT_EQ(onset["driver_class"], "driver unresponsive");
  EXPECT_EQ(onset["closure"], "–");
  EXPECT_EQ(onset["closure_width"], "0%");
  ASSERT_FALSE(onset["events"].empty());
  EXPECT_EQ(onset["events"][0]["text"], "unresponsive at 10.0 s, ongoing (6.0 s so far)");
  EXPECT_EQ(onset["events"][0]["class"], "fatigue unresponsive open");
  const auto texts = event_texts(onset);
  EXPECT_EQ(std::count_if(texts.begin(), texts.end(),
                          [](const std::string& t) { return t.rfind("unresponsive", 0) == 0; }),
            1) << onset.dump();

  // Completed, it replaces its onset; a nod with its head drop; the microsleep is still there.
  const json& done = card(3, "unresponsive completed");
  EXPECT_EQ(done["driver"], "drowsy");
  EXPECT_EQ(done["driver_class"], "driver drowsy");
  EXPECT_NE(done["card_class"].get<std::string>().find("driver-drowsy"), std::string::npos);
  EXPECT_EQ(done["card_class"].get<std::string>().find("driver-asleep"), std::string::npos);
  EXPECT_EQ(done["closure"], "30 %");
  EXPECT_EQ(event_texts(done),
            (std::vector<std::string>{"nod at 9.3 s, 1.70 s, head drop 33°",
                                      "unresponsive at 10.0 s, 10.00 s", "blink at 5.3 s, 0.10 s",
                                      "blink at 5.0 s, 0.10 s", "blink at 4.7 s, 0.10 s",
                                      "microsleep at 1.3 s, 1.17 s"}))
      << done.dump();
  EXPECT_EQ(done["events"][1]["class"], "fatigue unresponsive");

  EXPECT_EQ(card(4, "distracted")["driver_class"], "driver distracted");
  // A frame without analytics has no state: a dash, grey.
  EXPECT_EQ(card(5, "no state")["driver"], "–");
  EXPECT_EQ(card(5, "no state")["driver_class"], "driver none");
  EXPECT_EQ(card(6, "unknown")["driver"], "unknown");
  EXPECT_EQ(card(6, "unknown")["driver_class"], "driver unknown");
  EXPECT_EQ(card(6, "unknown")["closure"], "–");
}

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
  const fs::path fatigue_shot = fs::path(GAZEFLOW_BINARY).parent_path() / "live_page_fatigue.png";
  const fs::path seen = root_ / "page.json";
  const std::string cmd = "NODE_PATH='" + std::string(GAZEFLOW_WEB_NODE_MODULES) + "' node '" +
                          GAZEFLOW_SOURCE_DIR + "/tests/host/live/web/drive_page.js' '" + url +
                          "' instructor pi a,b '" + shot.string() + "' '" + fatigue_shot.string() +
                          "' >" + seen.string() + " 2>&1";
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
    // A frame with a gaze has a driver state (poses.csv `state`, a text field of the pose
    // message); the simulated driver is awake.
    const std::string driver = later["driver"];
    EXPECT_TRUE(driver == "alert" || driver == "distracted") << "driver state shown: '" << driver
        << "' (a pose message's state must be the text of poses.csv's state column): " << later.dump();
    EXPECT_EQ(later["driver_class"], "driver " + driver);
  }
  EXPECT_GT(fs::file_size(shot), 10000u);
  expect_fatigue_card(j["fatigue"]);
  EXPECT_GT(fs::file_size(fatigue_shot), 10000u);
  std::fprintf(stderr, "page: %s\n", j.dump().c_str());
}

}  // namespace
}  // namespace gazeflow
