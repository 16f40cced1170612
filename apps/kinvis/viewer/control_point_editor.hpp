#pragma once
// The panel's control-point editor over the histogram of a volume's values, shared by the
// rendering TF and the particle TF (PTF) editors: drag a point (right = scalar, up = height in
// [0, 1]), double-click adds one, the selected one can be removed. Each use has its own look, so
// the two editors are told apart at a glance.
#include <cstdint>
#include <string>
#include <vector>

#include "kinvis/volume/particle_tf.hpp"
#include "kinvis/volume/scalar_volume.hpp"

namespace kinvis::app {

/// One control point: an absolute scalar, a height in [0, 1] and the fill colour of its marker.
struct ControlPoint {
  double scalar = 0;
  float height = 0;
  uint32_t fill = 0xffffffffu;  ///< ImGui colour (ABGR)
};

/// How one editor looks.
struct ControlPointLook {
  std::string title;            ///< text above the plot
  uint32_t line = 0xc8ffffffu;  ///< curve colour (ImGui ABGR)
  uint32_t histogram = 0;       ///< histogram bars; 0 = the ImGui default
  uint32_t area = 0;            ///< fill under the curve; 0 = none
  size_t minPoints = 2;         ///< "remove point" is offered above this count
};

/// What one frame of the editor did.
struct ControlPointEdit {
  bool changed = false;   ///< a point moved, was added or was removed
  int added = -1;         ///< index of the point added this frame, or -1
  int removed = -1;       ///< index of the point removed this frame, or -1
  bool dragging = false;  ///< a point is held by the mouse
  bool released = false;  ///< the mouse let go of a point this frame
};

/// The editor's own state: which point is selected.
class ControlPointEditor {
 public:
  /// Draws the plot over `histogram` (values in [0, 1]) for scalars [lo, hi] and edits `points`
  /// (sorted by scalar) in place; `id` keeps two editors' widgets apart.
  ControlPointEdit draw(const char* id, std::vector<ControlPoint>& points,
                        const std::vector<float>& histogram, double lo, double hi,
                        const ControlPointLook& look);
  /// Index of the selected point, or -1.
  int selected() const { return selected_; }
  /// Forgets the selection (the points were replaced).
  void reset() { selected_ = -1; }

 private:
  int selected_ = -1;
};

/// Log-count histogram of the volume's values over its value range, `bins` bars scaled to [0, 1]
/// (log counts, so the few voxels of the interesting material still show).
std::vector<float> valueHistogram(const ScalarVolume& volume, int bins);

/// The PTF whose control points are `points` (heights clamped to [0, 1]).
ParticleTransferFunction ptfFromControlPoints(const std::vector<ControlPoint>& points);

/// Inserts a point keeping scalars sorted; its index.
int insertControlPoint(std::vector<ControlPoint>& points, const ControlPoint& point);

}  // namespace kinvis::app
