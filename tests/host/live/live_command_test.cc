// `gazeflow live` end to end, against a real Mosquitto broker on a loopback port: every row and
// event of each rig arrives in order and the live outputs equal an offline run's; a wrong
// password, or a login the lab ACL lets publish nothing, stops it before anything runs; a broker restart loses no event; a stalled rig is
// reported and resumes while the other carries on; a camera that never opens fails its rig
// alone; two video files are paired by timestamp.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "host/io/poses_csv.h"
#include "tests/host/live/live_fixture.h"

namespace gazeflow {
namespace {

using nlohmann::json;
using testing::MosquittoBroker;
using testing::Received;
using testing::Subscriber;

using LiveCommand = LiveFixture;

TEST_F(LiveCommand, EveryRowAndEventOfEachRigArrivesInOrderAndEqualsTheOfflineRun) {
  std::unique_ptr<MosquittoBroker> broker(lab_broker());
  Subscriber instructor(broker->port(), "", "instructor", "pi");
  ASSERT_TRUE(instructor.wait_subscribed());
  const fs::path out = root_ / "live_all";
  // A queue as long as the recordings: nothing is dropped; late=wait: a replay thread woken
  // late by a loaded machine skips no frame. So the results are the offline ones.
  const Result r = gazeflow("live '" + std::string(kSimRig) + "&name=a&repeat=1&late=wait' '" +
                            session_ + "?name=b&repeat=1&late=wait' -o " + out.string() +
                            " --queue 1000" +
                            mqtt_args(*broker));
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* rig : {"a", "b"}) {
    SCOPED_TRACE(rig);
    const json lj = live_json(out / rig);
    EXPECT_EQ(lj["state"], "ended");
    EXPECT_EQ(lj["dropped"], 0);
    EXPECT_EQ(lj["processed"], lj["captured"]);
    EXPECT_EQ(lj["stalls"], 0);
    EXPECT_EQ(lj["mqtt_denied"], 0);
  }
  // The live outputs are the offline run's, row for row and event for event.
  for (const auto& [rig, session] : {std::pair<std::string, std::string>{"a", sim_session_}, {"b", session_}}) {
    const fs::path offline = root_ / ("offline_" + rig);
    ASSERT_EQ(gazeflow("run " + session + " -o " + offline.string()).code, 0);
    EXPECT_EQ(slurp(out / rig / "poses.csv"), slurp(offline / "poses.csv")) << rig;
    EXPECT_EQ(slurp(out / rig / "events.csv"), slurp(offline / "events.csv")) << rig;
  }
  const auto events_a = csv_rows(out / "a" / "events.csv");
  ASSERT_GE(events_a.size(), 1u) << "the simulated session has blinks: the event path went untested";
  // Everything published has arrived once the command has exited (it flushes QoS 1).
  const auto got = instructor.wait_for([&](const std::vector<Received>& v) {
    int statuses = 0;
    for (const auto& m : v) statuses += m.topic.find("/status") != std::string::npos &&
                                        m.payload.find("\"ended\"") != std::string::npos;
    return statuses >= 2;
  });
  expect_rows_published(got, "a", out / "a");
  expect_rows_published(got, "b", out / "b");
  for (const char* rig : {"a", "b"}) {
    const auto events = payloads(got, std::string("gazeflow/") + rig + "/event");
    const auto rows = csv_rows(out / rig / "events.csv");
    ASSERT_EQ(events.size(), rows.size()) << rig;
    for (size_t i = 0; i < rows.size(); ++i)
      EXPECT_EQ(std::to_string(events[i]["start_frame"].get<int>()) + ",",
                rows[i].substr(0, rows[i].find(',') + 1));
  }
  // A page that opens later gets each rig's last status, retained.
  Subscriber late(broker->port(), "", "instructor", "pi");
  const auto retained = late.wait_for([](const std::vector<Received>& v) { return v.size() >= 2; });
  int ended = 0;
  for (const auto& m : retained) {
    ASSERT_TRUE(m.retain) << m.topic;
    const json s = json::parse(m.payload);
    ended += s["state"] == "ended";
    EXPECT_EQ(s["dropped"], 0);
  }
  EXPECT_EQ(ended, 2);
}

TEST_F(LiveCommand, AWrongPasswordIsRefusedBeforeAnythingRuns) {
  std::unique_ptr<MosquittoBroker> broker(lab_broker());
  std::ofstream(broker->dir() + "/mqtt-a") << "a:wrong\n";
  const fs::path out = root_ / "live_refused";
  const Result r = gazeflow("live '" + session_ + "?name=a' -o " + out.string() + " --duration 5" +
                            mqtt_args(*broker));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("Not authorized"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(broker->dir() + "/mqtt-a"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "a" / "poses.csv"));
}

// Under the lab ACL a rig publishes only under its login's name: a rig named cab1 that logs in
// as a could publish nothing. Its first status is denied, and that stops the command as a
// wrong password does, rather than a run that exits 0 with nothing published and 0 dropped.
TEST_F(LiveCommand, ARigNamedUnlikeItsLoginIsASetupError) {
  std::unique_ptr<MosquittoBroker> broker(lab_broker());
  const fs::path out = root_ / "live_denied";
  const Result r = gazeflow("live '" + session_ + "?name=cab1' -o " + out.string() + " --duration 5" +
                            " --mqtt mqtt://127.0.0.1:" + std::to_string(broker->port()) +
                            " --mqtt-credentials " + broker->dir() + "/mqtt-a");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("rig cab1: broker denied publishing to 'gazeflow/cab1/status': Not authorized"),
            std::string::npos) << r.err;
  EXPECT_NE(r.err.find(broker->dir() + "/mqtt-a"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "cab1" / "poses.csv"));
}

