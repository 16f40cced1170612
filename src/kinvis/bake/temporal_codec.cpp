// Encoder and CPU decoder of the temporal volume codec (Sec. V-B; Lum, Ma and Clyne 2001).
#include "kinvis/bake/temporal_codec.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include "kinvis/bake/temporal_codec_internal.hpp"
#include "kinvis/core/error.hpp"
#include "kinvis/core/parallel.hpp"

namespace kinvis {

namespace {

/// Voxels per chunk of the variance sums; fixed, so the sums do not depend on the thread count.
constexpr size_t kStatChunk = 1 << 14;
/// Coefficients whose variance is below this are constant over the block (intensity units^2).
constexpr double kConstantVariance = 1e-8;

/// Orthonormal DCT-II basis of length n: basis[k * n + t].
std::vector<double> dctBasis(int n) {
  std::vector<double> basis(size_t(n) * n);
  for (int k = 0; k < n; ++k) {
    const double alpha = std::sqrt((k == 0 ? 1.0 : 2.0) / n);
    for (int t = 0; t < n; ++t)
      basis[size_t(k) * n + t] = alpha * std::cos(std::numbers::pi * (2 * t + 1) * k / (2.0 * n));
  }
  return basis;
}

/// Per-coefficient statistics over all voxels of a block.
struct CoefficientStats {
  double mean = 0, variance = 0;
  float lo = 0, hi = 0;
};

CoefficientStats statistics(const float* c, size_t n) {
  const size_t chunks = (n + kStatChunk - 1) / kStatChunk;
  std::vector<double> sum(chunks), sum2(chunks);
  std::vector<float> lo(chunks), hi(chunks);
#pragma omp parallel for schedule(static)
  for (size_t ch = 0; ch < chunks; ++ch) {
    double s = 0, s2 = 0;
    float l = c[ch * kStatChunk], h = l;
    for (size_t v = ch * kStatChunk; v < std::min(n, (ch + 1) * kStatChunk); ++v) {
      s += c[v], s2 += double(c[v]) * c[v];
      l = std::min(l, c[v]), h = std::max(h, c[v]);
    }
    sum[ch] = s, sum2[ch] = s2, lo[ch] = l, hi[ch] = h;
  }
  CoefficientStats st;
  double s = 0, s2 = 0;
  st.lo = lo[0], st.hi = hi[0];
  for (size_t ch = 0; ch < chunks; ++ch) {
    s += sum[ch], s2 += sum2[ch];
    st.lo = std::min(st.lo, lo[ch]), st.hi = std::max(st.hi, hi[ch]);
  }
  st.mean = s / double(n);
  st.variance = std::max(0.0, s2 / double(n) - st.mean * st.mean);
  return st;
}

/// Bits per coefficient, summing to at most `budget` (equal unless all coefficients are constant).
std::vector<int> allocateBits(const std::vector<CoefficientStats>& stats, int budget) {
  const int n = int(stats.size());
  std::vector<int> bits(n, 0);
  std::vector<bool> active(n);
  int activeCount = 0;
  double logSum = 0;
  for (int k = 0; k < n; ++k) {
    active[k] = stats[k].variance > kConstantVariance;
    if (active[k]) ++activeCount, logSum += std::log2(stats[k].variance);
  }
  if (activeCount == 0) return bits;
  // The classic rule: b_k = mean bits + 1/2 log2(var_k / geometric mean of the variances).
  const double meanBits = double(budget) / activeCount, logGeoMean = logSum / activeCount;
  int total = 0;
  for (int k = 0; k < n; ++k) {
    if (!active[k]) continue;
    const double b = meanBits + 0.5 * (std::log2(stats[k].variance) - logGeoMean);
    bits[k] = std::clamp(int(std::lround(b)), 0, 16);
    total += bits[k];
  }
  // Greedy correction: a bit goes to (or comes from) the coefficient whose distortion var 4^-b it
  // changes most (least); ties go to the lower frequency.
  auto distortion = [&](int k, int b) { return stats[k].variance * std::ldexp(1.0, -2 * b); };
  while (total > budget) {
    int best = -1;
    for (int k = 0; k < n; ++k)
      if (bits[k] > 0 && (best < 0 || distortion(k, bits[k]) < distortion(best, bits[best])))
        best = k;
    --bits[best], --total;
  }
  while (total < budget) {
    int best = -1;
    for (int k = 0; k < n; ++k)
      if (active[k] && bits[k] < 16 &&
          (best < 0 || distortion(k, bits[k]) > distortion(best, bits[best])))
        best = k;
    if (best < 0) break;
    ++bits[best], ++total;
  }
  return bits;
}

/// Uniform quantizer of 2^bits levels over [lo, hi], shifted so that 0 is a level when inside.
void chooseQuantizer(const CoefficientStats& st, CoefficientPlane& plane) {
  if (plane.bits == 0) {
    plane.offset = float(st.mean), plane.scale = 0;
    return;
  }
  const double maxLevel = std::ldexp(1.0, plane.bits) - 1;
  const double lo = st.lo, hi = st.hi;
  double offset = lo, scale = (hi - lo) / maxLevel;
  if (lo < 0 && hi > 0) {
    if (plane.bits == 1) {
      // Two levels: zero and the extreme of larger magnitude.
      offset = hi >= -lo ? 0.0 : lo, scale = hi >= -lo ? hi : -lo;
    } else {
      // One level of slack lets the grid move by up to a step so that it holds 0 exactly.
      scale = (hi - lo) / (maxLevel - 1);
      offset = std::floor(lo / scale) * scale;
    }
  }
  plane.offset = float(offset), plane.scale = float(scale);
}

/// Quantizes plane c (n voxels) into words (planeWords(n, bits) of them), 32 voxels at a time so
/// that each group owns whole words.
void packPlane(const float* c, size_t n, const CoefficientPlane& plane, uint32_t* words) {
  const int b = plane.bits;
  const double maxLevel = std::ldexp(1.0, b) - 1;
  const double inverse = plane.scale > 0 ? 1.0 / plane.scale : 0.0;
  const size_t groups = (n + 31) / 32;
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (size_t g = 0; g < groups; ++g) {
    uint64_t buffer = 0;
    int filled = 0;
    size_t w = g * size_t(b);
    const size_t end = std::min(n, (g + 1) * 32);
    for (size_t v = g * 32; v < end; ++v) {
      const double level = std::nearbyint((c[v] - plane.offset) * inverse);
      buffer |= uint64_t(std::clamp(level, 0.0, maxLevel)) << filled;
      filled += b;
      if (filled >= 32) {
        words[w++] = uint32_t(buffer);
        buffer >>= 32, filled -= 32;
      }
    }
    if (filled > 0) words[w] = uint32_t(buffer);
  }
}

void checkOptions(const TemporalCodecOptions& o) {
  if (o.ratio != 1 && o.ratio != 2 && o.ratio != 4 && o.ratio != 8)
    throw InputError("ratio", "", "expected 1, 2, 4 or 8, got " + std::to_string(o.ratio));
  if (o.blockFrames < 1 || o.blockFrames > kMaxBlockFrames)
    throw InputError("blockFrames", "",
                     "expected 1.." + std::to_string(kMaxBlockFrames) + " frames per block, got " +
                         std::to_string(o.blockFrames));
}

}  // namespace

size_t EncodedVolumeSequence::byteSize() const {
  size_t bytes = detail::kSequenceHeaderBytes + 4 * words_.size();
  for (const TemporalBlock& block : blocks_) bytes += detail::blockHeaderBytes(block.frameCount);
  return bytes;
}

FrameDecodeTerms EncodedVolumeSequence::frameTerms(int frame) const {
  KINVIS_CHECK(ratio_ > 1 && frame >= 0 && frame < frameCount_, "frame out of range");
  const TemporalBlock& block = blocks_[size_t(frame / blockFrames_)];
  const int n = block.frameCount, t = frame - block.firstFrame;
  FrameDecodeTerms terms;
  terms.blockWord = block.wordOffset, terms.blockWords = block.wordCount;
  double base = 0;
  for (int k = 0; k < n; ++k) {
    const CoefficientPlane& plane = block.planes[size_t(k)];
    const double alpha = std::sqrt((k == 0 ? 1.0 : 2.0) / n);
    const double basis = alpha * std::cos(std::numbers::pi * (2 * t + 1) * k / (2.0 * n));
    base += double(plane.offset) * basis;
    if (plane.bits > 0)
      terms.terms.push_back(
          {plane.bits, float(double(plane.scale) * basis), block.wordOffset + plane.wordOffset});
  }
  terms.base = float(base);
  return terms;
}

EncodedVolumeSequence encodeVolumeSequence(const uint8_t* frames, Vec3i dims, int frameCount,
                                           const TemporalCodecOptions& options) {
  checkOptions(options);
  KINVIS_CHECK(dims.minCoeff() > 0 && frameCount > 0, "empty volume sequence");
  EncodedVolumeSequence s;
  s.dims_ = dims, s.frameCount_ = frameCount;
  s.ratio_ = options.ratio, s.blockFrames_ = options.blockFrames;
  const size_t n = s.voxelCount();
  // The GPU decoder addresses bits with 32-bit integers.
  KINVIS_CHECK(n <= (size_t(1) << 28), "more than 2^28 voxels per frame");
  if (options.ratio == 1) {
    s.words_.assign(detail::rawWords(n, frameCount), 0);
    std::memcpy(s.words_.data(), frames, n * size_t(frameCount));
    return s;
  }
  const int b = options.blockFrames;
  for (int first = 0; first < frameCount; first += b) {
    TemporalBlock block;
    block.firstFrame = first, block.frameCount = std::min(b, frameCount - first);
    block.planes.resize(size_t(block.frameCount));
    s.blocks_.push_back(std::move(block));
  }
  std::vector<float> coefficients;
  std::vector<std::vector<CoefficientStats>> stats(s.blocks_.size());
  // Pass 1 per block: DCT, statistics, bits and quantizers; the layout needs every block's bits.
  // Pass 2 packs; the coefficients are recomputed there rather than kept for all blocks at once.
  auto transform = [&](const TemporalBlock& block) {
    const int len = block.frameCount;
    const std::vector<double> basis = dctBasis(len);
    coefficients.resize(n * size_t(len));
    const uint8_t* first = frames + size_t(block.firstFrame) * n;
#pragma omp parallel for schedule(static)
    for (size_t v = 0; v < n; ++v) {
      double x[kMaxBlockFrames];
      for (int t = 0; t < len; ++t) x[t] = first[size_t(t) * n + v];
      for (int k = 0; k < len; ++k) {
        double c = 0;
        for (int t = 0; t < len; ++t) c += basis[size_t(k) * len + t] * x[t];
        coefficients[size_t(k) * n + v] = float(c);
      }
    }
  };
  for (size_t bi = 0; bi < s.blocks_.size(); ++bi) {
    TemporalBlock& block = s.blocks_[bi];
    transform(block);
    const int len = block.frameCount;
    for (int k = 0; k < len; ++k)
      stats[bi].push_back(statistics(coefficients.data() + size_t(k) * n, n));
    const std::vector<int> bits = allocateBits(stats[bi], 8 * len / options.ratio);
    for (int k = 0; k < len; ++k) {
      block.planes[size_t(k)].bits = bits[size_t(k)];
      chooseQuantizer(stats[bi][size_t(k)], block.planes[size_t(k)]);
    }
  }
  s.words_.assign(detail::layOutBlocks(s.blocks_, n), 0);
  for (const TemporalBlock& block : s.blocks_) {
    transform(block);
    for (int k = 0; k < block.frameCount; ++k) {
      const CoefficientPlane& plane = block.planes[size_t(k)];
      if (plane.bits > 0)
        packPlane(coefficients.data() + size_t(k) * n, n, plane,
                  s.words_.data() + block.wordOffset + plane.wordOffset);
    }
  }
  return s;
}

void decodeFrame(const EncodedVolumeSequence& sequence, int frame, uint8_t* out) {
  KINVIS_CHECK(frame >= 0 && frame < sequence.frameCount(), "frame out of range");
  const size_t n = sequence.voxelCount();
  const uint32_t* words = sequence.words().data();
  if (sequence.ratio() == 1) {
    std::memcpy(out, reinterpret_cast<const uint8_t*>(words) + size_t(frame) * n, n);
    return;
  }
  const FrameDecodeTerms terms = sequence.frameTerms(frame);
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (size_t v = 0; v < n; ++v) {
    float value = terms.base;
    for (const FrameDecodeTerms::Term& term : terms.terms) {
      const size_t pos = v * size_t(term.bits);
      const uint32_t* w = words + term.wordBegin + (pos >> 5);
      const unsigned shift = unsigned(pos & 31);
      uint32_t q = w[0] >> shift;
      if (shift + unsigned(term.bits) > 32) q |= w[1] << (32 - shift);
      q &= (1u << term.bits) - 1u;
      value += float(q) * term.factor;
    }
    out[v] = uint8_t(std::clamp(std::floor(value + 0.5f), 0.0f, 255.0f));
  }
}

}  // namespace kinvis
