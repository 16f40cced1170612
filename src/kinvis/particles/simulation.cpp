#include "kinvis/particles/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "kinvis/core/error.hpp"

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
  speed_ = options_.speed > 0 ? options_.speed : kDefaultSpeedPerDiagonal * domain_->bounds().diagonal();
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
  domain_->sampleFrames(particles_, frames_);
  computeNeighbors();
}

void Simulation::refreshFrames() { domain_->sampleFrames(particles_, frames_); }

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
                      respawn_,   removalWeight_};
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
  // that step's counts; a cell's deficit is its share of the budget (by area) minus its count.
  const size_t cells = siteCellKey_.size();
  std::vector<double> share(cells);
  double shareSum = 0;
  for (size_t c = 0; c < cells; ++c) {
    const double sites = siteCellStart_[c + 1] - siteCellStart_[c];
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
  Rng rng(options_.seed, step_, 0x4e5b);
  for (uint32_t i : marked) {
    size_t site;
    if (total > 0) {
      const double target = rng.uniformDouble() * total;
      const size_t c = std::min<size_t>(
          std::upper_bound(cumulative.begin(), cumulative.end(), target) - cumulative.begin(), cells - 1);
      site = siteCellStart_[c] + rng.below(siteCellStart_[c + 1] - siteCellStart_[c]);
    } else {  // no cell short of its share: anywhere by area
      site = rng.below(sites_.size());
    }
    domain_->place(particles_, i, sites_[site], rng);
    particles_.id[i] = nextId_++;
    particles_.age[i] = 0;
    particles_.lifetime[i] = drawLifetime(rng);
  }
  respawns_ += marked.size();
}

}  // namespace kinvis
