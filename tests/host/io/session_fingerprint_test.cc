// The session fingerprint reads every input by content: a frame changed at the same size
// changes it; names outside the inputs do not.
#include "host/io/session_fingerprint.h"

#include <gtest/gtest.h>

#include "tests/host/temp_tree.h"

namespace gazeflow {
namespace {
namespace fs = std::filesystem;

class Fingerprint : public ::testing::Test {
 protected:
  void SetUp() override {
    put("rig.yml", "rig");
    put("left/000000.png", "AAAA");
    put("right/000000.png", "BBBB");
  }
  void put(const std::string& rel, const std::string& text) { tree_.put(rel, text); }
  SessionFingerprint fp() {
    SessionFingerprint f;
    const Status s = fingerprint_session(tree_.root().string(), &f);
    EXPECT_TRUE(s.ok()) << s.message();
    return f;
  }
  test::TempTree tree_{"gazeflow_fingerprint"};
};

TEST_F(Fingerprint, AFrameChangedAtTheSameSizeChangesIt) {
  const SessionFingerprint a = fp();
  EXPECT_EQ(a.files, 3);
  EXPECT_EQ(a.bytes, 11);
  put("left/000000.png", "AAAB");
  const SessionFingerprint b = fp();
  EXPECT_EQ(b.bytes, a.bytes);
  EXPECT_NE(b.hash, a.hash);
  EXPECT_EQ(b.rig_hash, a.rig_hash);
}

TEST_F(Fingerprint, SwappedFramesChangeIt) {
  const SessionFingerprint a = fp();
  put("left/000000.png", "BBBB");
  put("right/000000.png", "AAAA");
  EXPECT_NE(fp().hash, a.hash);
}

TEST_F(Fingerprint, OtherFilesDoNotCount) {
  const SessionFingerprint a = fp();
  put("truth.csv", "t");
  put("notes.txt", "n");
  EXPECT_EQ(fp().hash, a.hash);
  put("zones.yml", "z");
  EXPECT_NE(fp().hash, a.hash);
}

TEST(ContentHash, KnownValues) {
  // XXH3-64 of "" is 2d06800538d394c2 (xxHash's published test vector).
  EXPECT_EQ(content_hash_hex(""), "2d06800538d394c2");
  EXPECT_NE(content_hash_hex("a"), content_hash_hex("b"));
}

}  // namespace
}  // namespace gazeflow
