// The scenarios that existed before facial expressions render, for seed 1, exactly the pixels
// they rendered before (hashes recorded at commit 4163227, before expressions were added):
// their random streams and their rigid mesh are untouched. `talking` with the expressions
// off renders `driving`'s pixels. The lids follow the eyes since; with that off (and the default
// eyes) the eyes render as they did.
#include <cstdint>
#include <cstdio>

#include <gtest/gtest.h>

#include "host/sim/face_photo.h"
#include "host/sim/simulator.h"

namespace gazeflow {
namespace {

// FNV-1a 64 over the 8-bit pixels, row by row.
uint64_t fnv1a(const cv::Mat& img, uint64_t h) {
  for (int y = 0; y < img.rows; ++y) {
    const uint8_t* p = img.ptr<uint8_t>(y);
    for (int x = 0; x < img.cols; ++x) {
      h ^= p[x];
      h *= 1099511628211ull;
    }
  }
  return h;
}

struct Reference {
  const char* scenario;
  int frame;
  uint64_t procedural, photo;  // hash of left then right, procedural face / astronaut photo
};

// Recorded with 696x520 cameras (f = 700 px), every other option at its default. The frames
// after 1.2 s depend on every draw from the scenario's random stream (sway phases, glances,
// blinks), so one extra draw changes them. Bit-exact for this toolchain and CPU (the build
// uses -march=native): on another one, record them again at that commit.
const Reference kReferences[] = {
    {"yaw_sweep", 0, 0x917c461b84db8348ull, 0x56ac5f14cf45408full},
    {"yaw_sweep", 97, 0x363dcbeea07c8b5bull, 0x0775306ead9d4a0aull},
    {"yaw_sweep", 251, 0x4ab277563c040da6ull, 0xfe05fdcd23eba580ull},
    {"pitch_roll", 97, 0xf1edd08ed0b52016ull, 0xd5ba36983fd5ec96ull},
    {"pitch_roll", 251, 0x8357b668adea1014ull, 0x5e2a52e4c4975fa0ull},
    {"driving", 0, 0xe5f6863ea864179aull, 0x23bc4fb3debb5db4ull},
    {"driving", 97, 0x0a9ffa36e729ab33ull, 0x5bd41a45e68458ccull},
    {"driving", 251, 0x2be46f4c50901c37ull, 0xf7b10079b9afa3f2ull},
    {"driving", 700, 0x883b1baee0e77148ull, 0x9a4cb4d63aeb705eull},
    {"night", 0, 0x865842b9e96d6f11ull, 0xc285027a78b503d8ull},
    {"night", 97, 0x0d2a574825d34b1cull, 0x8549c050faf06581ull},
    {"night", 251, 0x01bd7d9c92c66898ull, 0xb935d91e19a37ef9ull},
    {"night", 700, 0x614c0e440dd414f6ull, 0xae90ccb152123904ull},
    {"fast", 97, 0x9bbedcc03528e721ull, 0x6a2ca9d93cb5e20full},
    {"fast", 251, 0xc7a0841d4d3a928aull, 0xd42d8fe747b9c717ull},
};

void expect_unchanged(bool photo) {
  std::unique_ptr<Simulator> sim;
  for (const Reference& ref : kReferences) {
    if (!sim || sim->options().scenario != ref.scenario) {
      SimOptions o;
      o.scenario = ref.scenario;
      o.width = 696;
      o.height = 520;
      o.focal_px = 700;
      o.face_photo = photo ? "" : "procedural";
      o.lids_follow_eyes = false;
      ASSERT_TRUE(Simulator::Create(o, &sim).ok());
      ASSERT_EQ(sim->head().photo_textured(), photo);
    }
    cv::Mat l, r;
    sim->render(ref.frame, &l, &r, nullptr);
    const uint64_t h = fnv1a(r, fnv1a(l, 1469598103934665603ull));
    EXPECT_EQ(h, photo ? ref.photo : ref.procedural)
        << ref.scenario << " frame " << ref.frame
        << cv::format(": 0x%016llx", static_cast<unsigned long long>(h));
  }
}

TEST(SimUnchangedScenarios, ProceduralFaceRendersThePixelsOfBeforeExpressions) {
  expect_unchanged(false);
}

TEST(SimUnchangedScenarios, PhotoFaceRendersThePixelsOfBeforeExpressions) {
  if (find_face_photo().empty()) GTEST_FAIL() << "python3-skimage's astronaut.png is not installed";
  expect_unchanged(true);
}

TEST(SimUnchangedScenarios, TalkingWithExpressionsOffRendersDrivingsPixels) {
  // `talking` is `driving` plus the face: with the scale at 0 the two sessions are the same
  // pixels, and with expressions on they differ where the mouth is open.
  SimOptions o;
  o.width = 696;
  o.height = 520;
  o.focal_px = 700;
  o.scenario = "driving";
  std::unique_ptr<Simulator> drive, off, on;
  ASSERT_TRUE(Simulator::Create(o, &drive).ok());
  o.scenario = "talking";
  o.expressions = 0;
  ASSERT_TRUE(Simulator::Create(o, &off).ok());
  o.expressions = 1;
  ASSERT_TRUE(Simulator::Create(o, &on).ok());
  int open_frames = 0;
  for (int f = 40; f < 400 && open_frames < 3; ++f) {
    if (on->state(f).expression.jaw_open < 0.4) continue;
    ++open_frames;
    cv::Mat ld, rd, lo, ro, l1, r1;
    drive->render(f, &ld, &rd, nullptr);
    off->render(f, &lo, &ro, nullptr);
    on->render(f, &l1, &r1, nullptr);
    EXPECT_EQ(cv::norm(ld, lo, cv::NORM_INF), 0) << f;
    EXPECT_EQ(cv::norm(rd, ro, cv::NORM_INF), 0) << f;
    EXPECT_GT(cv::norm(rd, r1, cv::NORM_L1), 2000) << f;
  }
  EXPECT_EQ(open_frames, 3);
}

}  // namespace
}  // namespace gazeflow
