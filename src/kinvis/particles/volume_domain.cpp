#include "kinvis/particles/volume_domain.hpp"

#include <algorithm>
#include <cstdio>
#include <cmath>

#include "kinvis/core/error.hpp"
#include "kinvis/core/tangent_frame.hpp"
#include "kinvis/volume/level_set_curvature.hpp"

namespace kinvis {
namespace {

constexpr float kProjectTolerance = 5e-3f;  // voxels: Newton stops within this of the level set
constexpr int kAdvanceIterations = 6;
constexpr float kMaxStepVoxels = 2;  // longest Newton step, voxels
constexpr size_t kSerialBelow = 2048;  // particle loops this small are not worth waking threads

Vec3f randomUnit(Rng& rng) {
  const float z = 2 * rng.uniform() - 1, phi = 6.2831853f * rng.uniform();
  const float s = std::sqrt(std::max(0.f, 1 - z * z));
  return {s * std::cos(phi), s * std::sin(phi), z};
}

/// The component of d tangent to unit normal n, normalised (a perpendicular of n if degenerate).
Vec3f tangentUnit(const Vec3f& d, const Vec3f& n) {
  Vec3f t = d - n.dot(d) * n;  // Sec. IV-A, Eq. 1
  const float len = t.norm();
  return len > 1e-6f ? Vec3f(t / len) : perpendicular(n);
}

uint32_t axisClass(const Vec3f& g) {
  const Vec3f a = g.cwiseAbs();
  const int axis = (a.x() >= a.y() && a.x() >= a.z()) ? 0 : (a.y() >= a.z() ? 1 : 2);
  return uint32_t(2 * axis + (g[axis] < 0 ? 1 : 0));
}

}  // namespace

namespace {

bool contains(const Box3& box, const Vec3f& p) {
  return (p.array() >= box.lo.array()).all() && (p.array() <= box.hi.array()).all();
}

/// The points in both boxes (an empty box when they do not meet).
Box3 intersection(const Box3& a, const Box3& b) {
  Box3 both;
  both.lo = a.lo.cwiseMax(b.lo);
  both.hi = a.hi.cwiseMin(b.hi);
  return (both.lo.array() <= both.hi.array()).all() ? both : Box3{};
}

/// The owned box, checked: finite, lo <= hi, and meeting the grid's box.
std::optional<Box3> checkedOwned(std::optional<Box3> owned, const Box3& bounds, const std::string& source) {
  if (!owned) return owned;
  if (!owned->lo.allFinite() || !owned->hi.allFinite() || owned->empty())
    throw InputError(source, "", "expected an owned box with finite corners, lo <= hi on every axis");
  if (intersection(bounds, *owned).empty())
    throw InputError(source, "", "expected the owned box to overlap the volume's world box");
  return owned;
}

}  // namespace

VolumeDomain::VolumeDomain(const ScalarVolume& volume, ParticleTransferFunction ptf,
                           const FieldOptions& fieldOptions, std::optional<Box3> owned)
    : VolumeDomain(std::make_shared<const ScalarVolume>(volume), std::move(ptf), fieldOptions, std::move(owned)) {}

VolumeDomain::VolumeDomain(std::shared_ptr<const ScalarVolume> volume, ParticleTransferFunction ptf,
                           const FieldOptions& fieldOptions, std::optional<Box3> owned)
    : fields_(std::make_shared<const VolumeFields>(volume, fieldOptions)),
      source_(volume->source),
      ptf_(std::move(ptf)),
      bounds_(volume->bounds()),
      owned_(checkedOwned(std::move(owned), bounds_, source_)) {
  buildSpawnDistribution();
}

VolumeDomain::VolumeDomain(std::shared_ptr<const VolumeFields> fields, ParticleTransferFunction ptf,
                           const Box3& bounds, std::string source, std::optional<Box3> owned)
    : fields_(std::move(fields)),
      source_(std::move(source)),
      ptf_(std::move(ptf)),
      bounds_(bounds),
      owned_(checkedOwned(std::move(owned), bounds_, source_)) {
  KINVIS_CHECK(fields_ != nullptr, "a volume domain needs fields");
  buildSpawnDistribution();
}

Box3 VolumeDomain::bounds() const { return owned_ ? intersection(bounds_, *owned_) : bounds_; }

std::shared_ptr<VolumeDomain> VolumeDomain::withPtf(ParticleTransferFunction ptf) const {
  return std::make_shared<VolumeDomain>(fields_, std::move(ptf), bounds_, source_, owned_);
}

bool VolumeDomain::admits(const ParticleSet& particles, size_t i) const {
  return ptf_.at(particles.iso[i]) > 0;
}

void VolumeDomain::buildSpawnDistribution() {
  const VolumeFields& fields = *fields_;
  eps_ = 1e-3f / fields.voxel();
  if (ptf_.empty()) {
    // A volume of one value has no level set at all: say so, not that the PTF is empty.
    const auto [lo, hi] = fields.valueRange();
    if (lo == hi) {
      char value[32];
      std::snprintf(value, sizeof value, "%g", double(lo));
      throw InputError(source_, "", std::string("every sample is ") + value + ": the volume has no level set to show");
    }
    throw InputError(source_, "", "expected a particle transfer function with a non-zero weight");
  }
  const Vec3i d = fields.dims();
  const int nx = d.x(), ny = d.y(), nz = d.z();
  const size_t nb = ptf_.bands().size();
  // Plain copies: clang before 16 cannot capture structured bindings in the parallel region.
  const auto [supportLo, supportHi] = ptf_.support();
  const auto slo = supportLo, shi = supportHi;
  const double cellVolume = fields.cellVolume();

  // Only bricks whose values can meet the PTF's support hold spawn cells: those are computed here
  // (where the budget is checked), and no other brick is read.
  const std::vector<uint32_t> reachable = fields.bricksMeeting(slo, shi);
  fields.prepare(reachable);
  std::vector<char> inBand(size_t(fields.brickDims().prod()), 0);
  for (uint32_t b : reachable) inBand[b] = 1;
  const int bricksX = fields.brickDims().x();

  // Coarea weights: a cell with corner values in [lo, hi] holds on average
  // (integral of |grad f| over the cell) / (hi - lo) of level-set area per unit of scalar.
  std::vector<std::vector<uint32_t>> cells(nz - 1);
  std::vector<std::vector<double>> weights(nz - 1);
  std::vector<std::vector<double>> bandSums(nz - 1, std::vector<double>(nb, 0.0));
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < nz - 1; ++k)
    for (int j = 0; j < ny - 1; ++j)
      for (int bi = 0; bi < bricksX; ++bi) {
        if (!inBand[fields.brickOfCell(bi * VolumeFields::kBrickCells, j, k)]) continue;
        const int iEnd = std::min(nx - 1, (bi + 1) * VolumeFields::kBrickCells);
        for (int i = bi * VolumeFields::kBrickCells; i < iEnd; ++i) {
          float lo = std::numeric_limits<float>::infinity(), hi = -lo, gsum = 0, f[8];
          Vec3f g[8];
          fields.cellCorners(i, j, k, f, g);
          for (int c = 0; c < 8; ++c) {
            lo = std::min(lo, f[c]), hi = std::max(hi, f[c]);
            gsum += g[c].norm();
          }
          if (!(hi > lo) || hi < slo || lo > shi) continue;
          // Only the part of the cell in the owned box is this domain's.
          const double share = owned_ ? ownedShare(i, j, k) : 1.0;
          if (!(share > 0)) continue;
          const double areaPerScalar = share * gsum / 8.0 * cellVolume / (double(hi) - double(lo));
          double w = 0;
          for (size_t b = 0; b < nb; ++b) {
            const auto& band = ptf_.bands()[b];
            const double a = std::max<double>(lo, band.first), e = std::min<double>(hi, band.second);
            if (!(e > a)) continue;
            const double wb = ptf_.integral(a, e) * areaPerScalar;
            bandSums[k][b] += wb;
            w += wb;
          }
          if (w > 0) {
            cells[k].push_back(uint32_t((size_t(k) * ny + j) * nx + i));
            weights[k].push_back(w);
          }
        }
      }
  double total = 0;
  std::vector<double> bandTotal(nb, 0.0);
  for (int k = 0; k < nz - 1; ++k) {
    for (size_t c = 0; c < cells[k].size(); ++c) {
      total += weights[k][c];
      spawnCells_.push_back(cells[k][c]);
      spawnCdf_.push_back(total);
    }
    for (size_t b = 0; b < nb; ++b) bandTotal[b] += bandSums[k][b];
  }
  for (size_t b = 0; b < nb; ++b) {
    const double norm = ptf_.integral(ptf_.bands()[b].first, ptf_.bands()[b].second);
    if (norm > 0) area_ += bandTotal[b] / norm;
  }
  if (spawnCells_.empty() || !(area_ > 0))
    throw InputError(source_, "", "expected the particle transfer function to select a level set "
                                        "of the volume (no cell crosses its non-zero values)");
}