TEST_F(LiveCommand, ABrokerRestartLosesNoEventAndTheCsvStaysComplete) {
  std::unique_ptr<MosquittoBroker> broker(lab_broker());
  std::unique_ptr<Subscriber> instructor =
      std::make_unique<Subscriber>(broker->port(), "instructor-durable", "instructor", "pi");
  ASSERT_TRUE(instructor->wait_subscribed());
  const fs::path out = root_ / "live_restart";
  const pid_t pid = spawn("live '" + std::string(kSimRig) + "&name=a&repeat=1' -o " +
                              out.string() + " --queue 1000" + mqtt_args(*broker),
                          "restart");
  // Away from a few frames in until after the blinks (frames 86-89).
  ASSERT_TRUE(wait_for_lines(out / "a" / "poses.csv", 30, pid));
  broker->stop();
  ASSERT_TRUE(wait_for_lines(out / "a" / "poses.csv", 95, pid));
  ASSERT_TRUE(broker->start().ok());
  ASSERT_EQ(wait_exit(pid), 0) << slurp(root_ / "restart.err");
  const auto rows = csv_rows(out / "a" / "events.csv");
  ASSERT_GE(rows.size(), 1u);
  // The durable subscription got every event, in order, across the restart.
  const auto got = instructor->wait_for([&](const std::vector<Received>& v) {
    return payloads(v, "gazeflow/a/event").size() >= rows.size();
  });
  const auto events = payloads(got, "gazeflow/a/event");
  ASSERT_GE(events.size(), rows.size());
  size_t next = 0;  // at-least-once: a resend may repeat an event, never skip one
  for (const auto& e : events)
    if (next < rows.size() &&
        std::to_string(e["start_frame"].get<int>()) + "," == rows[next].substr(0, rows[next].find(',') + 1))
      ++next;
  EXPECT_EQ(next, rows.size());
  // poses.csv has every frame; the poses published while the broker was away are counted.
  std::vector<PoseRow> poses;
  ASSERT_TRUE(read_poses_csv((out / "a" / "poses.csv").string(), &poses).ok());
  EXPECT_EQ(poses.size(), 135u);
  const json lj = live_json(out / "a");
  EXPECT_GT(lj["mqtt_dropped"].get<int>(), 0);
  EXPECT_EQ(lj["mqtt_queued"], 0);
}

TEST_F(LiveCommand, AStalledRigIsReportedAndResumesWhileTheOtherCarriesOn) {
  std::unique_ptr<MosquittoBroker> broker(lab_broker());
  Subscriber instructor(broker->port(), "", "instructor", "pi");
  ASSERT_TRUE(instructor.wait_subscribed());
  const fs::path out = root_ / "live_stall";
  // Rig a's camera gives nothing from 1 s to 4 s (frames 30-119).
  const Result r = gazeflow("live '" + session_ + "?name=a&stall_at=1&stall_for=3' '" + session_ +
                            "?name=b' -o " + out.string() +
                            " --duration 6.5 --stall-after 0.5 --status-every 0.5" + mqtt_args(*broker));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("rig a: stalled"), std::string::npos) << r.err;
  const json a = live_json(out / "a"), b = live_json(out / "b");
  EXPECT_EQ(a["stalls"], 1);
  EXPECT_EQ(b["stalls"], 0);
  const auto got = instructor.wait_for([](const std::vector<Received>& v) {
    for (const auto& m : v)
      if (m.topic == "gazeflow/a/status" && m.payload.find("\"ended\"") != std::string::npos) return true;
    return false;
  });
  std::vector<std::string> states_a;
  for (const auto& s : payloads(got, "gazeflow/a/status"))
    if (states_a.empty() || states_a.back() != s["state"]) states_a.push_back(s["state"]);
  // "starting": the status each rig publishes at setup, before its capture opens.
  const std::vector<std::string> expected{"starting", "running", "stalled", "running", "ended"};
  EXPECT_EQ(states_a, expected);
  for (const auto& s : payloads(got, "gazeflow/b/status")) EXPECT_NE(s["state"], "stalled");
  // a resumed: tracked frames after the stall, with poses again (re-acquired).
  std::vector<PoseRow> rows_a, rows_b;
  ASSERT_TRUE(read_poses_csv((out / "a" / "poses.csv").string(), &rows_a).ok());
  ASSERT_TRUE(read_poses_csv((out / "b" / "poses.csv").string(), &rows_b).ok());
  int after = 0, during_b = 0;
  for (const auto& row : rows_a) after += row.frame >= 120 && row.success;
  EXPECT_GE(after, 10);
  // b carried on through a's stall, with latencies no worse than before it.
  std::vector<double> lat_during, lat_before;  // "before": outside a's stall, before and after
  for (const auto& p : payloads(got, "gazeflow/b/pose")) {
    if (!p.contains("latency_ms")) continue;
    const int f = p["frame"];
    if (f >= 45 && f < 115) lat_during.push_back(p["latency_ms"]), ++during_b;
    else if ((f >= 10 && f < 30) || f >= 125) lat_before.push_back(p["latency_ms"]);
  }
  EXPECT_GE(during_b, 20);
  ASSERT_GE(lat_before.size(), 5u);
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  EXPECT_LE(median(lat_during), median(lat_before) * 1.25 + 10) << "b slowed down while a was stalled";
}

