// host/io/json: the writer's escaping, null for non-finite numbers, the reader, and the
// range-checked getters of our own files' numbers.
#include "host/io/json.h"

#include <gtest/gtest.h>

#include <climits>
#include <cmath>
#include <utility>
#include <limits>

namespace gazeflow::json {
namespace {

TEST(JsonWriter, CompactDocument) {
  JsonWriter w(0);
  w.begin_object();
  w.key("a").value(1);
  w.key("b").begin_array().value(1.5).value(std::nan("")).value(true).null().end_array();
  w.key("c").begin_object().end_object();
  w.key("d").begin_array().end_array();
  w.key("e").value(-std::numeric_limits<double>::infinity());
  w.end_object();
  EXPECT_EQ(w.str(), "{\"a\":1,\"b\":[1.5,null,true,null],\"c\":{},\"d\":[],\"e\":null}\n");
}

TEST(JsonWriter, EscapesStrings) {
  EXPECT_EQ(quote("a\"b\\c\nd\te\x01"), "\"a\\\"b\\\\c\\nd\\te\\u0001\"");
  EXPECT_EQ(quote("caf\xc3\xa9"), "\"caf\xc3\xa9\"");  // UTF-8 passes through
}

TEST(JsonWriter, IndentedRoundTrip) {
  JsonWriter w;
  w.begin_object();
  w.key("init_frame").value(12);
  w.key("name").value("left \"cam\"\n");
  w.key("rows").begin_array();
  for (int i = 0; i < 3; ++i) w.begin_object().key("x").value(i * 0.25).end_object();
  w.end_array();
  w.end_object();
  Value v;
  ASSERT_TRUE(parse(w.str(), &v).ok()) << w.str();
  ASSERT_TRUE(v.is_object());
  EXPECT_EQ(v.find("init_frame")->number, 12);
  EXPECT_EQ(v.find("name")->string, "left \"cam\"\n");
  ASSERT_EQ(v.find("rows")->array.size(), 3u);
  EXPECT_EQ(v.find("rows")->array[2].find("x")->number, 0.5);
  EXPECT_EQ(v.find("missing"), nullptr);
}

TEST(JsonReader, ValuesAndEscapes) {
  Value v;
  ASSERT_TRUE(parse(R"( {"n": -1.5e2, "t": true, "f": false, "z": null,
                        "s": "\u00e9\/\t", "a": [[], {}]} )", &v).ok());
  EXPECT_EQ(v.find("n")->number, -150);
  EXPECT_TRUE(v.find("t")->boolean);
  EXPECT_EQ(v.find("f")->type, Value::Type::kBool);
  EXPECT_TRUE(v.find("z")->is_null());
  EXPECT_EQ(v.find("s")->string, "\xc3\xa9/\t");
  EXPECT_EQ(v.find("a")->array.size(), 2u);
}

TEST(JsonReader, ErrorsNameTheOffset) {
  Value v;
  for (const char* bad : {"", "{", "{\"a\" 1}", "[1,]", "{\"a\":1} x", "\"abc", "01x", "-",
                          "[1.]", "{\"a\":tru}", "nan"}) {
    const Status s = parse(bad, &v);
    EXPECT_FALSE(s.ok()) << bad;
    EXPECT_NE(s.message().find("JSON error at byte"), std::string::npos) << s.message();
  }
  const Status s = parse("{\"a\": [1, 2,, 3]}", &v);
  EXPECT_NE(s.message().find("byte 12"), std::string::npos) << s.message();
}

TEST(JsonReader, ErrorsNameLineAndColumnAndWhy) {
  Value v;
  const Status s = parse("{\n  \"a\": 1,\n  \"b\": tru\n}", &v);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("byte 22 (line 3, column 11)"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("invalid literal"), std::string::npos) << s.message();
  EXPECT_TRUE(v.is_null());  // nothing half-parsed is left behind
}

TEST(JsonReader, OverflowingNumbersAndBadUnicodeAreErrors) {
  Value v;
  EXPECT_FALSE(parse("[1e999]", &v).ok());
  EXPECT_FALSE(parse("\"\\ud800\"", &v).ok());  // a lone surrogate
  EXPECT_FALSE(parse("\"\xff\"", &v).ok());        // not UTF-8
  ASSERT_TRUE(parse("\"\\ud83d\\ude00\"", &v).ok());  // a surrogate pair
  EXPECT_EQ(v.string, "\xf0\x9f\x98\x80");
  ASSERT_TRUE(parse("18446744073709551615", &v).ok());
  EXPECT_DOUBLE_EQ(v.number, 18446744073709551615.0);
}

TEST(JsonReader, DeepNestingIsRejectedNotCrashing) {
  const std::string deep(100000, '[');
  Value v;
  const Status s = parse(deep, &v);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("byte 200 (line 1, column 201): nesting deeper than 200"), std::string::npos)
      << s.message();
  const std::string ok = std::string(199, '[') + std::string(199, ']');
  EXPECT_TRUE(parse(" {\"[\": " + ok + "}", &v).ok());
}

TEST(JsonWriter, NumbersKeepTenDigitsAndReadBack) {
  JsonWriter w(0);
  w.begin_array().value(1.0 / 3).value(12.0).value(int64_t{1} << 53).value(1e-5).end_array();
  EXPECT_EQ(w.str(), "[0.3333333333,12.0,9007199254740992,1e-05]\n");
  EXPECT_EQ(quote("\xff"), "\"\xef\xbf\xbd\"");  // not UTF-8: U+FFFD, still valid JSON
}

TEST(JsonReader, MissingFileNamesThePath) {
  Value v;
  const Status s = parse_file("/nonexistent/summary.json", &v);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "/nonexistent/summary.json: cannot open");
}