bool VolumeDomain::insideDomain(const Vec3f& p) const {
  const Vec3f q = fields_->indexFromWorld(p);
  const Vec3i& d = fields_->dims();
  for (int a = 0; a < 3; ++a)
    if (!(q[a] >= 0.f && q[a] <= float(d[a] - 1))) return false;
  return !owned_ || contains(*owned_, p);
}

double VolumeDomain::ownedShare(int i, int j, int k) const {
  Box3 cell;
  for (int c = 0; c < 8; ++c)
    cell.extend(fields_->worldFromIndex(Vec3f(float(i + (c & 1)), float(j + ((c >> 1) & 1)), float(k + (c >> 2)))));
  const Box3 in = intersection(cell, *owned_);
  if (in.empty()) return 0;
  const Vec3f size = cell.hi - cell.lo, part = in.hi - in.lo;
  double share = 1;
  for (int a = 0; a < 3; ++a)
    if (size[a] > 0) share *= double(part[a]) / double(size[a]);
  return share;
}

namespace {

/// What one Newton iteration towards a level set decided.
enum class NewtonStep { kConverged, kFailed, kMoved };

/// One Newton iteration of a projection onto f = iso: p is within `tolerance` of the level set
/// when |f - iso| / |g| is, else it moves along g by at most maxStep (no move on the last one).
NewtonStep newtonStep(Vec3f& p, float residual, const Vec3f& g, float tolerance, float maxStep, bool last) {
  const float g2 = g.squaredNorm();
  if (!(g2 > 0)) return NewtonStep::kFailed;
  if (std::fabs(residual) <= tolerance * std::sqrt(g2)) return NewtonStep::kConverged;
  if (last) return NewtonStep::kFailed;
  Vec3f step = (residual / g2) * g;
  const float len = step.norm();
  if (len > maxStep) step *= maxStep / len;
  p -= step;
  return NewtonStep::kMoved;
}

}  // namespace

