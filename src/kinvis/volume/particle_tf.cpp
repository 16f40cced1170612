#include "kinvis/volume/particle_tf.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "kinvis/core/classic_numbers.hpp"
#include "kinvis/core/error.hpp"
#include "kinvis/volume/scalar_volume.hpp"

namespace kinvis {

ParticleTransferFunction::ParticleTransferFunction(std::vector<double> scalars, std::vector<double> weights)
    : x_(std::move(scalars)), w_(std::move(weights)) {
  findBands();
}

ParticleTransferFunction ParticleTransferFunction::fromTransferFunction(const TransferFunction& tf) {
  std::vector<double> x, w;
  for (const auto& p : tf.points()) x.push_back(p.scalar), w.push_back(p.rgba.w());
  return ParticleTransferFunction(std::move(x), std::move(w));
}

ParticleTransferFunction ParticleTransferFunction::narrow(std::vector<double> isovalues, double halfWidth) {
  std::sort(isovalues.begin(), isovalues.end());
  std::vector<double> x, w;
  for (double v : isovalues) {
    if (!x.empty() && v - halfWidth <= x.back()) continue;  // overlapping peaks merge
    x.insert(x.end(), {v - halfWidth, v, v + halfWidth});
    w.insert(w.end(), {0.0, 1.0, 0.0});
  }
  return ParticleTransferFunction(std::move(x), std::move(w));
}

ParticleTransferFunction ParticleTransferFunction::everywhere(double lo, double hi) {
  KINVIS_CHECK(lo < hi, "an all-values PTF needs a non-empty value range");
  return ParticleTransferFunction({lo, hi}, {1.0, 1.0});
}

ParticleTransferFunction ParticleTransferFunction::everywhere(const ScalarVolume& volume) {
  const auto [lo, hi] = volume.valueRange();
  if (!(hi > lo)) throw InputError(volume.source, "", "expected a volume with more than one value");
  return everywhere(lo, hi);
}

std::string ParticleTransferFunction::toText() const {
  ClassicOStream out;
  out.precision(17);
  out << "kinvis-tf 1\nabsolute\n# scalar weight: the particle transfer function (Sec. IV-D)\n";
  for (size_t i = 0; i < x_.size(); ++i) out << x_[i] << ' ' << w_[i] << '\n';
  return out.str();
}

void ParticleTransferFunction::findBands() {
  bands_.clear();
  // A segment is in the support when either end is > 0; a zero-weight point splits bands.
  for (size_t i = 0; i + 1 < x_.size(); ++i) {
    if (!(x_[i + 1] > x_[i]) || std::max(w_[i], w_[i + 1]) <= 0) continue;
    if (!bands_.empty() && bands_.back().second == x_[i] && w_[i] > 0)
      bands_.back().second = x_[i + 1];
    else
      bands_.emplace_back(x_[i], x_[i + 1]);
  }
}

double ParticleTransferFunction::at(double s) const {
  if (x_.size() < 2 || !(s >= x_.front()) || !(s <= x_.back())) return 0;
  size_t hi = 1;
  while (hi + 1 < x_.size() && x_[hi] < s) ++hi;
  const double len = x_[hi] - x_[hi - 1];
  if (!(len > 0)) return w_[hi];
  return w_[hi - 1] + (s - x_[hi - 1]) / len * (w_[hi] - w_[hi - 1]);
}

double ParticleTransferFunction::integral(double a, double b) const {
  double sum = 0;
  for (size_t i = 0; i + 1 < x_.size(); ++i) {
    const double x0 = x_[i], x1 = x_[i + 1];
    if (!(x1 > x0)) continue;
    const double lo = std::max(a, x0), hi = std::min(b, x1);
    if (!(hi > lo)) continue;
    const double k = (w_[i + 1] - w_[i]) / (x1 - x0);
    sum += 0.5 * ((w_[i] + k * (lo - x0)) + (w_[i] + k * (hi - x0))) * (hi - lo);
  }
  return sum;
}

double ParticleTransferFunction::sampleIn(double a, double b, double u) const {
  const double total = integral(a, b);
  if (!(total > 0)) return 0.5 * (a + b);
  double remaining = std::clamp(u, 0.0, 1.0) * total;
  double last = 0.5 * (a + b);
  for (size_t i = 0; i + 1 < x_.size(); ++i) {
    const double x0 = x_[i], x1 = x_[i + 1];
    if (!(x1 > x0)) continue;
    const double lo = std::max(a, x0), hi = std::min(b, x1);
    if (!(hi > lo)) continue;
    const double k = (w_[i + 1] - w_[i]) / (x1 - x0);
    const double wa = w_[i] + k * (lo - x0), wb = w_[i] + k * (hi - x0);
    const double piece = 0.5 * (wa + wb) * (hi - lo);
    if (piece <= 0) continue;
    last = hi;
    if (remaining <= piece) {
      // Solve wa t + k t^2 / 2 = remaining for t in [0, hi - lo] (stable for k -> 0).
      const double disc = std::max(0.0, wa * wa + 2 * k * remaining);
      const double denom = wa + std::sqrt(disc);
      const double t = denom > 0 ? 2 * remaining / denom : 0.0;
      return std::clamp(lo + t, lo, hi);
    }
    remaining -= piece;
  }
  return last;
}

int ParticleTransferFunction::bandOf(double s) const {
  for (size_t b = 0; b < bands_.size(); ++b)
    if (s >= bands_[b].first && s <= bands_[b].second) return int(b);
  return -1;
}

std::pair<double, double> ParticleTransferFunction::support() const {
  if (bands_.empty()) return {1.0, 0.0};
  return {bands_.front().first, bands_.back().second};
}

ParticleTransferFunction makeParticleTf(const ScalarVolume& volume, const std::vector<double>& isos,
                                        const std::string& ptfPath) {
  const auto [lo, hi] = volume.valueRange();
  const double range = std::max(double(hi) - double(lo), 1e-30);
  if (!isos.empty()) {
    for (double v : isos)
      if (!(v > lo && v < hi))
        throw ParameterError("iso", "", "expected an isovalue inside the volume's value range (" +
                                          std::to_string(lo) + ", " + std::to_string(hi) + "), got " +
                                          std::to_string(v));
    return ParticleTransferFunction::narrow(isos, 1e-4 * range);
  }
  if (!ptfPath.empty()) {
    const TransferFunction tf = TransferFunction::load(ptfPath).resolve(lo, hi);
    ParticleTransferFunction ptf = ParticleTransferFunction::fromTransferFunction(tf);
    const auto [slo, shi] = ptf.support();
    if (ptf.empty() || shi <= lo || slo >= hi)
      throw InputError(ptfPath, "", "expected a PTF with a non-zero weight inside the volume's value range (" +
                                        std::to_string(lo) + ", " + std::to_string(hi) + ")");
    return ptf;
  }
  const double iso = volume.defaultIso();
  return ParticleTransferFunction::narrow({iso}, 1e-4 * range);
}

}  // namespace kinvis
