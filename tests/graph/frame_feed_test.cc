// The live frame feed: drop-oldest bound, close after the queued frames, listener calls.
#include "graph/frame_feed.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

namespace gazeflow {
namespace {

StereoFrame frame(int index) {
  StereoFrame f;
  f.index = index;
  return f;
}

TEST(FrameFeed, KeepsTheNewestFramesAndCountsTheDropped) {
  FrameFeed feed(2);
  for (int i = 0; i < 5; ++i) feed.push(frame(i));
  EXPECT_EQ(feed.pushed(), 5);
  EXPECT_EQ(feed.dropped(), 3);
  EXPECT_EQ(feed.queued(), 2);
  StereoFrame f;
  bool closed = true;
  Status why;
  ASSERT_TRUE(feed.pop(&f, &closed, &why));
  EXPECT_EQ(f.index, 3);
  ASSERT_TRUE(feed.pop(&f, &closed, &why));
  EXPECT_EQ(f.index, 4);
  EXPECT_FALSE(feed.pop(&f, &closed, &why));
  EXPECT_FALSE(closed);
}

TEST(FrameFeed, CloseComesAfterTheQueuedFramesWithItsReason) {
  FrameFeed feed(4);
  feed.push(frame(0));
  feed.close(Status::Error("cam0: no frames"));
  feed.push(frame(1));  // ignored once closed
  feed.close();         // the first reason stays
  StereoFrame f;
  bool closed = false;
  Status why;
  ASSERT_TRUE(feed.pop(&f, &closed, &why));
  EXPECT_EQ(f.index, 0);
  EXPECT_FALSE(closed);
  EXPECT_FALSE(feed.pop(&f, &closed, &why));
  EXPECT_TRUE(closed);
  EXPECT_EQ(why.message(), "cam0: no frames");
  EXPECT_EQ(feed.pushed(), 1);
}

TEST(FrameFeed, ListenerHearsEveryPushAndIsNeverCalledAfterRemoval) {
  FrameFeed feed(1);
  std::atomic<int> calls{0}, concurrent{0}, max_concurrent{0};
  feed.set_listener([&] {
    const int now = ++concurrent;
    max_concurrent = std::max(max_concurrent.load(), now);
    ++calls;
    std::this_thread::sleep_for(std::chrono::microseconds(50));
    --concurrent;
  });
  std::thread a([&] { for (int i = 0; i < 100; ++i) feed.push(frame(i)); });
  std::thread b([&] { for (int i = 0; i < 100; ++i) feed.push(frame(i)); });
  a.join();
  b.join();
  EXPECT_EQ(calls, 200);
  EXPECT_EQ(max_concurrent, 1);
  feed.set_listener(nullptr);
  feed.push(frame(7));
  feed.close();
  EXPECT_EQ(calls, 200);
}

}  // namespace
}  // namespace gazeflow
