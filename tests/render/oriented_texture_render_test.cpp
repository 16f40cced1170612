// The oriented texture on the rendered surface (Sec. VIII, Fig. 17): it is fixed to the surface
// (the same surface points get the same modulation from two camera positions), its strokes on
// screen follow the projected principal direction chosen, and the shading stays underneath.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

#include "kinvis/bake/oriented_texture.hpp"
#include "kinvis/data/builtin_meshes.hpp"
#include "kinvis/mesh/topology.hpp"
#include "kinvis/render/scene_renderer.hpp"
#include "kinvis/render/surface_texture_gl.hpp"
#include "render/render_test_util.hpp"

namespace kinvis {
namespace {

constexpr int kW = 640, kH = 640;

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Luminance of an image at a sub-pixel position (pixel centres at x + 0.5), bilinear.
double lumAt(const Image& image, float x, float y) {
  const float fx = x - 0.5f, fy = y - 0.5f;
  const int x0 = int(std::floor(fx)), y0 = int(std::floor(fy));
  const float ax = fx - x0, ay = fy - y0;
  auto at = [&](int i, int j) { return double(image.at(i, j).mean()); };
  return (1 - ay) * ((1 - ax) * at(x0, y0) + ax * at(x0 + 1, y0)) +
         ay * ((1 - ax) * at(x0, y0 + 1) + ax * at(x0 + 1, y0 + 1));
}

// The bound framebuffer's depth, window depth in [0, 1], row 0 = top (as Image).
std::vector<float> readDepthTopDown(int w, int h) {
  std::vector<float> raw(size_t(w) * h), out(raw.size());
  glFinish();
  glReadPixels(0, 0, w, h, GL_DEPTH_COMPONENT, GL_FLOAT, raw.data());
  for (int y = 0; y < h; ++y) std::copy_n(&raw[size_t(h - 1 - y) * w], w, &out[size_t(y) * w]);
  return out;
}

class OrientedTextureRender : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    mesh_ = new TriMesh(makeBuiltinMesh(parseBuiltinSpec("builtin:torus?n=96")));
    AtlasOptions options;
    options.size = 512;  // about two pixels per texel at 640 x 640: magnified, mip level 0
    atlas_ = new SurfaceAtlas(buildAtlas(*mesh_, MeshTopology::build(*mesh_), options));
    atlasMesh_ = new AtlasMesh(makeAtlasMesh(*mesh_, *atlas_));
    curvature_ = new VertexCurvature(computeCurvature(*mesh_));
    SceneContent content;
    content.atlasMesh = atlasMesh_;
    renderer_ = new OffscreenRenderer(kW, kH, content);
  }
  static void TearDownTestSuite() {
    delete renderer_;
    delete curvature_;
    delete atlasMesh_;
    delete atlas_;
    delete mesh_;
  }
  // Renders with `texture` (0 = none), no specular light, so the texture scales the colour exactly.
  static Image render(const CameraView& view, GLuint texture) {
    SceneSettings s;
    s.surface.specular = 0;
    SurfaceOrientedTexture oriented{texture, 1.0f};
    if (texture) s.surfaceTexture = &oriented;
    Image image;
    renderer_->render(view, s, {}, mesh_->bounds().diagonal(), image);
    return image;
  }
  static TriMesh* mesh_;
  static SurfaceAtlas* atlas_;
  static AtlasMesh* atlasMesh_;
  static VertexCurvature* curvature_;
  static OffscreenRenderer* renderer_;
};
TriMesh* OrientedTextureRender::mesh_ = nullptr;
SurfaceAtlas* OrientedTextureRender::atlas_ = nullptr;
AtlasMesh* OrientedTextureRender::atlasMesh_ = nullptr;
VertexCurvature* OrientedTextureRender::curvature_ = nullptr;
OffscreenRenderer* OrientedTextureRender::renderer_ = nullptr;

