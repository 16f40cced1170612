#include "kinvis/look/color_map.hpp"

#include <algorithm>
#include <array>

namespace kinvis {

Vec3f plasmaColor(float t) {
  // Control points sampled from matplotlib's plasma, linearly interpolated.
  static const std::array<Vec3f, 6> stops{Vec3f(0.05f, 0.03f, 0.53f), Vec3f(0.42f, 0.00f, 0.66f),
                                          Vec3f(0.69f, 0.17f, 0.56f), Vec3f(0.88f, 0.39f, 0.38f),
                                          Vec3f(0.99f, 0.65f, 0.21f), Vec3f(0.94f, 0.98f, 0.13f)};
  if (!(t > 0.0f)) t = 0.0f;
  t = std::min(t, 1.0f) * float(stops.size() - 1);
  const int k = std::min(int(t), int(stops.size()) - 2);
  const float f = t - float(k);
  return (1.0f - f) * stops[k] + f * stops[k + 1];
}

}  // namespace kinvis
