// The geometry rules every volume header must pass (volume_header.hpp), whichever format it is.
#include <cmath>
#include <sstream>

#include "kinvis/core/error.hpp"
#include "kinvis/core/classic_numbers.hpp"
#include "kinvis/io/volume/volume_header.hpp"

namespace kinvis {
namespace {

std::string num(double v) {
  ClassicOStream s;
  s.precision(6);
  s << v;
  return s.str();
}

std::string list(const std::vector<double>& v) {
  std::string s;
  for (double x : v) s += (s.empty() ? "" : " ") + num(x);
  return s;
}

}  // namespace

void checkVolumeGeometry(const std::string& path, const std::string& where, const VolumeGeometry& g,
                         const VolumeLimits& limits) {
  if (g.dimensions != 3)
    throw InputError(
        path, where,
        "expected a 3-D volume, the header declares " + std::to_string(g.dimensions) +
            " dimensions" +
            (g.dimensions == 2 || g.dimensions == 4 ? " (2-D images and 4-D series are not read)"
                                                    : ""));
  if (!g.sizes.empty()) {
    if (g.sizes.size() != 3)
      throw InputError(path, where, "expected 3 sizes, got " + std::to_string(g.sizes.size()));
    double voxels = 1;
    for (double s : g.sizes) {
      if (!(s >= 1) || s != std::floor(s) || s > 2147483647.0)
        throw InputError(path, where, "expected 3 whole positive sizes, got " + list(g.sizes));
      voxels *= s;
    }
    if (voxels > double(limits.maxVoxels))
      throw InputError(path, where,
                       "sizes " + list(g.sizes) + " give " + num(voxels) +
                           " voxels, expected at most " + num(double(limits.maxVoxels)));
  }
  if (!g.spacing.empty()) {
    if (g.spacing.size() != 3)
      throw InputError(path, where, "expected 3 spacings, got " + std::to_string(g.spacing.size()));
    for (double s : g.spacing)
      if (!std::isfinite(s) || !(s >= limits.minSpacing) || !(s <= limits.maxSpacing))
        throw InputError(path, where,
                         "spacing " + list(g.spacing) + ": expected finite positive spacings of " +
                             num(limits.minSpacing) + " to " + num(limits.maxSpacing) +
                             " world units");
  }
  if (!g.origin.empty()) {
    if (g.origin.size() != 3)
      throw InputError(path, where,
                       "expected a 3-D origin, got " + std::to_string(g.origin.size()) + " values");
    for (double o : g.origin)
      if (!std::isfinite(o) || std::fabs(o) > limits.maxOrigin)
        throw InputError(path, where,
                         "origin " + list(g.origin) + ": expected finite coordinates within ±" +
                             num(limits.maxOrigin) + " world units");
  }
  if (!g.direction.empty()) {
    if (g.direction.size() != 9)
      throw InputError(
          path, where,
          "expected a 3x3 direction matrix, got " + std::to_string(g.direction.size()) + " values");
    bool ok = true;
    for (double d : g.direction) ok = ok && std::isfinite(d);
    // Columns are axis directions: D^T D = I within a tolerance (kinvis inverts D by transposing
    // it).
    for (int a = 0; ok && a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        double dot = 0;
        for (int r = 0; r < 3; ++r)
          dot += g.direction[size_t(3 * r + a)] * g.direction[size_t(3 * r + b)];
        if (!(std::fabs(dot - (a == b ? 1.0 : 0.0)) <= limits.orthonormalTol)) ok = false;
      }
    if (!ok)
      throw InputError(path, where,
                       "direction matrix " + list(g.direction) +
                           ": expected finite, orthonormal direction cosines");
  }
}

void checkVoxelsFitFile(const std::string& path, const std::string& where, double voxels,
                        uint64_t storedBytes, bool compressed, const VolumeLimits& limits) {
  const double room = double(storedBytes) * (compressed ? double(limits.maxCompression) : 1.0);
  if (voxels <= room) return;
  throw InputError(path, where,
                   "the header declares " + num(voxels) + " voxels, more than the " +
                       std::to_string(storedBytes) + (compressed ? " compressed" : "") +
                       " bytes of the file can hold");
}

}  // namespace kinvis
