// The report page's pieces: CSV datasets, escaping, and a rendered page that inlines its
// libraries, carries only the datasets its charts draw, and refuses dangling references.
#include "host/report/report_page.h"

#include <gtest/gtest.h>

#include "host/report/charts.h"
#include "host/report/report_assets.h"

namespace gazeflow::report {
namespace {

using Type = CsvDataset::Type;

TEST(CsvDataset, NumbersAndQuoting) {
  EXPECT_EQ(CsvDataset::num(1.2300, 3), "1.23");
  EXPECT_EQ(CsvDataset::num(2.0, 3), "2");
  EXPECT_EQ(CsvDataset::num(-0.0004, 3), "0");
  EXPECT_EQ(CsvDataset::num(-12.3456, 2), "-12.35");
  EXPECT_EQ(CsvDataset::num(std::nan(""), 2), "");
  EXPECT_EQ(CsvDataset::num(HUGE_VAL, 2), "");
  EXPECT_EQ(CsvDataset::str("road_center"), "road_center");
  EXPECT_EQ(CsvDataset::str("a,\"b\""), "\"a,\"\"b\"\"\"");
  CsvDataset d({{"t", Type::kNumber}, {"zone", Type::kString}});
  d.add_row({"0.5", "phone"});
  d.add_row({"", ""});
  EXPECT_EQ(d.csv(), "t,zone\n0.5,phone\n,\n");
  EXPECT_EQ(d.rows(), 2u);
}

TEST(ReportPage, EscapesTextAndFormatsCells) {
  EXPECT_EQ(escape("<a href=\"x\">&'"), "&lt;a href=&quot;x&quot;&gt;&amp;&#39;");
  EXPECT_EQ(cell(std::nan(""), 2), "–");
  EXPECT_EQ(cell(3.14159, 2), "3.14");
  const std::string t = table({"a", "b"}, {{"<1>", "2"}}, {1});
  EXPECT_NE(t.find("<td>&lt;1&gt;</td><td class=\"num\">2</td>"), std::string::npos) << t;
}

Page small_page() {
  Page p;
  p.title = "t <1>";
  CsvDataset frames({{"t", Type::kNumber}, {"yaw", Type::kNumber}, {"pitch", Type::kNumber},
                     {"roll", Type::kNumber}, {"inliers", Type::kNumber}});
  frames.add_row({"0", "1", "2", "3", "40"});
  p.datasets["frames"] = frames;
  CsvDataset unused({{"zone", Type::kString}});
  unused.add_row({"</script><script>alert(1)</script>"});
  p.datasets["unused"] = unused;
  p.charts["head"] = charts::head_rotation();
  Section s{"head", "Head", {}};
  s.html("<p>x</p>").chart("head");
  p.sections.push_back(s);
  return p;
}

TEST(ReportPage, InlinesTheLibrariesAndOnlyTheDataDrawn) {
  Page p = small_page();
  std::string html;
  ASSERT_TRUE(render_page(p, &html).ok());
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("<title>t &lt;1&gt;</title>"), std::string::npos);
  EXPECT_NE(html.find("<div class=\"chart\" data-chart=\"head\"></div>"), std::string::npos);
  // Self-contained: every library is in the file, none is fetched.
  for (const char* a : {"vega.min.js", "vega-lite.min.js", "vega-embed.min.js", "report.js"}) {
    const auto body = report_asset(a);
    ASSERT_TRUE(body) << a;
    EXPECT_NE(html.find(std::string(body->substr(0, 200))), std::string::npos) << a;
  }
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  EXPECT_EQ(html.find("\"unused\""), std::string::npos);  // no chart draws it
  EXPECT_NE(html.find("\"csv\":\"t,yaw,pitch,roll,inliers\\n0,1,2,3,40\\n\""), std::string::npos);
  EXPECT_NE(html.find("Vega 5."), std::string::npos);  // the footer names what is inlined
}

TEST(ReportPage, DataCannotCloseItsScriptElement) {
  Page p = small_page();
  CsvDataset z({{"zone", Type::kString}});
  z.add_row({"</script><!--"});
  p.datasets["frames"] = z;  // drawn by the chart now
  std::string html;
  ASSERT_TRUE(render_page(p, &html).ok());
  const size_t data = html.find("id=\"report-data\">");
  ASSERT_NE(data, std::string::npos);
  const size_t end = html.find("</script>", data);
  EXPECT_NE(html.substr(data, end - data).find("\\u003c/script>\\u003c!--"), std::string::npos);
}

TEST(ReportPage, DanglingChartOrDatasetIsAnError) {
  Page p = small_page();
  p.sections[0].chart("nothing");
  std::string html;
  Status s = render_page(p, &html);
  EXPECT_EQ(s.message(), "report: no chart spec 'nothing'");
  p = small_page();
  p.datasets.erase("frames");
  s = render_page(p, &html);
  EXPECT_EQ(s.message(), "report: no dataset 'frames'");
}

}  // namespace
}  // namespace gazeflow::report
