#include "kinvis/core/rng.hpp"

#include <cmath>
#include <numbers>

namespace kinvis {

double Rng::normal() {
  const double u1 = 1.0 - uniformDouble();  // (0, 1]
  const double u2 = uniformDouble();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace kinvis
