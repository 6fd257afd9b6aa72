// AnalyticsOptions::Check, the task timeline parser and its file:line errors, and the
// events.csv writer.
#include <sstream>

#include <gtest/gtest.h>

#include "engine/analytics/analytics_options.h"
#include "engine/analytics/event.h"
#include "engine/analytics/task_timeline.h"

namespace gazeflow {
namespace {

TEST(AnalyticsOptions, DefaultsPass) { EXPECT_TRUE(AnalyticsOptions().Check().ok()); }

TEST(AnalyticsOptions, RejectsNonsense) {
  const std::vector<std::pair<const char*, void (*)(AnalyticsOptions&)>> bad = {
      {"negative glance", [](AnalyticsOptions& o) { o.off_road_glance_s = -2; }},
      {"zero long distraction", [](AnalyticsOptions& o) { o.long_distraction_s = 0; }},
      {"negative gap", [](AnalyticsOptions& o) { o.glance_gap_s = -0.1; }},
      {"NaN window", [](AnalyticsOptions& o) { o.prc_window_s = NAN; }},
      {"negative eyes closed", [](AnalyticsOptions& o) { o.eyes_closed_s = -1; }},
      {"low above high", [](AnalyticsOptions& o) { o.prc_low = 0.95; }},
      {"prc above 1", [](AnalyticsOptions& o) { o.prc_high = 1.5; }},
      {"zero coverage", [](AnalyticsOptions& o) { o.prc_min_coverage = 0; }},
      {"sharing beyond window", [](AnalyticsOptions& o) { o.time_sharing_s = 40; }},
      {"closed_below 0", [](AnalyticsOptions& o) { o.closed_below = 0; }},
      {"no road zones", [](AnalyticsOptions& o) { o.road_zones.clear(); }},
      {"centre off road", [](AnalyticsOptions& o) { o.road_centre_zone = "radio"; }},
  };
  for (const auto& [name, change] : bad) {
    AnalyticsOptions o;
    change(o);
    EXPECT_FALSE(o.Check().ok()) << name;
  }
  AnalyticsOptions o;
  o.prc_low = 0.95;
  EXPECT_EQ(o.Check().message(), "prc_low must not exceed prc_high");
}

Status parse(const std::string& text, std::vector<TaskInterval>* tasks) {
  std::istringstream in(text);
  return parse_task_timeline(in, "tasks.csv", tasks);
}

TEST(TaskTimeline, ParsesIntervalsAndInstants) {
  std::vector<TaskInterval> t;
  const Status s = parse("\xEF\xBB\xBFlabel,start_s,end_s,zone\r\nradio tuning,10,25.5,radio\r\n\n"
                         "obstacle, 30 ,,mirror_left\nbaseline,0,5,\n",
                         &t);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0].label, "radio tuning");
  EXPECT_EQ(t[0].start_s, 10);
  EXPECT_EQ(t[0].end_s, 25.5);
  EXPECT_EQ(t[0].zone, "radio");
  EXPECT_EQ(t[1].start_s, 30);
  EXPECT_TRUE(t[1].instantaneous());
  EXPECT_EQ(t[1].zone, "mirror_left");
  EXPECT_EQ(t[2].zone, "");
  EXPECT_FALSE(t[2].instantaneous());
}

TEST(TaskTimeline, ErrorsNameFileAndLine) {
  std::vector<TaskInterval> t;
  EXPECT_EQ(parse("label,start_s,end_s,zone\na,1,2,\nb,x1,2,\n", &t).message(),
            "tasks.csv:3: start_s 'x1' is not a finite number");
  EXPECT_EQ(parse("label,start_s,end_s,zone\na,5,2,\n", &t).message(),
            "tasks.csv:2: end_s 2 is before start_s 5");
  EXPECT_EQ(parse("label,start_s,end_s,zone\na,5,inf,\n", &t).message(),
            "tasks.csv:2: end_s 'inf' is not a finite number");
  EXPECT_EQ(parse("a,1,2,\n", &t).message(),
            "tasks.csv:1: expected the header 'label,start_s,end_s,zone', got 'a,1,2,'");
  EXPECT_EQ(parse("", &t).message(),
            "tasks.csv:1: empty file, expected the header 'label,start_s,end_s,zone'");
  EXPECT_EQ(parse("label,start_s,end_s,zone\n\na,1,2\n", &t).message(),
            "tasks.csv:3: expected 4 fields, got 3");
  EXPECT_EQ(parse("label,start_s,end_s,zone\n,1,2,\n", &t).message(), "tasks.csv:2: empty label");
  EXPECT_TRUE(t.empty());  // failures leave no partial timeline
}

TEST(TaskTimeline, CheckRejectsBadIntervals) {
  EXPECT_TRUE((TaskInterval{"a", 1, 2, ""}).Check().ok());
  EXPECT_TRUE((TaskInterval{"a", 1, NAN, ""}).Check().ok());
  EXPECT_FALSE((TaskInterval{"a", 2, 1, ""}).Check().ok());
  EXPECT_FALSE((TaskInterval{"a", NAN, 1, ""}).Check().ok());
  EXPECT_FALSE((TaskInterval{"", 0, 1, ""}).Check().ok());
}

TEST(EventsCsv, HeaderAndRows) {
  std::ostringstream out;
  write_events_csv(out, {{30, 1.0, 89, 3.0, event_kind::kOffRoadGlance, "mirror_left", 2.0},
                         {99, 9.9, 108, 10.9, event_kind::kPrcHigh, "", 1.0},
                         {1, 0.1, 2, 0.3, event_kind::kBlink, "odd,name", 0.2}});
  EXPECT_EQ(out.str(),
            "start_frame,start_s,end_frame,end_s,kind,zone,value\n"
            "30,1.000000,89,3.000000,off_road_glance,mirror_left,2.000000\n"
            "99,9.900000,108,10.900000,prc_high,,1.000000\n"
            "1,0.100000,2,0.300000,blink,\"odd,name\",0.200000\n");
}

}  // namespace
}  // namespace gazeflow