// A hand-edited number must be refused, naming the file, the key and the value, never cast
// to int out of range (1e300 once showed as -2147483648).
TEST(JsonNumbers, CountsAreFiniteWholeNumbersInRange) {
  Value v;
  ASSERT_TRUE(parse(R"({"frames": 1e300, "ok": 16, "zero": 0, "max": 2147483647,
                        "over": 2147483648, "neg": -1, "frac": 2.5, "text": "16", "null": null,
                        "init": -1, "minus2": -2, "code": 256})", &v).ok());
  int n = 7;
  EXPECT_TRUE(get_int(v, "absent", kFrameCount, "f.json", &n).ok());
  EXPECT_EQ(n, 7);  // absent: untouched
  for (const auto& [key, want] : {std::pair<const char*, int>{"ok", 16}, {"zero", 0}, {"max", INT_MAX}}) {
    ASSERT_TRUE(get_int(v, key, kFrameCount, "f.json", &n).ok()) << key;
    EXPECT_EQ(n, want) << key;
  }
  ASSERT_TRUE(get_int(v, "init", kFrameOrNone, "f.json", &n).ok());
  EXPECT_EQ(n, -1);
  auto refused = [&](const char* key, IntRange range, const std::string& message) {
    int out = 5;
    const Status s = get_int(v, key, range, "ROOT/batch.json: session 's1'", &out);
    EXPECT_FALSE(s.ok()) << key;
    EXPECT_EQ(s.message(), "ROOT/batch.json: session 's1': " + message);
    EXPECT_EQ(out, 5) << key;  // an error leaves *out alone
  };
  refused("frames", kFrameCount, "'frames' is 1e+300, not a frame count");
  refused("over", kFrameCount, "'over' is 2147483648, not a frame count");
  refused("neg", kFrameCount, "'neg' is -1, not a frame count");
  refused("frac", kCount, "'frac' is 2.5, not a count");
  refused("text", kCount, "'text' is a string, not a count");
  refused("null", kFrameCount, "'null' is null, not a frame count");
  refused("minus2", kFrameOrNone, "'minus2' is -2, not a frame number or -1");
  refused("code", kExitCode, "'code' is 256, not an exit code");
}

TEST(JsonNumbers, TimesAreFiniteAndNotNegative) {
  Value v;
  ASSERT_TRUE(parse(R"({"wall_s": 2.1, "fps": null, "neg": -0.5, "huge": 1.7976931348623157e308,
                        "text": "fast"})", &v).ok());
  double t = 3;
  EXPECT_TRUE(get_real(v, "absent", kSeconds, "s.json", &t).ok());
  EXPECT_EQ(t, 3);
  ASSERT_TRUE(get_real(v, "wall_s", kSeconds, "s.json", &t).ok());
  EXPECT_EQ(t, 2.1);
  ASSERT_TRUE(get_real(v, "fps", kRate, "s.json", &t).ok());  // JsonWriter's NaN
  EXPECT_TRUE(std::isnan(t));
  ASSERT_TRUE(get_real(v, "huge", kSeconds, "s.json", &t).ok());  // finite
  Status s = get_real(v, "neg", kSeconds, "s.json", &t);
  EXPECT_EQ(s.message(), "s.json: 'neg' is -0.5, not a time in seconds");
  s = get_real(v, "text", kRate, "s.json", &t);
  EXPECT_EQ(s.message(), "s.json: 'text' is a string, not a rate");
  EXPECT_EQ(shown_number(1e300), "1e+300");
  EXPECT_EQ(shown_number(-2147483648.0), "-2147483648");
}

}  // namespace
}  // namespace gazeflow::json
