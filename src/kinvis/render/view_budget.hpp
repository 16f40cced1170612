#pragma once
// Sec. VIII's zoom-aware budget: when the view shows only part of the shape, particles outside
// it are removed first (density control's removal weight) and respawned inside it (the spawn
// weight), so the whole budget is spent on what is visible. "Inside" is the view frustum and, when
// the depth of the drawn surface is known, in front of it: zoomed in on a sphere, its far side
// is in the frustum but hidden. Shared by `view` and `render`.
#include <memory>
#include <vector>

#include "kinvis/particles/particle_set.hpp"
#include "kinvis/particles/simulation.hpp"
#include "kinvis/render/camera.hpp"

namespace kinvis {

/// The depth buffer of a drawn frame: window depths in [0, 1], rows bottom-up (GL order).
struct DepthMap {
  int width = 0, height = 0;
  std::vector<float> depth;
};

/// Reads the depth of the bound read framebuffer (the window, or the batch FBO). Needs GL.
std::shared_ptr<const DepthMap> readDepth(int width, int height);

/// The region a camera sees.
class ViewRegion {
 public:
  /// margin: fraction of the half-width and half-height added on each side. depth (may be null):
  /// points more than `tolerance` world units behind the drawn depth are hidden.
  explicit ViewRegion(const CameraView& view, float margin = 0.05f,
                      std::shared_ptr<const DepthMap> depth = nullptr, float tolerance = 0);
  /// Whether world point p is inside the frustum (between near and far) and not hidden.
  bool contains(const Vec3f& p) const;

 private:
  Mat4f clipFromWorld_;
  float scale_, near_, far_, tolerance_;
  std::shared_ptr<const DepthMap> depth_;
};

/// Removal weight of a particle outside the view, against 1 inside (Sec. IV-D visibility factor).
inline constexpr float kOutsideRemovalWeight = 30.0f;

/// Turns the zoom-aware budget on for `region` (spawns only inside, removal 30x outside), or off
/// when region is null. Call between steps, never while sim.step() runs on another thread.
void setViewBudget(Simulation& sim, const ViewRegion* region);

/// The region setViewBudget uses for a view: 5% margin, hidden beyond 1% of the scene diagonal
/// behind the drawn depth (if any).
ViewRegion budgetRegion(const CameraView& view, float sceneDiagonal,
                        std::shared_ptr<const DepthMap> depth);

/// Fraction of the particles inside the region, in [0, 1] (0 for no particles).
double fractionInView(const ParticleSet& particles, const ViewRegion& region);

}  // namespace kinvis
