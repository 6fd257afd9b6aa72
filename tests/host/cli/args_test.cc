// The subcommands' argument view over CLI11: the forms the commands accept and the errors
// that name what is wrong (gazeflow run/batch/... print them with exit code 2).
#include "host/cli/args.h"

#include <gtest/gtest.h>

namespace gazeflow::cli {
namespace {

bool parse(Args& a, std::vector<std::string> words) {
  std::vector<char*> argv;
  static std::string cmd = "run";
  argv.push_back(cmd.data());
  for (auto& w : words) argv.push_back(w.data());
  return a.parse(static_cast<int>(argv.size()), argv.data());
}

TEST(Args, AcceptsTheFormsTheCommandsDocument) {
  Args a({"o", "out", "seed", "left"}, {"allow-gaps"});
  ASSERT_TRUE(parse(a, {"session", "-o", "out", "--seed=3", "--left", "a*.png", "--left", "b*.png",
                        "--allow-gaps", "--seed", "-1", "more"}))
      << a.error();
  EXPECT_EQ(a.positional(), (std::vector<std::string>{"session", "more"}));
  EXPECT_EQ(a.get("o"), "out");
  EXPECT_EQ(a.get("seed"), "-1");  // the last value wins; a negative number is a value
  EXPECT_EQ(a.all("left"), (std::vector<std::string>{"a*.png", "b*.png"}));
  EXPECT_TRUE(a.has("allow-gaps"));
  EXPECT_FALSE(a.has("out"));
  EXPECT_FALSE(a.help());
  Args h({"o"}, {});
  ASSERT_TRUE(parse(h, {"-h"}));
  EXPECT_TRUE(h.help());
}

TEST(Args, ErrorsNameTheOption) {
  for (const auto& [words, error] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--frobnicate", "1"}, "unknown option --frobnicate"},
           {{"-x"}, "unknown option -x"},
           {{"-o"}, "option -o needs a value"},
           {{"--quiet=yes"}, "option --quiet takes no value"},
           {{"-o=dir"}, "unknown option -o="}}) {
    Args a({"o", "seed"}, {"quiet"});
    EXPECT_FALSE(parse(a, words)) << words[0];
    EXPECT_EQ(a.error().rfind(error, 0), 0u) << a.error();
  }
  Args n({"seed"}, {});
  ASSERT_TRUE(parse(n, {"--seed", "x"}));
  int seed = 0;
  EXPECT_FALSE(n.get_int("seed", &seed));
  EXPECT_EQ(n.error(), "--seed: not an integer: 'x'");
}

}  // namespace
}  // namespace gazeflow::cli