// Per visible vertex: the textured / untextured luminance ratio seen by `view` (NaN where hidden,
// off screen or seen at a grazing angle).
std::vector<double> modulationAtVertices(const AtlasMesh& mesh, const CameraView& view,
                                         const Image& textured, const Image& plain,
                                         const std::vector<float>& depth) {
  std::vector<double> out(mesh.positions.size(), NAN);
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    const Vec3f p = mesh.positions[v];
    const Vec3f toEye = (view.eye - p).normalized();
    if (std::abs(mesh.normals[v].dot(toEye)) < 0.5f) continue;
    const Vec2f px = test::project(view, p);
    if (px.x() < 3 || px.y() < 3 || px.x() > kW - 3 || px.y() > kH - 3) continue;
    const Vec4f clip = view.clipFromWorld() * Vec4f(p.x(), p.y(), p.z(), 1);
    const float windowDepth = 0.5f * clip.z() / clip.w() + 0.5f;
    if (std::abs(depth[size_t(px.y()) * kW + size_t(px.x())] - windowDepth) > 1e-3f)
      continue;  // hidden
    const double lit = lumAt(plain, px.x(), px.y());
    if (lit < 0.15) continue;  // too dark for a stable ratio
    out[v] = lumAt(textured, px.x(), px.y()) / lit;
  }
  return out;
}

TEST_F(OrientedTextureRender, TheTextureIsFixedToTheSurfaceUnderACameraChange) {
  OrientedTextureOptions o;
  o.field = 2;
  const std::vector<uint8_t> image = makeOrientedTexture(*mesh_, *atlas_, *curvature_, o);
  const SurfaceTextureGl gl(image, atlas_->size);
  Camera a, b;
  a.up = b.up = Vec3f(0, 0, 1);
  a.azimuthDeg = 20, a.elevationDeg = 40;
  b.azimuthDeg = 75, b.elevationDeg = 60;
  a.fitToBox(mesh_->bounds(), 1), b.fitToBox(mesh_->bounds(), 1);
  std::vector<std::vector<double>> ratio;
  for (const Camera& c : {a, b}) {
    const CameraView view = c.view(kW, kH);
    const Image plain = render(view, 0);
    const std::vector<float> depth = readDepthTopDown(kW, kH);
    const Image textured = render(view, gl.id());
    ratio.push_back(modulationAtVertices(*atlasMesh_, view, textured, plain, depth));
  }
  // Compare the same surface points, and (as a control) points paired with a neighbour 37 apart.
  std::vector<double> same, shuffled, expected;
  const size_t n = ratio[0].size();
  for (size_t v = 0; v < n; ++v) {
    if (std::isnan(ratio[0][v]) || std::isnan(ratio[1][v])) continue;
    same.push_back(std::abs(ratio[0][v] - ratio[1][v]));
    const size_t w = (v + 37) % n;
    if (!std::isnan(ratio[1][w])) shuffled.push_back(std::abs(ratio[0][v] - ratio[1][w]));
    // The shader's modulation 0.35 + 1.3 t of the texel under the vertex (bilinear, GL centres).
    const Vec2f uv = atlasMesh_->uv[v] * float(atlas_->size) - Vec2f(0.5f, 0.5f);
    const int i = std::clamp(int(std::floor(uv.x())), 0, atlas_->size - 2),
              j = std::clamp(int(std::floor(uv.y())), 0, atlas_->size - 2);
    const float fx = std::clamp(uv.x() - i, 0.f, 1.f), fy = std::clamp(uv.y() - j, 0.f, 1.f);
    auto t = [&](int x, int y) { return image[size_t(y) * atlas_->size + x] / 255.0; };
    const double texel = (1 - fy) * ((1 - fx) * t(i, j) + fx * t(i + 1, j)) +
                         fy * ((1 - fx) * t(i, j + 1) + fx * t(i + 1, j + 1));
    expected.push_back(std::abs(ratio[0][v] - (0.35 + 1.3 * texel)));
  }
  ASSERT_GT(same.size(), 300u);
  std::printf(
      "modulation at %zu surface points seen from both cameras: median |A - B| %.3f (other points: "
      "%.3f), "
      "median |A - texture| %.3f\n",
      same.size(), median(same), median(shuffled), median(expected));
  EXPECT_LT(median(same), 0.04);
  EXPECT_GT(median(shuffled), 3 * median(same));  // the texture does vary over the surface
  EXPECT_LT(median(expected), 0.05);
}

