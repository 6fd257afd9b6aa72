// Session graph in push mode (live rigs, SessionSpec::feed): frames pushed from a capture
// thread, the oldest dropped when tracking falls behind, an idle feed keeping the graph open,
// and push and pull sessions side by side.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "graph/session_graph.h"
#include "tests/graph/fake_session.h"

namespace gazeflow {
namespace {

using testing::FakeProcessor;
using testing::make_frame;
using testing::MemorySource;

struct Collected {
  std::vector<FrameResult> results;
  Status end = Status::Error("on_end not called");
  int end_calls = 0;
};

SessionSpec feed_spec(FrameFeed* feed, FrameProcessor* p, Collected* c) {
  SessionSpec s;
  s.feed = feed;
  s.processor = p;
  s.on_result = [c](const FrameResult& r) {
    c->results.push_back(r);
    return Status::Ok();
  };
  s.on_end = [c](const Status& st) {
    c->end = st;
    ++c->end_calls;
  };
  return s;
}

// Pushes frames 0..n-1 of `seed` every `period`, after `delay`, then closes with `why`.
std::thread capture(FrameFeed& feed, uint32_t seed, int n, std::chrono::microseconds period,
                    std::chrono::milliseconds delay = {}, Status why = Status::Ok()) {
  return std::thread([&feed, seed, n, period, delay, why] {
    std::this_thread::sleep_for(delay);
    for (int i = 0; i < n; ++i) {
      feed.push(make_frame(seed, i));
      std::this_thread::sleep_for(period);
    }
    feed.close(why);
  });
}

TEST(SessionGraphFeed, PushedFramesGiveThePulledRunsResults) {
  auto cpu = make_ncc_kernel_cpu();
  // Pulled from a source: the reference.
  Collected pulled, pushed;
  {
    MemorySource source(5, 30);
    FakeProcessor p;
    SessionGraph graph(*cpu, {});
    SessionSpec s = feed_spec(nullptr, &p, &pulled);
    s.source = &source;
    s.feed = nullptr;
    graph.add_session(std::move(s));
    ASSERT_TRUE(graph.run().ok());
    p.release(*cpu);
  }
  {
    FrameFeed feed(64);  // room for every frame: nothing dropped
    FakeProcessor p;
    SessionGraph graph(*cpu, {});
    graph.add_session(feed_spec(&feed, &p, &pushed));
    std::thread t = capture(feed, 5, 30, std::chrono::microseconds(300));
    const Status s = graph.run();
    t.join();
    ASSERT_TRUE(s.ok()) << s.message();
    EXPECT_EQ(p.violations, 0);
    EXPECT_EQ(feed.dropped(), 0);
    p.release(*cpu);
  }
  EXPECT_TRUE(pushed.end.ok()) << pushed.end.message();
  EXPECT_EQ(pushed.end_calls, 1);
  ASSERT_EQ(pushed.results.size(), pulled.results.size());
  for (size_t i = 0; i < pulled.results.size(); ++i) {
    EXPECT_EQ(pushed.results[i].frame, pulled.results[i].frame);
    EXPECT_EQ(pushed.results[i].rotation.yaw_deg, pulled.results[i].rotation.yaw_deg);
    EXPECT_EQ(pushed.results[i].translation_mm, pulled.results[i].translation_mm);
  }
}

TEST(SessionGraphFeed, DropsTheOldestFramesWhenTrackingFallsBehind) {
  auto cpu = make_ncc_kernel_cpu();
  FrameFeed feed(1);
  FakeProcessor p({.finish_sleep_us = 4000});  // ~4 ms a frame against a push every 0.5 ms
  Collected c;
  SessionGraphOptions o;
  o.in_flight = 2;
  SessionGraph graph(*cpu, o);
  graph.add_session(feed_spec(&feed, &p, &c));
  std::thread t = capture(feed, 9, 200, std::chrono::microseconds(500));
  const Status s = graph.run();
  t.join();
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_TRUE(c.end.ok());
  EXPECT_EQ(feed.pushed(), 200);
  EXPECT_GT(feed.dropped(), 50) << "tracking kept up: the test proves nothing";
  // Every frame is either a result or counted as dropped; never both, never lost.
  EXPECT_EQ(static_cast<int64_t>(c.results.size()) + feed.dropped(), 200);
  for (size_t i = 1; i < c.results.size(); ++i)
    EXPECT_LT(c.results[i - 1].frame, c.results[i].frame);
  // The newest frame is never the one dropped.
  ASSERT_FALSE(c.results.empty());
  EXPECT_EQ(c.results.back().frame, 199);
  p.release(*cpu);
}

TEST(SessionGraphFeed, AnIdleFeedKeepsTheGraphOpenBesidePulledSessions) {
  auto cpu = make_ncc_kernel_cpu();
  FrameFeed late(8), failing(8);
  FakeProcessor p1, p2, p3;
  Collected c1, c2, c3;
  SessionGraph graph(*cpu, {});
  graph.add_session(feed_spec(&late, &p1, &c1));
  graph.add_session(feed_spec(&failing, &p2, &c2));
  MemorySource source(3, 12);
  SessionSpec pulled = feed_spec(nullptr, &p3, &c3);
  pulled.source = &source;
  graph.add_session(std::move(pulled));
  // The pulled session ends long before the first live frame arrives.
  std::thread t1 = capture(late, 1, 10, std::chrono::microseconds(200),
                           std::chrono::milliseconds(300));
  std::thread t2 = capture(failing, 2, 4, std::chrono::microseconds(200),
                           std::chrono::milliseconds(50), Status::Error("cam1: stream lost"));
  const Status s = graph.run();
  t1.join();
  t2.join();
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(c1.results.size(), 10u);
  EXPECT_TRUE(c1.end.ok());
  EXPECT_EQ(c2.results.size(), 4u);  // the frames before the error are kept
  EXPECT_EQ(c2.end.message(), "cam1: stream lost");
  EXPECT_EQ(c3.results.size(), 12u);
  for (auto* c : {&c1, &c2, &c3}) EXPECT_EQ(c->end_calls, 1);
  p1.release(*cpu);
  p2.release(*cpu);
  p3.release(*cpu);
}

TEST(SessionGraphFeed, RejectsASessionWithBothASourceAndAFeed) {
  auto cpu = make_ncc_kernel_cpu();
  FrameFeed feed;
  MemorySource source(1, 3);
  FakeProcessor p;
  Collected c;
  SessionGraph graph(*cpu, {});
  SessionSpec s = feed_spec(&feed, &p, &c);
  s.source = &source;
  graph.add_session(std::move(s));
  const Status st = graph.run();
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("either a source or a feed"), std::string::npos);
}

}  // namespace
}  // namespace gazeflow
