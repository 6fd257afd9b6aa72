// The expression rig moves the chin, lips, mouth corners, cheeks and brows by the stated
// amounts, leaves the skull (nose, eyes, upper forehead, temples, ears, back of the head)
// exactly still, never folds the skin, and reuses its output mesh correctly.
#include <cstdio>
#include <functional>

#include <gtest/gtest.h>

#include "host/sim/expression.h"
#include "host/sim/face_layout.h"
#include "host/sim/head_model.h"

namespace gazeflow {
namespace {

const HeadModel& head() { return *HeadModel::shared("procedural", nullptr); }

Mesh deformed(const Expression& e) {
  Mesh m = head().mesh();
  head().expressions().apply(e, &m);
  return m;
}

// Displacement (deformed - neutral) of the neutral vertex nearest to a landmark.
cv::Vec3d displacement_at(const Mesh& m, const char* landmark) {
  cv::Vec3d p;
  EXPECT_TRUE(head().landmark(landmark, &p)) << landmark;
  const Mesh& n = head().mesh();
  size_t best = 0;
  for (size_t i = 0; i < n.pos.size(); ++i)
    if (cv::norm(cv::Vec3d(n.pos[i]) - p) < cv::norm(cv::Vec3d(n.pos[best]) - p)) best = i;
  EXPECT_LT(cv::norm(cv::Vec3d(n.pos[best]) - p), 1.5) << landmark;
  return cv::Vec3d(m.pos[best]) - cv::Vec3d(n.pos[best]);
}

// Largest displacement over the neutral vertices where `in` holds; *count = how many.
double max_displacement(const Mesh& m, const std::function<bool(const cv::Vec3f&)>& in,
                        int* count = nullptr) {
  const Mesh& n = head().mesh();
  double worst = 0;
  int c = 0;
  for (size_t i = 0; i < n.pos.size(); ++i) {
    if (!in(n.pos[i])) continue;
    ++c;
    worst = std::max(worst, cv::norm(cv::Vec3d(m.pos[i]) - cv::Vec3d(n.pos[i])));
  }
  if (count) *count = c;
  return worst;
}

double side_deg(const cv::Vec3f& p) { return std::atan2(std::abs(p[0]), -p[2]) * 180 / M_PI; }

TEST(SimExpression, JawOpenMovesChinTwelveMillimetresDownAndBackAndOpensTheLips) {
  const Mesh m = deformed({1, 0, 0});
  const cv::Vec3d chin = displacement_at(m, "chin");
  EXPECT_NEAR(cv::norm(chin), kJawOpenChinMm, 0.3);
  EXPECT_GT(chin[1], 5);  // down
  EXPECT_GT(chin[2], 5);  // back, round the hinge
  EXPECT_NEAR(chin[0], 0, 1e-4);
  // The lips part: the lower lip goes with the jaw, the upper lip stays.
  using namespace face;
  const double lower = max_displacement(m, [](const cv::Vec3f& p) {
    return std::abs(p[0]) < 3 && std::abs(p[1] - (kMouthY + 6)) < 1 && p[2] < -60;
  });
  const double upper = max_displacement(m, [](const cv::Vec3f& p) {
    return std::abs(p[0]) < 3 && std::abs(p[1] - (kMouthY - 6)) < 1 && p[2] < -60;
  });
  EXPECT_GT(lower, 8);
  EXPECT_EQ(upper, 0.0);
  // Nothing moves much more than the chin does.
  EXPECT_LT(max_displacement(m, [](const cv::Vec3f&) { return true; }), kJawOpenChinMm + 1);
}

TEST(SimExpression, SmileMovesMouthCornersFiveMillimetresUpAndOutAndCheeksUp) {
  const Mesh m = deformed({0, 1, 0});
  for (const char* name : {"mouth_left", "mouth_right"}) {
    const cv::Vec3d d = displacement_at(m, name);
    EXPECT_NEAR(cv::norm(d), kSmileCornerMm, 0.25) << name;
    EXPECT_LT(d[1], -2.5) << name;  // up
    cv::Vec3d p;
    head().landmark(name, &p);
    EXPECT_GT(d[0] * p[0], 2.5 * std::abs(p[0])) << name;  // outwards, away from x = 0
  }
  for (const char* name : {"cheek_left", "cheek_right"}) {
    const cv::Vec3d d = displacement_at(m, name);
    EXPECT_GE(cv::norm(d), 2.0) << name;
    EXPECT_LE(cv::norm(d), 3.0) << name;
    EXPECT_LT(d[1], -1.8) << name;
  }
}

TEST(SimExpression, BrowRaiseLiftsBrowsSixMillimetresFadingBelowTheHairline) {
  const Mesh m = deformed({0, 0, 1});
  for (const char* name : {"brow_left", "brow_right"}) {
    const cv::Vec3d d = displacement_at(m, name);
    EXPECT_NEAR(cv::norm(d), kBrowRaiseMm, 0.1) << name;
    EXPECT_LT(d[1], -5) << name;  // up, along the brow ridge's slope
  }
  // The lower forehead goes along; towards the hairline less and less, above it nothing.
  const double mid = max_displacement(m, [](const cv::Vec3f& p) {
    return std::abs(p[0]) < 3 && std::abs(p[1] + 40) < 1 && p[2] < -60;
  });
  const double high = max_displacement(m, [](const cv::Vec3f& p) {
    return std::abs(p[0]) < 3 && std::abs(p[1] + 52) < 1 && p[2] < -60;
  });
  EXPECT_GT(mid, 3.5);
  EXPECT_LT(high, mid);
  EXPECT_GT(high, 0.2);
  EXPECT_EQ(cv::norm(displacement_at(m, "forehead")), 0.0);
}

TEST(SimExpression, SkullStaysExactlyStillUnderEveryExpressionAtTwiceTheAmplitude) {
  using namespace face;
  const struct {
    const char* name;
    std::function<bool(const cv::Vec3f&)> in;
  } rigid[] = {
      {"nose (bridge to tip)",
       [](const cv::Vec3f& p) {
         return std::abs(p[0]) < 18 && p[1] > -17 && p[1] < 29 && p[2] < -60;
       }},
      {"eyes and eye corners",
       [](const cv::Vec3f& p) {
         return std::abs(std::abs(p[0]) - kEyeX) < 16 && p[1] > -17 && p[1] < -3 && p[2] < -60;
       }},
      {"upper forehead and scalp", [](const cv::Vec3f& p) { return p[1] < -60; }},
      {"temples",
       [](const cv::Vec3f& p) {
         return std::abs(p[0]) > 56 && p[1] > -50 && p[1] < -3 && p[2] < 0;
       }},
      {"ears", [](const cv::Vec3f& p) { return side_deg(p) > 85 && std::abs(p[1]) < 45; }},
      {"back of the head (behind the jaw hinge)", [](const cv::Vec3f& p) { return p[2] > -8; }},
  };
  const Expression cases[] = {{2, 0, 0}, {0, 2, 0}, {0, 0, 2}, {2, 2, 2}};
  for (const Expression& e : cases) {
    const Mesh m = deformed(e);
    for (const auto& r : rigid) {
      int count = 0;
      EXPECT_EQ(max_displacement(m, r.in, &count), 0.0)
          << r.name << " at jaw " << e.jaw_open << " smile " << e.smile << " brow " << e.brow_raise;
      EXPECT_GT(count, 100) << r.name;  // the region holds vertices: the check means something
    }
  }
  for (const char* name : {"nose_tip", "nose_bridge", "eye_right_outer", "eye_right_inner",
                           "eye_left_inner", "eye_left_outer", "forehead", "ear_left", "ear_right"})
    EXPECT_EQ(cv::norm(displacement_at(deformed({2, 2, 2}), name)), 0.0) << name;
}

// Smallest deformed / neutral triangle area ratio under `e`; *folded = triangles turned over.
double min_area_ratio(const Expression& e, int* folded) {
  const Mesh& n = head().mesh();
  const Mesh m = deformed(e);
  double worst = 1e9;
  *folded = 0;
  for (const auto& t : n.tris) {
    const cv::Vec3d a(n.pos[t[0]]), b(n.pos[t[1]]), c(n.pos[t[2]]);
    const cv::Vec3d A(m.pos[t[0]]), B(m.pos[t[1]]), C(m.pos[t[2]]);
    const cv::Vec3d f0 = (b - a).cross(c - a), f1 = (B - A).cross(C - A);
    if (cv::norm(f0) < 1e-9) continue;  // degenerate at the poles
    *folded += f0.dot(f1) <= 0;
    worst = std::min(worst, cv::norm(f1) / cv::norm(f0));
  }
  return worst;
}

TEST(SimExpression, SkinNeverFoldsAndSqueezesAtMostTwofold) {
  // Nominal amplitudes keep every triangle at half its area or more; the largest scale of
  // the --expressions knob (2) squeezes harder but still turns no triangle over.
  for (double scale : {1.0, 2.0})
    for (const Expression& e : {Expression{scale, 0, 0}, Expression{0, scale, 0},
                                Expression{0, 0, scale}, Expression{scale, scale, scale}}) {
      int folded = 0;
      const double ratio = min_area_ratio(e, &folded);
      std::printf("jaw %.0f smile %.0f brow %.0f: smallest area ratio %.3f\n", e.jaw_open, e.smile,
                  e.brow_raise, ratio);
      EXPECT_EQ(folded, 0) << e.jaw_open << " " << e.smile << " " << e.brow_raise;
      EXPECT_GT(ratio, scale == 1 ? 0.5 : 0.15)
          << e.jaw_open << " " << e.smile << " " << e.brow_raise;
    }
}

TEST(SimExpression, NeutralIsTheNeutralMeshAndTheOutputCanBeReused) {
  const Mesh& n = head().mesh();
  const Mesh z = deformed({});
  ASSERT_EQ(z.pos.size(), n.pos.size());
  double normal_err = 0;
  for (size_t i = 0; i < n.pos.size(); ++i) {
    ASSERT_EQ(z.pos[i], n.pos[i]) << i;
    ASSERT_EQ(z.uv[i], n.uv[i]) << i;
    normal_err = std::max(normal_err, cv::norm(cv::Vec3d(z.normal[i]) - cv::Vec3d(n.normal[i])));
  }
  EXPECT_LT(normal_err, 1e-5);  // the same sums in another order
  EXPECT_EQ(z.tris, n.tris);

  // A buffer that held another expression gives the same mesh as a fresh copy.
  Mesh reused = head().mesh();
  head().expressions().apply({0.9, 0.3, 1.0}, &reused);
  head().expressions().apply({0.2, 0.7, 0.1}, &reused);
  const Mesh fresh = deformed({0.2, 0.7, 0.1});
  EXPECT_EQ(reused.pos, fresh.pos);
  EXPECT_EQ(reused.normal, fresh.normal);
  EXPECT_EQ(reused.uv, n.uv);  // texture coordinates ride with the vertices
  EXPECT_GT(head().expressions().moving_vertices(), 5000u);
  EXPECT_LT(head().expressions().moving_vertices(), n.pos.size() / 2);
}

TEST(SimExpression, PrintsTheLargestDisplacementPerRegion) {
  // The table docs/simulator.md quotes; the bounds only catch a region that stopped moving.
  using namespace face;
  const struct {
    const char* name;
    Expression e;
    std::function<bool(const cv::Vec3f&)> in;
    double at_least;
  } rows[] = {
      {"jaw: chin (y > 75)",
       {1, 0, 0},
       [](const cv::Vec3f& p) { return p[1] > 75 && p[2] < -40; },
       11},
      {"jaw: lower lip",
       {1, 0, 0},
       [](const cv::Vec3f& p) {
         return std::abs(p[0]) < 20 && p[1] > 52 && p[1] < 60 && p[2] < -60;
       },
       8},
      {"jaw: jaw sides (|x| > 45)",
       {1, 0, 0},
       [](const cv::Vec3f& p) { return std::abs(p[0]) > 45 && p[1] > 40 && p[2] < -20; },
       3},
      {"smile: mouth corners",
       {0, 1, 0},
       [](const cv::Vec3f& p) {
         return std::hypot(std::abs(p[0]) - kMouthCornerX, p[1] - kMouthY) < 4 && p[2] < -60;
       },
       4.5},
      {"smile: cheeks",
       {0, 1, 0},
       [](const cv::Vec3f& p) {
         return std::hypot(std::abs(p[0]) - kCheekX, p[1] - kCheekY) < 8 && p[2] < -60;
       },
       2},
      {"brow: brows",
       {0, 0, 1},
       [](const cv::Vec3f& p) {
         return std::abs(std::abs(p[0]) - kBrowX) < 12 && std::abs(p[1] - kBrowY) < 4 && p[2] < -60;
       },
       5.5},
      {"brow: lower forehead (-50 < y < -34)",
       {0, 0, 1},
       [](const cv::Vec3f& p) {
         return std::abs(p[0]) < 30 && p[1] > -50 && p[1] < -34 && p[2] < -60;
       },
       3},
  };
  for (const auto& r : rows) {
    const double d = max_displacement(deformed(r.e), r.in);
    std::printf("%-40s %5.2f mm\n", r.name, d);
    EXPECT_GE(d, r.at_least) << r.name;
  }
}

}  // namespace
}  // namespace gazeflow
