#include "kinvis/look/appearance.hpp"

#include <algorithm>
#include <cmath>

#include "kinvis/look/color_map.hpp"

namespace kinvis {

namespace {
const Vec3f kWarm(1.0f, 0.22f, 0.04f);         // colour temperature: approaching
const Vec3f kCool(0.12f, 0.42f, 1.0f);         // colour temperature: receding
const Vec3f kSilhouette(0.04f, 0.06f, 0.18f);  // view colouring: where the surface turns away

inline Vec3f clamp01(const Vec3f& c) {
  return c.cwiseMax(0.0f).cwiseMin(1.0f);
}
}  // namespace

uint32_t packRgba(const Vec3f& color) {
  const Vec3f c = clamp01(color) * 255.0f + Vec3f::Constant(0.5f);
  return uint32_t(c.x()) | (uint32_t(c.y()) << 8) | (uint32_t(c.z()) << 16) | (255u << 24);
}

Vec3f unpackRgba(uint32_t rgba) {
  return Vec3f(float(rgba & 255), float((rgba >> 8) & 255), float((rgba >> 16) & 255)) / 255.0f;
}

AppearanceInput appearanceInput(const ParticleSet& particles, const LocalFrames& frames,
                                const float* density) {
  const size_t n = particles.size();
  AppearanceInput in;
  in.px = particles.px, in.py = particles.py, in.pz = particles.pz;
  in.dx = particles.dx, in.dy = particles.dy, in.dz = particles.dz;
  in.id = particles.id;
  if (frames.nx.size() == n) in.nx = frames.nx, in.ny = frames.ny, in.nz = frames.nz;
  if (frames.k1.size() == n) in.k1 = frames.k1, in.k2 = frames.k2;
  if (frames.gradientMagnitude.size() == n) in.gradientMagnitude = frames.gradientMagnitude;
  if (density) in.density = {density, n};
  return in;
}

Appearance::Appearance(ParticleStyle style) : style_(style) {}

void Appearance::reset() {
  previous_.build(nullptr, 0);
  prevColor_.clear();
  prevTail_.clear();
  scalarMax_ = 0;
}

float Appearance::scalarOf(const AppearanceInput& particles, size_t i) const {
  float s = 0;
  if ((style_.colorModes & kColorCurvature) && i < particles.k1.size())
    s = std::sqrt(particles.k1[i] * particles.k1[i] + particles.k2[i] * particles.k2[i]);
  if ((style_.colorModes & kColorGradient) && i < particles.gradientMagnitude.size())
    s = std::max(s, particles.gradientMagnitude[i]);
  return std::isfinite(s) ? s : 0.0f;
}

void Appearance::update(const AppearanceInput& particles, const ViewInfo& view,
                        std::vector<ParticleInstance>& out) {
  const size_t n = particles.size();
  const bool haveFrames = particles.nx.size() == n;
  const float* density = particles.density.size() == n ? particles.density.data() : nullptr;
  const bool scalarMode = style_.colorModes & (kColorCurvature | kColorGradient);
  if (scalarMode && scalarMax_ <= 0) {
    // Fixed once (or given), so the map does not breathe from frame to frame.
    scalarMax_ = style_.scalarMax;
    if (scalarMax_ <= 0 && n > 0) {
      std::vector<float> values(n);
      for (size_t i = 0; i < n; ++i) values[i] = scalarOf(particles, i);
      const size_t k = std::min(n - 1, size_t(0.95 * double(n)));
      std::nth_element(values.begin(), values.begin() + k, values.end());
      scalarMax_ = values[k] > 0 ? values[k] : 1.0f;
    }
  }
  double densityMean = 0;
  if (density && n > 0) {
    for (size_t i = 0; i < n; ++i) densityMean += density[i];
    densityMean /= double(n);
  }

  out.resize(n);
  color_.resize(n);
  tail_.resize(n);
  const bool hide = view.hiddenSide != 0 && haveFrames;
  hidden_.assign(hide ? n : 0, 0);
  const float tailRate = 1.0f / (1.0f + std::max(0.0f, style_.strokeFrames));
  const float blend = std::clamp(style_.colorBlend, 0.01f, 1.0f);
  const bool worldSize =
      style_.shape == ParticleShape::Perspective || style_.shape == ParticleShape::Disc;

#pragma omp parallel for schedule(static)
  for (size_t i = 0; i < n; ++i) {
    const Vec3f p = particles.position(i);
    const Vec3f toEye = (view.eye - p).normalized();
    Vec3f normal = haveFrames ? Vec3f(particles.nx[i], particles.ny[i], particles.nz[i]) : toEye;
    const float towardEye = normal.dot(toEye);
    if (hide) hidden_[i] = view.hiddenSide * towardEye < -kHiddenSideCos;
    if (towardEye < 0) normal = -normal;  // two-sided: the side the viewer sees

    Vec3f c = style_.color;
    if (scalarMode) c = plasmaColor(scalarOf(particles, i) / scalarMax_);
    if (style_.colorModes & kColorDirection) {
      // Sec. IV-E: moving toward the viewer warmer, receding cooler.
      const float t = particles.direction(i).dot(toEye);
      c += std::min(1.0f, 1.2f * std::abs(t)) * 0.85f * ((t > 0 ? kWarm : kCool) - c);
    }
    if (style_.colorModes & kColorView) {
      // Sec. IV-E, the view vector: particles where the surface faces the viewer keep their
      // colour, those toward a silhouette darken, so each sheet's outline stands out.
      const float facing = std::clamp(normal.dot(toEye), 0.0f, 1.0f);
      c = kSilhouette + (0.25f + 0.75f * facing) * (c - kSilhouette);
    }
    const float nl = normal.dot(view.lightDir);
    if (style_.colorModes & kColorLighting) {
      // Gooch et al. (Sec. IV-E): hue from cool (unlit) to warm (lit), intensity left for the
      // highlights. Their light is not at the eye: with the camera's key light nearly behind the
      // viewer every visible normal faces it and the whole shape reads warm. So the Gooch light
      // is the key light's direction across the picture plane (upper left), and warm to cool
      // spans the visible side.
      Vec3f across = view.lightDir - view.lightDir.dot(toEye) * toEye;
      across = across.squaredNorm() > 1e-8f ? Vec3f(across.normalized()) : view.lightDir;
      const float kw = 0.5f * (1.0f + normal.dot(across));
      const Vec3f cool = Vec3f(0.0f, 0.0f, 0.45f) + 0.3f * c;
      const Vec3f warm = Vec3f(0.45f, 0.45f, 0.0f) + 0.6f * c;
      c = kw * warm + (1.0f - kw) * cool;
    } else {
      // The particles' own light (Sec. IV-E): a high ambient keeps them visible in dark regions.
      c *= std::min(1.0f, style_.ambient + style_.diffuse * std::max(0.0f, nl));
    }
    c = clamp01(c);

    const int64_t prev = previous_.find(particles.id[i]);
    Vec3f tail = p;
    if (prev >= 0) {
      c = prevColor_[prev] + blend * (c - prevColor_[prev]);
      tail = prevTail_[prev] + tailRate * (p - prevTail_[prev]);  // exponential trail of the path
    }
    color_[i] = c;
    tail_[i] = tail;

    float size = style_.sizePixels;
    if (worldSize) size *= view.worldPerPixel;
    if (style_.shape == ParticleShape::Density && density && densityMean > 0) {
      // Sec. IV-F: sparse regions get larger particles so the gaps fill.
      const float ratio = float(densityMean) / std::max(density[i], 1e-3f * float(densityMean));
      size *= std::clamp(std::sqrt(ratio), 0.5f, 2.5f);
    }
    ParticleInstance& inst = out[i];
    inst.x = p.x(), inst.y = p.y(), inst.z = p.z();
    inst.size = style_.shape == ParticleShape::Stroke ? style_.strokeWidth * size : size;
    const Vec3f axis = style_.shape == ParticleShape::Stroke ? tail : normal;
    inst.ax = axis.x(), inst.ay = axis.y(), inst.az = axis.z();
    inst.rgba = packRgba(c);
  }

  if (hide) {  // history is kept for every particle, so one coming round the silhouette blends on
    size_t kept = 0;
    for (size_t i = 0; i < n; ++i)
      if (!hidden_[i]) out[kept++] = out[i];
    out.resize(kept);
  }
  std::swap(prevColor_, color_);
  std::swap(prevTail_, tail_);
  previous_.build(particles.id.data(), n);
}

}  // namespace kinvis
