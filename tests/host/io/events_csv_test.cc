// events.csv: what EventsWriter writes reads back as the same events; malformed rows are
// errors naming the file and line.
#include "host/io/events_csv.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

namespace gazeflow {
namespace {

Status read(const std::string& text, std::vector<Event>* events) {
  std::istringstream in(text);
  return read_events_csv(in, "events.csv", events);
}

TEST(EventsCsv, ReadsBackWhatTheWriterWrote) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("events_rt_" + std::to_string(::getpid()) + ".csv")).string();
  const std::vector<Event> in = {{20, 0.666667, 22, 0.766667, event_kind::kBlink, "", 0.1},
                                 {60, 2.0, 134, 4.5, event_kind::kOffRoadGlance, "mirror_left", 2.5},
                                 {0, 0, 299, 10, event_kind::kPrcLow, "", 0.42}};
  EventsWriter w;
  ASSERT_TRUE(w.open(path).ok());
  for (const Event& e : in) ASSERT_TRUE(w.write(e).ok());
  ASSERT_TRUE(w.close().ok());
  std::vector<Event> out;
  const Status s = read_events_csv(path, &out);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(out.size(), in.size());
  for (size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(out[i].start_frame, in[i].start_frame);
    EXPECT_EQ(out[i].end_frame, in[i].end_frame);
    EXPECT_NEAR(out[i].start_s, in[i].start_s, 1e-6);
    EXPECT_NEAR(out[i].end_s, in[i].end_s, 1e-6);
    EXPECT_EQ(out[i].kind, in[i].kind);
    EXPECT_EQ(out[i].zone, in[i].zone);
    EXPECT_NEAR(out[i].value, in[i].value, 1e-6);
  }
  std::filesystem::remove(path);
}

TEST(EventsCsv, HeaderOnlyIsNoEvents) {
  std::vector<Event> e = {Event{}};
  ASSERT_TRUE(read(std::string(kEventsCsvHeader) + "\n", &e).ok());
  EXPECT_TRUE(e.empty());
}

TEST(EventsCsv, MalformedRowsNameTheLine) {
  const std::string h = std::string(kEventsCsvHeader) + "\n";
  std::vector<Event> e;
  Status s = read("frame,time\n", &e);
  EXPECT_NE(s.message().find("events.csv: header must be"), std::string::npos) << s.message();
  s = read(h + "1,0.1,2,0.2,blink,,0.1\n1,0.1,2,0.2,nap,,1\n", &e);
  EXPECT_EQ(s.message(), "events.csv:3: unknown kind 'nap'");
  s = read(h + "1,0.1,2,0.2,blink\n", &e);
  EXPECT_EQ(s.message(), "events.csv:2: expected 7 columns");
  s = read(h + "5,0.5,2,0.2,blink,,0.1\n", &e);
  EXPECT_EQ(s.message(), "events.csv:2: the event ends before it starts");
  s = read(h + "x,0.5,2,0.2,blink,,0.1\n", &e);
  EXPECT_NE(s.message().find("events.csv:2: start_frame"), std::string::npos) << s.message();
  EXPECT_FALSE(read_events_csv("/nonexistent/events.csv", &e).ok());
}

}  // namespace
}  // namespace gazeflow
