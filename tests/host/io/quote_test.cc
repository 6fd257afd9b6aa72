// host/io/quote: one quoting function per target (shell, #SBATCH, URL, HTML, CSV, YAML, JSON,
// C escapes), each checked against what its target's reader makes of it where one is at hand
// (sh for the shell, the C-escape reader for c_escape).
#include "host/io/quote.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace gazeflow::quote {
namespace {

// What sh prints for `printf %s QUOTED`: the value as the shell reads it back.
std::string through_sh(const std::string& quoted) {
  const std::string file = (std::filesystem::temp_directory_path() /
                            ("gazeflow_quote_" + std::to_string(::getpid()) + ".sh")).string();
  std::ofstream(file, std::ios::binary) << "printf %s " << quoted << "\n";
  FILE* p = ::popen(("sh " + file).c_str(), "r");
  std::string out;
  char buf[256];
  while (size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  ::pclose(p);
  std::filesystem::remove(file);
  return out;
}

const std::vector<std::string> kHostile = {
    "plain", "it's", "a b", "$(touch x)`id`", "line\nrm -rf ~", "tab\tcr\r", "\\back\\",
    "\"dq\"", "'", "''", "*?[x]", "#hash", "\xff\xfe", "",
};

TEST(QuoteShell, EveryValueReadsBackThroughSh) {
  for (const std::string& v : kHostile) EXPECT_EQ(through_sh(shell(v)), v) << c_escape(v);
  EXPECT_EQ(shell("it's"), "'it'\\''s'");
}

TEST(QuoteSbatch, RefusesWhatSbatchWouldSplitOrRun) {
  EXPECT_TRUE(sbatch_value("--time", "1-02:00:00").ok());
  EXPECT_TRUE(sbatch_value("--partition", "gpu,batch").ok());
  EXPECT_TRUE(sbatch_value("-o", "/shared/out/caf\xc3\xa9", SbatchValue::kFilename).ok());
  const Status nl = sbatch_value("--partition", "gpu\nrm -rf ~");
  ASSERT_FALSE(nl.ok());
  EXPECT_EQ(nl.message(), "--partition \"gpu\\nrm -rf ~\": holds a newline, which cannot be "
                          "written into an #SBATCH line (docs/scaling.md)");
  for (const char* bad : {"a\rb", "a b", "a\tb", "a\"b", "a'b",
                          "a\\b", "a#b", "a\x7f"})
    EXPECT_FALSE(sbatch_value("--time", bad).ok()) << c_escape(bad);
  EXPECT_FALSE(sbatch_value("--time", std::string("a\0b", 3)).ok());
  EXPECT_TRUE(sbatch_value("--time", "50%").ok());  // '%' only matters in filename patterns
  EXPECT_FALSE(sbatch_value("-o", "/out/%j", SbatchValue::kFilename).ok());
  for (const std::string& v : kHostile) {
    const Status s = sbatch_value("-o", v, SbatchValue::kFilename);
    EXPECT_EQ(s.message().find('\n'), std::string::npos) << s.message();  // one line
  }
}

TEST(QuoteUrl, SegmentsEncodedAndRelativeLinksStartWithDotSlash) {
  EXPECT_EQ(url_segment("a-Z.0_~"), "a-Z.0_~");
  EXPECT_EQ(url_segment("a b/c:d?e#f%"), "a%20b%2Fc%3Ad%3Fe%23f%25");
  EXPECT_EQ(url_segment("\xc3\xa9"), "%C3%A9");
  EXPECT_EQ(relative_url("javascript:alert(1)/report.html"),
            "./javascript%3Aalert%281%29/report.html");
  EXPECT_EQ(relative_url("http:x"), "./http%3Ax");
  EXPECT_EQ(relative_url("../up/report.html"), "./../up/report.html");
  EXPECT_EQ(relative_url("/abs/a:b"), "/abs/a%3Ab");
  for (const std::string& v : kHostile) {
    const std::string u = relative_url(v);
    EXPECT_EQ(u.rfind("./", 0), 0u) << u;
    EXPECT_EQ(u.find_first_of(":?#\"'<> \n"), std::string::npos) << u;
  }
}

TEST(QuoteHtml, EntitiesForMarkupCharacters) {
  EXPECT_EQ(html("<a href=\"x\">&'"), "&lt;a href=&quot;x&quot;&gt;&amp;&#39;");
  EXPECT_EQ(html("caf\xc3\xa9"), "caf\xc3\xa9");
}

TEST(QuoteCsv, Rfc4180) {
  EXPECT_EQ(csv_field("plain"), "plain");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_field("cr\r"), "\"cr\r\"");
  EXPECT_EQ(csv_field("lf\n"), "\"lf\n\"");
  EXPECT_EQ(csv_field(""), "");
}

TEST(QuoteYaml, DoubleQuotedScalarWithEscapes) {
  EXPECT_EQ(yaml("road_center"), "\"road_center\"");
  EXPECT_EQ(yaml("a\"b\\c\nd\te\rf"), "\"a\\\"b\\\\c\\nd\\te\\rf\"");
  EXPECT_EQ(yaml(std::string("\x01\x7f", 2)), "\"\\x01\\x7f\"");
  EXPECT_EQ(yaml("caf\xc3\xa9"), "\"caf\xc3\xa9\"");
  EXPECT_EQ(yaml("\xff"), "\"\\uFFFD\"");  // YAML is Unicode text: no raw byte
  EXPECT_EQ(yaml("key: [1]\n- x"), "\"key: [1]\\n- x\"");
}

TEST(QuoteJson, IsJsonQuote) {
  EXPECT_EQ(json("a\"b\n"), "\"a\\\"b\\n\"");
  EXPECT_EQ(json("</script>"), "\"</script>\"");  // report_page escapes '<' for <script> itself
}

TEST(QuoteCEscape, RoundTripsEveryByteOnOneAsciiSafeLine) {
  std::string all;
  for (int c = 0; c < 256; ++c) all += static_cast<char>(c);
  for (std::string v : kHostile) {
    v += all;
    const std::string e = c_escape(v);
    for (char ch : e) {
      const auto c = static_cast<unsigned char>(ch);
      EXPECT_TRUE(c >= 0x20 && c != 0x7f) << "a raw control byte in " << e;
    }
    std::string back, why;
    ASSERT_TRUE(c_unescape(e, &back, &why)) << why;
    EXPECT_EQ(back, v);
  }
  EXPECT_EQ(c_escape("a\\b\n\t\r\x01\x7f"), "a\\\\b\\n\\t\\r\\x01\\x7f");
  EXPECT_EQ(c_escape("\xff\xfe"), "\\xff\\xfe");                 // not UTF-8
  EXPECT_EQ(c_escape("caf\xc3\xa9 \xe2\x82\xac"), "caf\xc3\xa9 \xe2\x82\xac");  // UTF-8 kept
  EXPECT_EQ(c_escape("\xc0\xaf"), "\\xc0\\xaf");                 // overlong '/'
  EXPECT_EQ(c_escape("\xed\xa0\x80"), "\\xed\\xa0\\x80");        // a surrogate
  EXPECT_EQ(c_escape("\xc3"), "\\xc3");                          // cut off
}

TEST(QuoteCEscape, UnescapeRefusesWhatTheWriterNeverWrites) {
  std::string out, why;
  EXPECT_TRUE(c_unescape("\\x41\\X", &out, &why) == false);
  EXPECT_EQ(why, "an unknown escape \\X");
  EXPECT_FALSE(c_unescape("a\\", &out, &why));
  EXPECT_EQ(why, "a backslash at the end of the line");
  EXPECT_FALSE(c_unescape("\\x4", &out, &why));
  EXPECT_FALSE(c_unescape("\\xg0", &out, &why));
  EXPECT_FALSE(c_unescape("crlf\r", &out, &why));
  EXPECT_EQ(why, "a raw control character (0x0d): it must be written escaped");
  ASSERT_TRUE(c_unescape("\\x41\\xFf", &out, &why));
  EXPECT_EQ(out, "A\xff");
}

}  // namespace
}  // namespace gazeflow::quote
