// Rendered expressions: the rigid eyes and nose render exactly the pixels of the neutral face
// while the mouth and brows change, and the skin texture travels with the deformed vertices
// (the brows' dark band moves up as the brow vertices do).
#include <cstdio>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "host/sim/face_layout.h"
#include "host/sim/rasterizer.h"
#include "host/sim/shading.h"
#include "host/sim/sim_rig.h"
#include "host/sim/simulator.h"

namespace gazeflow {
namespace {

class SimExpressionRender : public ::testing::Test {
 protected:
  void SetUp() override {
    SimOptions o;
    o.scenario = "talking";
    o.face_photo = "procedural";  // skin texture everywhere, no photo seams
    o.noise = 0;
    ASSERT_TRUE(Simulator::Create(o, &sim_).ok());
    neutral_ = sim_->state(0);  // frontal and neutral
    ASSERT_TRUE(neutral_.expression.neutral());
  }

  cv::Mat render(const Expression& e) {
    SceneState s = neutral_;
    s.expression = e;
    cv::Mat r;
    sim_->render_state(s, 1, nullptr, &r);
    return r;
  }

  // Right-camera pixel of a head-frame point of the (frontal) neutral pose.
  cv::Point2d pixel(double x, double y) const {
    const cv::Vec3d X = sim_->head().front_point(x, y) + neutral_.head_t;
    const cv::Matx33d K = sim_->rig().right.K;
    return {K(0, 0) * X[0] / X[2] + K(0, 2), K(1, 1) * X[1] / X[2] + K(1, 2)};
  }
  // Image box spanning head-frame [x0, x1] x [y0, y1] on the face.
  cv::Rect box(double x0, double x1, double y0, double y1) const {
    const cv::Point2d a = pixel(x0, y0), b = pixel(x1, y1);
    return cv::Rect(cv::Point(cvRound(a.x), cvRound(a.y)), cv::Point(cvRound(b.x), cvRound(b.y)));
  }

  std::unique_ptr<Simulator> sim_;
  SceneState neutral_;
};

TEST_F(SimExpressionRender, RigidEyesAndNoseRenderTheSamePixelsWhileTheMouthChanges) {
  using namespace face;
  const cv::Mat n = render({}), e = render({1, 1, 1});
  // Eye apertures with their lids, and the nose from its bridge to just above the tip.
  for (const cv::Rect& r : {box(-kEyeX - 11, -kEyeX + 11, -14, -6),
                            box(kEyeX - 11, kEyeX + 11, -14, -6), box(-6, 6, -8, 18)}) {
    ASSERT_GT(r.area(), 100);
    EXPECT_EQ(cv::norm(n(r), e(r), cv::NORM_INF), 0) << r;
  }
  const cv::Rect mouth = box(-25, 25, 40, 75), brows = box(-40, 40, -40, -20);
  EXPECT_GT(cv::norm(n(mouth), e(mouth), cv::NORM_L1) / mouth.area(), 3.0);
  EXPECT_GT(cv::norm(n(brows), e(brows), cv::NORM_L1) / brows.area(), 2.0);
}

// Renders `mesh` of the procedural head 650 mm in front of the right camera under ambient
// light only, so the image is the texture as the mesh carries it, without any shading.
cv::Mat albedo_image(const HeadModel& head, const Mesh& mesh, const SimCamera& cam) {
  const cv::Vec3d t(0, 0, 650);
  VisBuffer vis;
  vis.reset(cv::Rect(0, 0, cam.width, cam.height));
  ProjectedMesh pm;
  project_mesh(mesh, cam.R, cam.R * t + cam.t, cam, &pm);
  rasterize(mesh, pm, kObjHead, &vis);
  ShadeObject obj;
  obj.mesh = &mesh;
  obj.albedo = &head.albedo();
  obj.t = t;
  obj.specular = 0;
  std::vector<const ShadeObject*> objects(kObjHead + 1, nullptr);
  objects[kObjHead] = &obj;
  Lights ambient;
  ambient.ir = 0;
  ambient.sun = 0;
  ambient.ambient = 100;
  cv::Mat out;
  const cv::Mat black = cv::Mat::zeros(cam.height, cam.width, CV_32F);
  shade(vis, objects, ambient, cam.center_in_right(), black, &out);
  return out;
}

TEST(SimExpressionTexture, TheBrowsTextureBandMovesUpWithTheBrowVertices) {
  // The procedural face's brows are a dark band of the texture centred at y = kBrowY. Under
  // a brow raise its darkest row moves up by as much as the brow vertices do in the image.
  using namespace face;
  const auto head = HeadModel::shared("procedural", nullptr);
  const SimCamera cam = SimCamera::right_of(make_sim_rig(SimOptions()));
  Mesh raised = head->mesh();
  head->expressions().apply({0, 0, 1}, &raised);
  const cv::Mat a = albedo_image(*head, head->mesh(), cam), b = albedo_image(*head, raised, cam);
  auto v_of = [&](const cv::Vec3f& p) {
    return cam.fy * (p[1] + cam.t[1]) / (p[2] + 650 + cam.t[2]) + cam.cy;
  };
  for (const char* name : {"brow_left", "brow_right"}) {
    cv::Vec3d brow;
    ASSERT_TRUE(head->landmark(name, &brow));
    // The brow's vertex and its image motion.
    size_t k = 0;
    for (size_t i = 0; i < raised.pos.size(); ++i)
      if (cv::norm(cv::Vec3d(head->mesh().pos[i]) - brow) <
          cv::norm(cv::Vec3d(head->mesh().pos[k]) - brow))
        k = i;
    const double predicted = v_of(raised.pos[k]) - v_of(head->mesh().pos[k]);
    // Darkest row of an 8 mm wide column strip over the brow, in both renders.
    const int u = cvRound(cam.fx * brow[0] / (brow[2] + 650) + cam.cx);
    const int v = cvRound(v_of(cv::Vec3f(brow)));
    auto darkest = [&](const cv::Mat& img) {
      const cv::Rect r(u - 7, v - 30, 15, 46);
      cv::Mat rows;
      cv::reduce(img(r), rows, 1, cv::REDUCE_AVG, CV_64F);
      cv::Point lo;
      cv::minMaxLoc(rows, nullptr, nullptr, &lo, nullptr);
      return r.y + lo.y;
    };
    const int before = darkest(a), after = darkest(b);
    std::printf("%s: texture band moved %d px, the vertex %.1f px\n", name, after - before,
                predicted);
    EXPECT_NEAR(before, v, 2) << name << ": the band sits on the brow";
    EXPECT_LT(predicted, -10) << name;  // 6 mm at 650 mm is about 12 px
    EXPECT_NEAR(after - before, predicted, 1.5) << name;
  }
}

}  // namespace
}  // namespace gazeflow