bool VolumeDomain::project(Vec3f& p, float iso, int maxIterations, float tolerance, Vec3f* gradient) const {
  const float maxStep = kMaxStepVoxels * fields_->voxel();
  for (int it = 0; it <= maxIterations; ++it) {
    float f;
    Vec3f g;
    fields_->sample(p, f, g);
    switch (newtonStep(p, f - iso, g, tolerance, maxStep, it == maxIterations)) {
      case NewtonStep::kConverged:
        if (gradient) *gradient = g;
        return insideDomain(p);
      case NewtonStep::kFailed:
        return false;
      case NewtonStep::kMoved:
        break;
    }
  }
  return false;
}

std::vector<SpawnSite> VolumeDomain::spawnSites(size_t count, uint64_t seed) const {
  std::vector<SpawnSite> sites(count);
  const Vec3i d = fields_->dims();
  const size_t nx = size_t(d.x()), nxy = nx * size_t(d.y());
  const float tol = kProjectTolerance * fields_->voxel();
  const double total = spawnCdf_.back();
#pragma omp parallel for schedule(static) if (count > kSerialBelow)
  for (size_t s = 0; s < count; ++s) {
    Rng rng(seed, s, 0x5ba3);
    bool placed = false;
    for (int attempt = 0; attempt < 64; ++attempt) {
      const double u = rng.uniformDouble() * total;
      const size_t c = std::min(size_t(std::upper_bound(spawnCdf_.begin(), spawnCdf_.end(), u) - spawnCdf_.begin()),
                                spawnCells_.size() - 1);
      const size_t lin = spawnCells_[c];
      const int i = int(lin % nx), j = int((lin / nx) % size_t(d.y())), k = int(lin / nxy);
      float lo = std::numeric_limits<float>::infinity(), hi = -lo, f[8];
      fields_->cellCorners(i, j, k, f);
      for (int q = 0; q < 8; ++q) lo = std::min(lo, f[q]), hi = std::max(hi, f[q]);
      const float iso = float(ptf_.sampleIn(lo, hi, rng.uniformDouble()));
      Vec3f p = fields_->worldFromIndex(Vec3f(float(i) + rng.uniform(), float(j) + rng.uniform(), float(k) + rng.uniform()));
      if (!project(p, iso, 12, tol)) continue;
      sites[s] = SpawnSite{p, -1, iso, 0.f};
      placed = true;
      break;
    }
    // After 64 failed attempts (pathological fields) the site stays at a cell corner of its own.
    if (!placed) {
      const size_t lin = spawnCells_[s % spawnCells_.size()];
      const Vec3f q(float(lin % nx), float((lin / nx) % size_t(d.y())), float(lin / nxy));
      const Vec3f p = fields_->worldFromIndex(q);
      float f;
      Vec3f g;
      fields_->sample(p, f, g);
      sites[s] = SpawnSite{p, -1, f, 0.f};
    }
  }
  return sites;
}