TEST_F(LiveCommand, ACameraThatNeverOpensFailsItsRigAloneAndSaysWhich) {
  std::unique_ptr<MosquittoBroker> broker(lab_broker());
  const fs::path rig_file = root_ / "a.yml";
  std::ofstream(rig_file) << "%YAML:1.0\nright: /nonexistent/right.avi\nleft: /nonexistent/left.avi\n"
                          << "calibration: " << session_ << "/rig.yml\n";
  const fs::path out = root_ / "live_nocamera";
  const Result r = gazeflow("live " + rig_file.string() + " '" + session_ + "?name=b&repeat=1' -o " +
                            out.string() + " --queue 1000" + mqtt_args(*broker));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("rig a: " + rig_file.string() + ": right camera '/nonexistent/right.avi': cannot open it"),
            std::string::npos) << r.err;
  std::vector<PoseRow> rows;
  ASSERT_TRUE(read_poses_csv((out / "b" / "poses.csv").string(), &rows).ok());
  EXPECT_EQ(rows.size(), static_cast<size_t>(kFrames));
  EXPECT_TRUE(fs::exists(out / "b" / "summary.json"));
  Subscriber late(broker->port(), "", "instructor", "pi");
  const auto got = late.wait_for([](const std::vector<Received>& v) { return v.size() >= 2; });
  const auto a = payloads(got, "gazeflow/a/status");
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0]["state"], "failed");
  EXPECT_NE(a[0]["error"].get<std::string>().find("cannot open it"), std::string::npos);
}

TEST_F(LiveCommand, TwoVideoFilesArePairedByTimestampAndPlayedAtTheirRate) {
  const fs::path dir = root_ / "videos";
  fs::create_directories(dir);
  for (const char* cam : {"right", "left"}) {
    cv::VideoWriter w((dir / (std::string(cam) + ".avi")).string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                      30, cv::Size(1392, 1040), false);
    ASSERT_TRUE(w.isOpened());
    for (int i = 0; i < kFrames; ++i) {
      char file[32];
      std::snprintf(file, sizeof file, "%06d.png", i);
      w.write(cv::imread((fs::path(session_) / cam / file).string(), cv::IMREAD_GRAYSCALE));
    }
  }
  std::ofstream(dir / "cab.yml") << "%YAML:1.0\nright: right.avi\nleft: left.avi\ncalibration: "
                                 << session_ << "/rig.yml\n";
  const fs::path out = root_ / "live_video";
  const Result r = gazeflow("live " + (dir / "cab.yml").string() + " -o " + out.string() + " --queue 1000");
  ASSERT_EQ(r.code, 0) << r.err;
  const json lj = live_json(out / "cab");
  EXPECT_EQ(lj["captured"], kFrames);
  EXPECT_EQ(lj["unpaired"], 0);
  EXPECT_EQ(lj["processed"], kFrames);
  std::vector<PoseRow> rows;
  ASSERT_TRUE(read_poses_csv((out / "cab" / "poses.csv").string(), &rows).ok());
  ASSERT_EQ(rows.size(), static_cast<size_t>(kFrames));
  int with_pose = 0;
  for (int i = 0; i < kFrames; ++i) {
    EXPECT_EQ(rows[i].frame, i);
    with_pose += rows[i].success;
  }
  EXPECT_GE(with_pose, kFrames * 8 / 10);  // through MJPEG compression
}

}  // namespace
}  // namespace gazeflow