// Stroke direction on screen around pixel (cx, cy): the minor eigenvector of the structure tensor
// of the modulation (textured / plain luminance) over a window of radius r.
Vec2d screenStroke(const Image& textured, const Image& plain, int cx, int cy, int r) {
  double sxx = 0, sxy = 0, syy = 0;
  auto m = [&](int x, int y) {
    return textured.at(x, y).mean() / std::max(0.05f, plain.at(x, y).mean());
  };
  for (int y = cy - r; y <= cy + r; ++y)
    for (int x = cx - r; x <= cx + r; ++x) {
      const double gx = 0.5 * (m(x + 1, y) - m(x - 1, y)), gy = 0.5 * (m(x, y + 1) - m(x, y - 1));
      sxx += gx * gx, sxy += gx * gy, syy += gy * gy;
    }
  const double theta = 0.5 * std::atan2(2 * sxy, sxx - syy) + std::numbers::pi / 2;
  return Vec2d(std::cos(theta), std::sin(theta));
}

double lineAngle(const Vec2d& a, const Vec2d& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) * 180 /
         std::numbers::pi;
}

TEST_F(OrientedTextureRender, RenderedStrokesFollowTheProjectedPrincipalDirection) {
  // Looking at the outer equator point (1.4, 0, 0) from +x: d1 runs around the tube (z, vertical
  // on screen), d2 around the axis (y, horizontal). The window (81 px) stays inside the tube.
  Camera c;
  c.lookAt(Vec3f(7.4f, 0, 0), Vec3f(1.4f, 0, 0), Vec3f(0, 0, 1));  // about 2 pixels per texel
  const CameraView view = c.view(kW, kH);
  const Vec3d p(1.4, 0, 0);
  const TorusCurvature exact = torusCurvatureAt(p, 1.0, 0.4);
  const Image plain = render(view, 0);
  for (const OrientedTextureStyle style :
       {OrientedTextureStyle::Lic, OrientedTextureStyle::Hatch}) {
    Vec2d strokes[2];
    for (int field : {1, 2}) {
      OrientedTextureOptions o;
      o.style = style;
      o.field = field;
      o.density = style == OrientedTextureStyle::Lic ? 0.5f : 0.3f;
      o.strokeLength = 0.2f, o.strokeWidth = 0.015f;  // about 20 and 1.5 texels of the 512^2 atlas
      const SurfaceTextureGl gl(makeOrientedTexture(*mesh_, *atlas_, *curvature_, o), atlas_->size);
      const Image textured = render(view, gl.id());
      strokes[field - 1] = screenStroke(textured, plain, kW / 2, kH / 2, 40);
      const Vec3d d = field == 1 ? exact.dir1 : exact.dir2;
      const Vec2f a = test::project(view, p.cast<float>()),
                  b = test::project(view, (p + 0.05 * d).cast<float>());
      const double error = lineAngle(strokes[field - 1], (b - a).cast<double>());
      std::printf("%s pcd%d: rendered strokes %.1f deg from the projected field\n",
                  style == OrientedTextureStyle::Lic ? "lic" : "hatch", field, error);
      EXPECT_LT(error, 12.0);
    }
    EXPECT_GT(lineAngle(strokes[0], strokes[1]), 70.0);
  }
}

TEST_F(OrientedTextureRender, ShadingStaysUnderTheTexture) {
  // A grey texture (128 everywhere, t = 0.502) changes nothing: colour *= 0.35 + 1.3 t = 1.003.
  const SurfaceTextureGl grey(std::vector<uint8_t>(size_t(atlas_->size) * atlas_->size, 128),
                              atlas_->size);
  Camera c;
  c.up = Vec3f(0, 0, 1);
  c.fitToBox(mesh_->bounds(), 1);
  const CameraView view = c.view(kW, kH);
  EXPECT_LT(test::differingPixels(render(view, grey.id()), render(view, 0), 2.5f / 255), 20);
}

}  // namespace
}  // namespace kinvis