void VolumeDomain::place(ParticleSet& particles, size_t i, const SpawnSite& site, Rng& rng) const {
  float f;
  Vec3f g;
  fields_->sample(site.position, f, g);
  const float gn = g.norm();
  const Vec3f n = gn > 0 ? Vec3f(g / gn) : Vec3f::UnitZ();
  particles.setPosition(i, site.position);
  particles.setDirection(i, tangentUnit(randomUnit(rng), n));
  particles.face[i] = -1;
  particles.u[i] = site.u;
  particles.v[i] = float(axisClass(g));
  particles.iso[i] = site.u;
}

void VolumeDomain::sampleFrames(const ParticleSet& particles, LocalFrames& frames) const {
  const size_t n = particles.size();
  frames.resize(n);
  // In batches: the field samples (gathers from the grid) first, then the frame solve over the
  // batch as one vectorised loop.
  constexpr size_t kBatch = 128;
  const size_t batches = (n + kBatch - 1) / kBatch;
#pragma omp parallel for schedule(static) if (n > kSerialBelow)
  for (size_t b = 0; b < batches; ++b) {
    const size_t i0 = b * kBatch, count = std::min(kBatch, n - i0);
    float g[3][kBatch], h[6][kBatch];
    for (size_t k = 0; k < count; ++k) {
      float f, hk[6];
      Vec3f gk;
      fields_->sample(particles.position(i0 + k), f, gk, hk);
      for (int a = 0; a < 3; ++a) g[a][k] = gk[a];
      for (int a = 0; a < 6; ++a) h[a][k] = hk[a];
    }
#pragma GCC ivdep
    for (size_t k = 0; k < count; ++k) {
      const float hk[6] = {h[0][k], h[1][k], h[2][k], h[3][k], h[4][k], h[5][k]};
      const LevelSetFrame fr = levelSetFrame(Vec3f(g[0][k], g[1][k], g[2][k]), hk, eps_);
      const size_t i = i0 + k;
      frames.nx[i] = fr.normal.x(), frames.ny[i] = fr.normal.y(), frames.nz[i] = fr.normal.z();
      frames.cx[i] = fr.dir1.x(), frames.cy[i] = fr.dir1.y(), frames.cz[i] = fr.dir1.z();
      frames.anisotropy[i] = fr.anisotropy;
      frames.k1[i] = fr.k1, frames.k2[i] = fr.k2;
      frames.gradientMagnitude[i] = fr.gradientMagnitude;
    }
  }
  if (!frames.wantGuide) return;
  const GridLineField& field = lineField();  // the filling line field, restricted to each tangent plane
#pragma omp parallel for schedule(static) if (n > kSerialBelow)
  for (size_t i = 0; i < n; ++i) {
    const LineDirection g = field.at(particles.position(i), frames.normal(i));
    frames.gx[i] = g.direction.x(), frames.gy[i] = g.direction.y(), frames.gz[i] = g.direction.z();
    frames.guide[i] = g.coherence;
  }
}

const GridLineField& VolumeDomain::lineField() const {
  std::call_once(lineFieldOnce_, [&] { lineField_ = GridLineField(*fields_, eps_); });
  return lineField_;
}

