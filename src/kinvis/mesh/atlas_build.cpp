// buildAtlas: the file's UVs when valid, else generated charts shelf-packed at the largest texel
// density that fits (binary search), with `gutter` empty texels around every chart.
#include <algorithm>
#include <cmath>
#include <numeric>

#include "kinvis/core/error.hpp"
#include "kinvis/core/log.hpp"
#include "kinvis/mesh/atlas_internal.hpp"

namespace kinvis {

namespace {

using atlas_detail::ChartLayout;

// Texel rectangle a chart needs at density s: its extent rounded up, one spare texel for the
// half-texel offset, and the gutter on every side.
int rectSide(double extent, double s, int gutter) { return int(std::ceil(extent * s)) + 2 * gutter + 1; }

// Shelf packing of the charts (in `order`, tallest first) at density s; false when they do not
// fit in size^2. origin receives each chart's lower-left rectangle corner.
bool shelfPack(const std::vector<ChartLayout>& charts, const std::vector<int32_t>& order, double s, int size,
               int gutter, std::vector<std::array<int, 2>>* origin) {
  int x = 0, y = 0, shelf = 0;
  for (int32_t c : order) {
    const int w = rectSide(charts[c].extent.x(), s, gutter), h = rectSide(charts[c].extent.y(), s, gutter);
    if (w > size) return false;
    if (x + w > size) {
      y += shelf;
      x = 0;
      shelf = 0;
    }
    if (y + h > size) return false;
    if (origin) (*origin)[c] = {x, y};
    x += w;
    shelf = std::max(shelf, h);
  }
  return true;
}

// Charts of file UVs: faces joined across an edge whose two corners have the same UVs on both sides.
int32_t fileUvCharts(const TriMesh& mesh, const MeshTopology& topology, std::vector<int32_t>& chartOf) {
  const int32_t nf = mesh.faceCount();
  chartOf.assign(nf, -1);
  auto uvAt = [&](int32_t f, int32_t vertex, Vec2f& uv) {
    for (int k = 0; k < 3; ++k)
      if (mesh.triangles[f][k] == vertex) return uv = mesh.cornerUvs[f][k], true;
    return false;
  };
  int32_t count = 0;
  for (int32_t seed = 0; seed < nf; ++seed) {
    if (chartOf[seed] >= 0) continue;
    std::vector<int32_t> stack{seed};
    chartOf[seed] = count;
    while (!stack.empty()) {
      const int32_t f = stack.back();
      stack.pop_back();
      for (int e = 0; e < 3; ++e) {
        const int32_t g = topology.across[f][e];
        if (g < 0 || chartOf[g] >= 0) continue;
        bool same = true;
        for (int k : {e, (e + 1) % 3}) {
          Vec2f uvg;
          same = same && uvAt(g, mesh.triangles[f][k], uvg) && uvg == mesh.cornerUvs[f][k];
        }
        if (!same) continue;
        chartOf[g] = count;
        stack.push_back(g);
      }
    }
    ++count;
  }
  return count;
}

double uvAreaTexels(const SurfaceAtlas& atlas) {
  double a = 0;
  for (const auto& t : atlas.uv) a += std::abs(atlas_detail::signedArea(t[0], t[1], t[2]));
  return a;
}

}  // namespace

SurfaceAtlas buildAtlas(const TriMesh& mesh, const MeshTopology& topology, const AtlasOptions& options) {
  if (options.size < 16 || options.size > 32768)
    throw InputError("atlas size", "", std::to_string(options.size) + " texels; expected 16..32768");
  if (options.gutter < 0 || options.gutter > options.size / 8)
    throw InputError("atlas gutter", "", std::to_string(options.gutter) + " texels; expected 0.." +
                                             std::to_string(options.size / 8));
  if (!(options.maxChartAngleDeg > 0 && options.maxChartAngleDeg < 90))
    throw InputError("atlas chart angle", "", std::to_string(options.maxChartAngleDeg) +
                                                  " degrees; expected more than 0 and less than 90");
  KINVIS_CHECK(int32_t(topology.across.size()) == mesh.faceCount(), "topology built for another mesh");
  SurfaceAtlas atlas;
  atlas.size = options.size;
  atlas.gutter = options.gutter;
  const double worldArea = mesh.area();

  if (options.useFileUvs && !mesh.cornerUvs.empty()) {
    const std::string why = checkFileUvs(mesh, options.size);
    if (why.empty()) {
      atlas.fromFile = true;
      atlas.uv.resize(mesh.faceCount());
      for (int32_t f = 0; f < mesh.faceCount(); ++f)
        for (int k = 0; k < 3; ++k) atlas.uv[f][k] = mesh.cornerUvs[f][k] * float(options.size);
      atlas.chartCount = fileUvCharts(mesh, topology, atlas.chartOfFace);
      const double uvArea = uvAreaTexels(atlas);
      atlas.texelsPerWorld = worldArea > 0 ? std::sqrt(uvArea / worldArea) : 0;
      atlas.fill = uvArea / (double(options.size) * options.size);
      return atlas;
    }
    log::warning("the mesh's texture coordinates are not usable (" + why + "); generating an atlas");
  }

  const std::vector<ChartLayout> charts = atlas_detail::makeCharts(mesh, topology, options.maxChartAngleDeg);
  std::vector<int32_t> order(charts.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int32_t a, int32_t b) { return charts[a].extent.y() > charts[b].extent.y(); });

  // Largest density that packs: the upper bound would fill every texel.
  const double n = options.size;
  double lo = 0, hi = worldArea > 0 ? n / std::sqrt(worldArea) : 1;
  if (!shelfPack(charts, order, lo, options.size, options.gutter, nullptr))
    throw InputError("atlas size", "",
                     std::to_string(charts.size()) + " charts do not fit in " + std::to_string(options.size) +
                         "^2 texels even at zero size; expected a larger atlas or a smaller gutter");
  while (shelfPack(charts, order, hi, options.size, options.gutter, nullptr)) lo = hi, hi *= 2;
  for (int it = 0; it < 40 && hi - lo > 1e-4 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (shelfPack(charts, order, mid, options.size, options.gutter, nullptr) ? lo : hi) = mid;
  }
  std::vector<std::array<int, 2>> origin(charts.size());
  shelfPack(charts, order, lo, options.size, options.gutter, &origin);

  atlas.uv.resize(mesh.faceCount());
  atlas.chartOfFace.assign(mesh.faceCount(), -1);
  atlas.chartCount = int32_t(charts.size());
  for (size_t c = 0; c < charts.size(); ++c) {
    // Half a texel in from the gutter, so the rounded-up rectangle holds the chart's texels.
    const Vec2d offset(origin[c][0] + options.gutter + 0.5, origin[c][1] + options.gutter + 0.5);
    for (size_t i = 0; i < charts[c].faces.size(); ++i) {
      const int32_t f = charts[c].faces[i];
      atlas.chartOfFace[f] = int32_t(c);
      for (int k = 0; k < 3; ++k) atlas.uv[f][k] = (offset + lo * charts[c].corner[i][k]).cast<float>();
    }
  }
  atlas.texelsPerWorld = lo;
  atlas.fill = uvAreaTexels(atlas) / (n * n);
  return atlas;
}

}  // namespace kinvis
