#include "kinvis/render/view_budget.hpp"

#include <epoxy/gl.h>

#include <algorithm>
#include <cmath>

namespace kinvis {

std::shared_ptr<const DepthMap> readDepth(int width, int height) {
  auto map = std::make_shared<DepthMap>();
  map->width = width;
  map->height = height;
  map->depth.resize(size_t(width) * size_t(height));
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, width, height, GL_DEPTH_COMPONENT, GL_FLOAT, map->depth.data());
  return map;
}

ViewRegion::ViewRegion(const CameraView& view, float margin, std::shared_ptr<const DepthMap> depth,
                       float tolerance)
    : clipFromWorld_(view.clipFromWorld()),
      scale_(1.0f + margin),
      tolerance_(tolerance),
      depth_(std::move(depth)) {
  // Near and far from the projection (GL conventions): p22 = -(f+n)/(f-n), p23 = -2fn/(f-n).
  const float a = view.clipFromView(2, 2), b = view.clipFromView(2, 3);
  near_ = b / (a - 1.0f);
  far_ = b / (a + 1.0f);
  if (depth_ && (depth_->width <= 0 || depth_->height <= 0)) depth_.reset();
}

bool ViewRegion::contains(const Vec3f& p) const {
  const Vec4f c = clipFromWorld_ * Vec4f(p.x(), p.y(), p.z(), 1.0f);
  if (!(c.w() > 0)) return false;
  const float limit = scale_ * c.w();
  if (!(std::abs(c.x()) <= limit && std::abs(c.y()) <= limit && std::abs(c.z()) <= c.w()))
    return false;
  if (!depth_) return true;
  const float x = c.x() / c.w(), y = c.y() / c.w();
  if (std::abs(x) > 1 || std::abs(y) > 1) return true;  // in the margin: no depth there
  const int px = std::clamp(int((0.5f * x + 0.5f) * float(depth_->width)), 0, depth_->width - 1);
  const int py = std::clamp(int((0.5f * y + 0.5f) * float(depth_->height)), 0, depth_->height - 1);
  const float d = depth_->depth[size_t(py) * size_t(depth_->width) + size_t(px)];
  if (d >= 1.0f) return true;  // nothing drawn there
  // Window depth -> distance along the view axis (c.w is the point's own distance).
  const float zNdc = 2.0f * d - 1.0f;
  const float surface = 2.0f * far_ * near_ / ((far_ + near_) - zNdc * (far_ - near_));
  return c.w() <= surface + tolerance_;
}

void setViewBudget(Simulation& sim, const ViewRegion* region) {
  if (!region) {
    sim.setRemovalWeight({});
    sim.setSpawnWeight({});
    return;
  }
  // The rules call these from parallel loops: they only read the captured region.
  sim.setRemovalWeight(
      [r = *region](const Vec3f& p) { return r.contains(p) ? 1.0f : kOutsideRemovalWeight; });
  sim.setSpawnWeight([r = *region](const Vec3f& p) { return r.contains(p) ? 1.0f : 0.0f; });
}

ViewRegion budgetRegion(const CameraView& view, float sceneDiagonal,
                        std::shared_ptr<const DepthMap> depth) {
  return ViewRegion(view, 0.05f, std::move(depth), 0.01f * sceneDiagonal);
}

double fractionInView(const ParticleSet& particles, const ViewRegion& region) {
  const size_t n = particles.size();
  if (n == 0) return 0;
  size_t inside = 0;
  for (size_t i = 0; i < n; ++i) inside += region.contains(particles.position(i)) ? 1 : 0;
  return double(inside) / double(n);
}

}  // namespace kinvis