void VolumeDomain::advance(ParticleSet& particles, float distance) const {
  const size_t n = particles.size();
  const float tol = kProjectTolerance * fields_->voxel(), maxStep = kMaxStepVoxels * fields_->voxel();
  // project() for a batch of particles at once, iteration by iteration: the field samples of one
  // iteration are independent, so their memory accesses overlap instead of waiting in turn.
  constexpr size_t kBatch = 64;
  const size_t batches = (n + kBatch - 1) / kBatch;
#pragma omp parallel for schedule(static) if (n > kSerialBelow)
  for (size_t b = 0; b < batches; ++b) {
    const size_t i0 = b * kBatch, count = std::min(kBatch, n - i0);
    Vec3f p[kBatch], g[kBatch];
    NewtonStep state[kBatch];
    for (size_t k = 0; k < count; ++k) {
      // The rules leave D tangent at p0 (they blend tangent vectors), so the move needs no field
      // sample at p0; the projection removes what normal component is left.
      p[k] = particles.position(i0 + k) + distance * particles.direction(i0 + k);
      state[k] = NewtonStep::kMoved;
    }
    for (int it = 0; it <= kAdvanceIterations; ++it) {
      bool moved = false;
      for (size_t k = 0; k < count; ++k) {
        if (state[k] != NewtonStep::kMoved) continue;
        float f;
        fields_->sample(p[k], f, g[k]);
        state[k] = newtonStep(p[k], f - particles.iso[i0 + k], g[k], tol, maxStep, it == kAdvanceIterations);
        moved = moved || state[k] == NewtonStep::kMoved;
      }
      if (!moved) break;
    }
    for (size_t k = 0; k < count; ++k) {
      const size_t i = i0 + k;
      Vec3f d = particles.direction(i);
      if (state[k] != NewtonStep::kConverged || !insideDomain(p[k])) {
        // Off the grid or the owned box, or no gradient: stay, turn around (a reflecting boundary).
        p[k] = particles.position(i);
        d = -d;
        float f;
        fields_->sample(p[k], f, g[k]);
      }
      const float gn = g[k].norm();
      const Vec3f nrm = gn > 0 ? Vec3f(g[k] / gn) : Vec3f::UnitZ();
      particles.setPosition(i, p[k]);
      particles.setDirection(i, tangentUnit(d, nrm));  // Sec. IV-A, Eq. 1 at the new position
      particles.v[i] = float(axisClass(g[k]));         // gradient class for the sheet labels
    }
  }
}

namespace {

// The volume's sheets need no radius: they are the PTF's bands split by gradient class.
class VolumeSheets final : public Sheets {
 public:
  explicit VolumeSheets(ParticleTransferFunction ptf) : ptf_(std::move(ptf)) {}

  void label(const ParticleSet& particles, std::vector<uint32_t>& labels) const override {
    const size_t n = particles.size();
    labels.resize(n);
    const uint32_t outside = uint32_t(ptf_.bands().size());
#pragma omp parallel for schedule(static) if (n > kSerialBelow)
    for (size_t i = 0; i < n; ++i) {
      const int band = ptf_.bandOf(particles.iso[i]);
      labels[i] = (band < 0 ? outside : uint32_t(band)) * 6 + uint32_t(particles.v[i]) % 6u;
    }
  }

  bool touch(uint32_t a, uint32_t b) const override {
    if (a / 6 != b / 6) return false;  // different PTF bands: different level sets
    return (a % 6) != ((b % 6) ^ 1u);  // opposite gradient classes: two sides of a fold
  }

 private:
  ParticleTransferFunction ptf_;
};

}  // namespace

std::shared_ptr<const Sheets> VolumeDomain::sheets(float) const {
  return std::make_shared<VolumeSheets>(ptf_);
}

double VolumeDomain::surfaceDistance(const ParticleSet& particles, size_t i) const {
  float f;
  Vec3f g;
  fields_->sample(particles.position(i), f, g);
  const double gn = g.norm();
  const double r = std::fabs(double(f) - double(particles.iso[i]));
  if (!(gn > 0)) return r > 0 ? std::numeric_limits<double>::infinity() : 0.0;
  return r / gn;
}

}  // namespace kinvis
