#include "kinvis/study/study_datasets.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "kinvis/core/error.hpp"
#include "kinvis/core/rng.hpp"

namespace kinvis {

void findSurfaceExtrema(const HeightfieldInfo& info, int n, std::vector<SurfaceExtremum>& maxima,
                        std::vector<SurfaceExtremum>& minima) {
  std::vector<Vec3d> up, down;
  info.localExtrema(n, up, down);
  auto convert = [](const std::vector<Vec3d>& from, std::vector<SurfaceExtremum>& to) {
    to.clear();
    for (const Vec3d& e : from) to.push_back({{e.x(), e.y()}, e.z()});
  };
  convert(up, maxima);
  convert(down, minima);
}

namespace {

// Refines an extremum of the surface near `start` by shrinking grid searches (sign +1: maximum).
SurfaceExtremum refine(const HeightfieldInfo& info, GroundPoint start, double radius, double sign) {
  SurfaceExtremum best{start, info.heightAt(start.x, start.y)};
  for (int round = 0; round < 4; ++round, radius /= 8) {
    const GroundPoint c = best.at;
    for (int j = -10; j <= 10; ++j)
      for (int i = -10; i <= 10; ++i) {
        const GroundPoint p{c.x + radius * i / 10, c.y + radius * j / 10};
        const double z = info.heightAt(p.x, p.y);
        if (sign * z > sign * best.z) best = {p, z};
      }
  }
  return best;
}

// Largest |z| among extrema farther than `exclude` from `top`, divided by |top.z|.
double secondRatio(const std::vector<SurfaceExtremum>& list, const SurfaceExtremum& top,
                   double exclude) {
  double second = 0;
  for (const SurfaceExtremum& e : list)
    if (std::hypot(e.at.x - top.at.x, e.at.y - top.at.y) > exclude && e.z * top.z > 0)
      second = std::max(second, std::abs(e.z));
  return second / std::abs(top.z);
}

}  // namespace

StudyDataset makeStudyDataset(const std::string& id, uint64_t heightfieldSeed,
                              const StudyDatasetOptions& options) {
  StudyDataset d;
  d.id = id;
  char spec[256];
  std::snprintf(spec, sizeof spec,
                "builtin:heightfield?seed=%llu&peaks=%d&valleys=%d&height=%.9g&n=%d",
                static_cast<unsigned long long>(heightfieldSeed), options.peaks, options.valleys,
                options.height, options.meshN);
  d.spec = spec;
  d.info = makeHeightfieldInfo(parseBuiltinSpec(d.spec));
  const HeightfieldBump& peak = d.info.bumps[d.info.tallestPeak()];
  const HeightfieldBump& valley = d.info.bumps[d.info.deepestValley()];
  d.max = refine(d.info, {peak.center.x(), peak.center.y()}, 0.3 * peak.sigma, +1);
  d.min = refine(d.info, {valley.center.x(), valley.center.y()}, 0.3 * valley.sigma, -1);

  std::vector<SurfaceExtremum> maxima, minima;
  findSurfaceExtrema(d.info, 256, maxima, minima);
  d.peakRatio = secondRatio(maxima, d.max, peak.sigma);
  d.valleyRatio = secondRatio(minima, d.min, valley.sigma);
  // Sec. VII: the tallest and the deepest are at least twice as high / deep as all others.
  KINVIS_CHECK(d.peakRatio <= 0.5 && d.valleyRatio <= 0.5,
               "height field " + d.spec + " breaks the 2x rule");
  for (const SurfaceExtremum& e : maxima)
    KINVIS_CHECK(e.z <= d.max.z, "refined maximum is not the highest");
  for (const SurfaceExtremum& e : minima)
    KINVIS_CHECK(e.z >= d.min.z, "refined minimum is not the lowest");
  return d;
}

std::vector<StudyDataset> makeStudyDatasets(int count, uint64_t seed,
                                            const StudyDatasetOptions& options) {
  std::vector<StudyDataset> out;
  for (int k = 0; k < count; ++k) {
    char id[16];
    std::snprintf(id, sizeof id, "d%02d", k + 1);
    out.push_back(makeStudyDataset(id, Rng(seed, uint64_t(k), 0x57d1).next() >> 16, options));
  }
  return out;
}

StudyDataset makePracticeDataset(uint64_t seed, const StudyDatasetOptions& options) {
  return makeStudyDataset("practice", Rng(seed, 0, 0x9a3c).next() >> 16, options);
}

}  // namespace kinvis
