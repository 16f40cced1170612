#include "kinvis/particles/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "kinvis/core/classic_numbers.hpp"
#include "kinvis/core/error.hpp"
#include "kinvis/particles/rules/rules.hpp"

namespace kinvis {

// Spawn sites per particle: enough that respawns in one grid cell rarely reuse a point.
size_t Simulation::spawnSiteCount(size_t particles) {
  return std::clamp<size_t>(4 * particles, 20000, 4000000);
}

Simulation::Simulation(std::shared_ptr<const Domain> domain, SimulationOptions options)
    : domain_(std::move(domain)), options_(options) {
  KINVIS_CHECK(domain_ != nullptr, "simulation needs a domain");
  if (options_.particles == 0) throw ParameterError("particles", "", "expected at least 1 particle");
  const size_t n = options_.particles;
  configureGrid();
  setSpeed(options_.speed > 0 ? options_.speed : kDefaultSpeedPerDiagonal * domain_->bounds().diagonal());
  for (const std::string& name : ruleNames()) rules_.push_back(makeRule(name));

  sites_ = domain_->spawnSites(spawnSiteCount(n), options_.seed);
  if (sites_.empty()) throw InputError("input", "", "no place for particles (empty particle transfer function?)");
  indexSites();

  particles_.resize(n);
  respawn_.assign(n, 0);
  for (size_t i = 0; i < n; ++i) {
    Rng rng(options_.seed, i, 0xb1a5);
    domain_->place(particles_, i, sites_[rng.below(sites_.size())], rng);
    particles_.id[i] = nextId_++;
    particles_.lifetime[i] = drawLifetime(rng);
    particles_.age[i] = particles_.lifetime[i] > 0 ? rng.uniform() * particles_.lifetime[i] : 0.f;
  }
  refresh();
}

Simulation::~Simulation() = default;

void Simulation::setSpeed(float speed) {
  // A step longer than the shape is across walks it round and round: `--speed 1e30` took 200 ms
  // a step of 10,000 particles, and means nothing.
  const float diagonal = domain_->bounds().diagonal();
  if (speed > diagonal) {
    ClassicOStream what;
    what.precision(6);
    what << speed << " world units a step is more than the shape is across (" << diagonal
         << "); expected at most that (the default is " << kDefaultSpeedPerDiagonal << " of it)";
    throw ParameterError("speed", "", what.str());
  }
  speed_ = speed;
}

void Simulation::configureGrid() {
  spacing_ = float(std::sqrt(domain_->area() / double(options_.particles)));
  if (!(spacing_ > 0)) throw InputError("input", "", "the surface has zero area; nothing to move on");
  grid_.configure(domain_->bounds(), std::max(options_.flockRadius, options_.repelRadius) * spacing_);
}

size_t Simulation::setDomain(std::shared_ptr<const Domain> domain, std::vector<SpawnSite> sites) {
  KINVIS_CHECK(domain != nullptr, "simulation needs a domain");
  if (sites.empty()) sites = domain->spawnSites(spawnSiteCount(options_.particles), options_.seed);
  if (sites.empty()) throw InputError("input", "", "no place for particles (empty particle transfer function?)");
  // Everything that can throw is done: the swap itself leaves a consistent state.
  domain_ = std::move(domain);
  sheets_.reset();
  configureGrid();
  sites_ = std::move(sites);
  indexSites();
  // The respawn stream depends on the step, so a swap at another step draws other sites.
  Rng rng(options_.seed, step_, 0x5d0a);
  size_t respawned = 0;
  for (size_t i = 0; i < particles_.size(); ++i) {
    if (domain_->admits(particles_, i)) continue;
    domain_->place(particles_, i, sites_[rng.below(sites_.size())], rng);
    particles_.id[i] = nextId_++;
    particles_.age[i] = 0;
    particles_.lifetime[i] = drawLifetime(rng);
    ++respawned;
  }
  respawns_ += respawned;
  refresh();
  return respawned;
}

float Simulation::drawLifetime(Rng& rng) const {
  return options_.lifetime > 0 ? options_.lifetime * (0.5f + rng.uniform()) : 0.f;
}

void Simulation::indexSites() {
  // Sort the sites by grid cell once: the cells are where density control looks for gaps.
  std::vector<std::pair<uint64_t, uint32_t>> keyed(sites_.size());
  for (size_t k = 0; k < sites_.size(); ++k) {
    const Vec3f& q = sites_[k].position;
    keyed[k] = {grid_.keyOf(q.x(), q.y(), q.z()), uint32_t(k)};
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<SpawnSite> sorted(sites_.size());
  siteCellKey_.clear();
  siteCellStart_.clear();
  for (size_t k = 0; k < keyed.size(); ++k) {
    sorted[k] = sites_[keyed[k].second];
    if (k == 0 || keyed[k].first != keyed[k - 1].first) {
      siteCellKey_.push_back(keyed[k].first);
      siteCellStart_.push_back(uint32_t(k));
    }
  }
  siteCellStart_.push_back(uint32_t(keyed.size()));
  sites_ = std::move(sorted);
  siteCurvature_.clear();  // sampled again on first use
  curvatureStrength_ = -1;
}

const std::vector<float>& Simulation::siteCurvatures() {
  if (!siteCurvature_.empty() || sites_.empty()) return siteCurvature_;
  // In chunks, so a large budget's millions of sites need no second particle set of that size.
  siteCurvature_.resize(sites_.size());
  constexpr size_t kChunk = 65536;
  ParticleSet probe;
  LocalFrames frames;
  for (size_t first = 0; first < sites_.size(); first += kChunk) {
    const size_t count = std::min(kChunk, sites_.size() - first);
    probe.resize(count);
    for (size_t k = 0; k < count; ++k) {
      Rng rng(options_.seed, first + k, 0xc0a7);
      domain_->place(probe, k, sites_[first + k], rng);
    }
    domain_->sampleFrames(probe, frames);
    for (size_t k = 0; k < count; ++k) {
      const float k1 = std::abs(frames.k1[k]);
      siteCurvature_[first + k] = std::isfinite(k1) ? k1 : 0.f;
    }
  }
  std::vector<float> sorted = siteCurvature_;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  typicalCurvature_ = sorted[sorted.size() / 2];
  return siteCurvature_;
}

float Simulation::typicalCurvature() {
  siteCurvatures();
  return typicalCurvature_;
}

void Simulation::updateCurvatureWeights() {
  const auto* density = dynamic_cast<const DensityRule*>(rule("density"));
  const float strength = density && density->enabled ? density->curvature : 0.f;
  if (!(strength > 0)) {
    curvatureStrength_ = 0;
    curvatureNorm_ = 1;
    cellCurvatureShare_.clear();
    charge_.clear();
    return;
  }
  if (strength != curvatureStrength_) {
    // Each cell's share of the budget: its area (sites) over the weight, so the steady state has
    // density proportional to 1 / weight; the norm is the area mean of 1 / weight.
    const std::vector<float>& k1 = siteCurvatures();
    const size_t cells = siteCellKey_.size();
    cellCurvatureShare_.assign(cells, 0.0);
    double sum = 0;
    for (size_t c = 0; c < cells; ++c) {
      for (uint32_t k = siteCellStart_[c]; k < siteCellStart_[c + 1]; ++k)
        cellCurvatureShare_[c] += 1.0 / density->curvatureWeight(k1[k], typicalCurvature_);
      sum += cellCurvatureShare_[c];
    }
    curvatureNorm_ = sites_.empty() ? 1.f : float(sum / double(sites_.size()));
    curvatureStrength_ = strength;
  }
  // Repulsion charges in proportion to the weight (the area each particle should cover): with
  // density ~ 1 / weight the charge density is even, so repulsion does not push particles back
  // into the curved regions the weights empty. A charge also widens the particle's repulsion
  // radius by its square root (its target spacing), capped so the radius stays within one grid
  // cell, where the neighbour pass looks.
  const float cell = std::max(options_.flockRadius, options_.repelRadius) / options_.repelRadius;
  const float maxCharge = cell * cell;
  const size_t n = particles_.size();
  charge_.resize(n);
  for (size_t i = 0; i < n; ++i)
    charge_[i] = std::min(maxCharge, density->curvatureWeight(frames_.k1[i], typicalCurvature_) * curvatureNorm_);
}

Rule* Simulation::rule(const std::string& name) {
  for (auto& r : rules_)
    if (r->name() == name) return r.get();
  return nullptr;
}

void Simulation::setEnabledRules(const std::vector<std::string>& names) {
  for (const std::string& name : names)
    if (name != "none" && !rule(name)) {
      std::string known;
      for (const auto& k : ruleNames()) known += (known.empty() ? "" : ", ") + k;
      throw ParameterError("rules", "", "unknown rule '" + name + "'; expected none or " + known);
    }
  for (auto& r : rules_)
    r->enabled = std::find(names.begin(), names.end(), r->name()) != names.end();
}

void Simulation::bin() {
  grid_.build(particles_.px.data(), particles_.py.data(), particles_.pz.data(), particles_.size(),
              order_);
  particles_.permute(order_);
  if (!sheets_ || sheetsRadius_ != grid_.cellSize()) {
    sheetsRadius_ = grid_.cellSize();
    sheets_ = domain_->sheets(sheetsRadius_);
  }
  sheets_->label(particles_, labels_);
}

void Simulation::refresh() {
  bin();
  refreshFrames();
  updateCurvatureWeights();
  computeNeighbors();
}

void Simulation::refreshFrames() {
  const auto* pcd = dynamic_cast<const PcdRule*>(rule("pcd"));
  frames_.wantGuide = pcd && pcd->enabled && pcd->fill > 0;  // the filling line field, if asked
  domain_->sampleFrames(particles_, frames_);
}

float Simulation::expectedDensity() const {
  // Integral of (1 - r^2/R^2)^2 over a disc of radius R at 1/spacing^2 particles per area.
  const float r = options_.flockRadius;
  return std::numbers::pi_v<float> * r * r / 3.f;
}

void Simulation::step() {
  refresh();
  std::fill(respawn_.begin(), respawn_.end(), uint8_t(0));
  RuleContext context{particles_, frames_,           sums_,    *domain_, spacing_,
                      step_,      options_.seed,     expectedDensity(), options_.lifetime,
                      respawn_,   removalWeight_,    curvatureStrength_ > 0 ? typicalCurvature_ : 0.f,
                      curvatureNorm_};
  for (auto& r : rules_)
    if (r->enabled) r->apply(context);
  domain_->advance(particles_, speed_);
  respawnMarked();
  for (float& a : particles_.age) a += 1.f;
  ++step_;
}

void Simulation::respawnMarked() {
  std::vector<uint32_t> marked;
  for (size_t i = 0; i < respawn_.size(); ++i)
    if (respawn_[i]) marked.push_back(uint32_t(i));
  if (marked.empty()) return;

  // Sec. IV-D: reborn where the density was lowest in the previous step. The grid still holds
  // that step's counts; a cell's deficit is its share of the budget (by area, over the density
  // rule's curvature weight when that is on) minus its count.
  const size_t cells = siteCellKey_.size();
  const bool curved = curvatureStrength_ > 0 && cellCurvatureShare_.size() == cells;
  std::vector<double> share(cells);
  double shareSum = 0;
  for (size_t c = 0; c < cells; ++c) {
    const double sites = curved ? cellCurvatureShare_[c] : siteCellStart_[c + 1] - siteCellStart_[c];
    const double weight = spawnWeight_ ? std::max(0.f, spawnWeight_(sites_[siteCellStart_[c]].position)) : 1.0;
    shareSum += share[c] = sites * weight;
  }
  std::vector<double> cumulative(cells);
  double total = 0;
  const double perShare = shareSum > 0 ? double(particles_.size()) / shareSum : 0.0;
  grid_.countsAt(siteCellKey_, siteCellCount_);
  for (size_t c = 0; c < cells; ++c) {
    total += std::max(0.0, perShare * share[c] - siteCellCount_[c]);
    cumulative[c] = total;
  }
  // Within the cell, the best of a few sites: the one furthest from the surviving particles
  // (Mitchell's best candidate), so a newborn does not land on top of a neighbour, whose
  // repulsion would then turn both away from the flow. The neighbours are the survivors around
  // (measured for every candidate at once, in parallel) and the particles born earlier in this
  // step in the same cell (else the newborns of one cell would all pick one spot). Each newborn
  // draws from its own stream (step, rank in this step), so no result depends on the threads.
  constexpr int kCandidates = 8;
  const size_t m = marked.size();
  std::vector<uint32_t> cellOf(m, ~0u), candidate(m * kCandidates);
  std::vector<float> clearance(m * kCandidates);
  const uint64_t salt = mix64(step_) ^ 0x4e5b;
#pragma omp parallel if (m >= 256)
  {
  std::vector<Vec3f> around;  // the survivors of the candidates' 27-cell block
  auto gather = [&](const Vec3f& q) {
    around.clear();
    for (const NeighborGrid::Row& row : grid_.rowsAround(q.x(), q.y(), q.z()))
      for (uint32_t j = grid_.cellBegin(row.first); j < grid_.cellBegin(row.last); ++j)
        if (!respawn_[j]) around.push_back(particles_.position(j));
  };
#pragma omp for schedule(dynamic, 32)
  for (size_t k = 0; k < m; ++k) {
    Rng rng(options_.seed, k, salt);
    size_t first = 0, count = sites_.size();  // no cell short of its share: anywhere by area
    if (total > 0) {
      const double target = rng.uniformDouble() * total;
      const size_t c = std::min<size_t>(
          std::upper_bound(cumulative.begin(), cumulative.end(), target) - cumulative.begin(), cells - 1);
      first = siteCellStart_[c], count = siteCellStart_[c + 1] - siteCellStart_[c];
      cellOf[k] = uint32_t(c);
    }
    // A site cell is a grid cell: its candidates share one block.
    if (cellOf[k] != ~0u) gather(sites_[first].position);
    for (int t = 0; t < kCandidates; ++t) {
      const uint32_t site = uint32_t(first + rng.below(count));
      const Vec3f q = sites_[site].position;
      if (cellOf[k] == ~0u) gather(q);
      float nearest2 = std::numeric_limits<float>::infinity();
      for (const Vec3f& o : around) nearest2 = std::min(nearest2, (o - q).squaredNorm());
      candidate[k * kCandidates + t] = site;
      clearance[k * kCandidates + t] = nearest2;
    }
  }
  }
  // The newborns of this step, chained per site cell (newest first), so each looks only at those
  // of its own cell.
  constexpr uint32_t kNone = ~0u;
  std::vector<Vec3f> bornAt;
  std::vector<uint32_t> bornNext, bornHead(cells, kNone);  // bornHead: site cell -> newest newborn
  for (size_t k = 0; k < m; ++k) {
    const uint32_t i = marked[k];
    const uint32_t first = cellOf[k] != kNone ? bornHead[cellOf[k]] : kNone;
    size_t site = candidate[k * kCandidates];
    float best = -1;
    for (int t = 0; t < kCandidates; ++t) {
      const uint32_t s = candidate[k * kCandidates + t];
      float d2 = clearance[k * kCandidates + t];
      for (uint32_t b = first; b != kNone; b = bornNext[b])
        d2 = std::min(d2, (bornAt[b] - sites_[s].position).squaredNorm());
      if (d2 > best) best = d2, site = s;
    }
    Rng rng(options_.seed, k, salt ^ 0x91ace);
    domain_->place(particles_, i, sites_[site], rng);
    if (cellOf[k] != kNone) {
      bornHead[cellOf[k]] = uint32_t(bornAt.size());
      bornAt.push_back(particles_.position(i));
      bornNext.push_back(first);
    }
    particles_.id[i] = nextId_++;
    particles_.age[i] = 0;
    particles_.lifetime[i] = drawLifetime(rng);
  }
  orientNewborns(marked);
  respawns_ += marked.size();
}

void Simulation::orientNewborns(const std::vector<uint32_t>& born) {
  // A newborn takes the local flow (Sec. IV-C's flock vector at its birthplace): the weighted
  // mean direction of the surviving surface neighbours within the flocking radius, so it moves
  // with the flock from its first step. Where the neighbours' directions cancel or there are
  // none, it follows the first principal direction (sign from its random draw) where that is
  // defined, else keeps the random direction. The grid and labels are this step's (positions
  // moved one step since: well inside the radius).
  if (born.empty() || grid_.cellCount() == 0) return;
  ParticleSet fresh;
  fresh.resize(born.size());
  for (size_t k = 0; k < born.size(); ++k) {
    const uint32_t i = born[k];
    fresh.setPosition(k, particles_.position(i));
    fresh.setDirection(k, particles_.direction(i));
    fresh.face[k] = particles_.face[i], fresh.u[k] = particles_.u[i], fresh.v[k] = particles_.v[i];
    fresh.iso[k] = particles_.iso[i], fresh.id[k] = particles_.id[i];
    fresh.age[k] = 0, fresh.lifetime[k] = particles_.lifetime[i];
  }
  LocalFrames frames;
  domain_->sampleFrames(fresh, frames);
  std::vector<uint32_t> labels;
  sheets_->label(fresh, labels);
  const float radius = options_.flockRadius * spacing_, radius2 = radius * radius;
#pragma omp parallel for schedule(dynamic, 32) if (born.size() >= 256)
  for (size_t k = 0; k < born.size(); ++k) {
    const Vec3f q = fresh.position(k), normal = frames.normal(k);
    Vec3f flock = Vec3f::Zero();
    float weights = 0;
    for (const NeighborGrid::Row& row : grid_.rowsAround(q.x(), q.y(), q.z()))
      for (uint32_t j = grid_.cellBegin(row.first); j < grid_.cellBegin(row.last); ++j) {
        if (respawn_[j]) continue;  // reborn this step: no flow of its own yet
        const Vec3f e = particles_.position(j) - q;
        const float r2 = e.squaredNorm();
        if (!(r2 < radius2)) continue;
        if (labels_[j] != labels[k] && !sheets_->touch(labels[k], labels_[j])) continue;
        const float w = 1.f - std::sqrt(r2) / radius;
        flock += w * particles_.direction(j);
        weights += w;
      }
    flock -= flock.dot(normal) * normal;
    Vec3f d;
    if (weights > 0 && flock.norm() > 0.1f * weights) {
      d = flock;
    } else if (frames.anisotropy[k] > 0.2f) {
      d = frames.pcd(k);
      if (d.dot(fresh.direction(k)) < 0) d = -d;
    } else {
      continue;
    }
    setTangentDirection(particles_, born[k], d, normal);
  }
}

}  // namespace kinvis
