// The temporal codec's file format. All fields little-endian:
//   "KVTC", u32 version, i32 dims x y z, i32 frames, i32 ratio, i32 blockFrames, i32 blocks,
//   u64 words; per block: i32 first frame, i32 L, then per coefficient i32 bits, f32 offset,
//   f32 scale; then the words. Plane and block positions follow from the header (layOutBlocks).
#include <algorithm>
#include <bit>
#include <cmath>
#include <istream>
#include <ostream>

#include "kinvis/bake/temporal_codec.hpp"
#include "kinvis/bake/temporal_codec_internal.hpp"
#include "kinvis/core/error.hpp"

namespace kinvis {

namespace {

constexpr char kMagic[4] = {'K', 'V', 'T', 'C'};
constexpr uint32_t kCodecVersion = 1;
/// Largest frame the reader accepts, voxels (the encoder's limit).
constexpr int64_t kMaxVoxels = int64_t(1) << 28;

void put32(std::ostream& out, uint32_t v) {
  const char b[4] = {char(v), char(v >> 8), char(v >> 16), char(v >> 24)};
  out.write(b, 4);
}

/// Reads little-endian fields and says where a problem is.
class Reader {
 public:
  Reader(std::istream& in, const std::string& source) : in_(in), source_(source) {}
  uint32_t u32(const char* what) {
    unsigned char b[4];
    bytes(b, 4, what);
    return uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24;
  }
  int32_t i32(const char* what) { return int32_t(u32(what)); }
  float f32(const char* what) { return std::bit_cast<float>(u32(what)); }
  uint64_t u64(const char* what) {
    const uint64_t lo = u32(what);
    return lo | uint64_t(u32(what)) << 32;
  }
  void bytes(void* to, size_t count, const char* what) {
    in_.read(static_cast<char*>(to), std::streamsize(count));
    if (size_t(in_.gcount()) != count)
      fail("truncated: expected " + std::string(what), offset_ + size_t(in_.gcount()));
    offset_ += count;
  }
  [[noreturn]] void fail(const std::string& what) { fail(what, offset_); }
  [[noreturn]] void fail(const std::string& what, size_t at) {
    throw InputError(source_, "byte " + std::to_string(at), what);
  }

 private:
  std::istream& in_;
  const std::string& source_;
  size_t offset_ = 0;
};

}  // namespace

void writeEncodedSequence(const EncodedVolumeSequence& s, std::ostream& out) {
  out.write(kMagic, 4);
  put32(out, kCodecVersion);
  for (int a = 0; a < 3; ++a) put32(out, uint32_t(s.dims()[a]));
  put32(out, uint32_t(s.frameCount()));
  put32(out, uint32_t(s.ratio()));
  put32(out, uint32_t(s.blockFrames()));
  put32(out, uint32_t(s.blocks().size()));
  const uint64_t words = s.words().size();
  put32(out, uint32_t(words)), put32(out, uint32_t(words >> 32));
  for (const TemporalBlock& block : s.blocks()) {
    put32(out, uint32_t(block.firstFrame));
    put32(out, uint32_t(block.frameCount));
    for (const CoefficientPlane& plane : block.planes) {
      put32(out, uint32_t(plane.bits));
      put32(out, std::bit_cast<uint32_t>(plane.offset));
      put32(out, std::bit_cast<uint32_t>(plane.scale));
    }
  }
  if constexpr (std::endian::native == std::endian::little) {
    out.write(reinterpret_cast<const char*>(s.words().data()), std::streamsize(4 * words));
  } else {
    for (uint32_t w : s.words()) put32(out, w);
  }
}

EncodedVolumeSequence readEncodedSequence(std::istream& in, const std::string& source) {
  Reader r(in, source);
  char magic[4];
  r.bytes(magic, 4, "the magic \"KVTC\"");
  if (!std::equal(magic, magic + 4, kMagic))
    r.fail("not a kinvis encoded volume sequence (expected the magic \"KVTC\")", 0);
  const uint32_t version = r.u32("the format version");
  if (version > kCodecVersion)
    r.fail("format version " + std::to_string(version) + " is newer than this kinvis reads (" +
           std::to_string(kCodecVersion) + "); update kinvis");
  if (version == 0) r.fail("format version 0 does not exist; expected 1");
  EncodedVolumeSequence s;
  for (int a = 0; a < 3; ++a) s.dims_[a] = r.i32("the dimensions");
  s.frameCount_ = r.i32("the frame count");
  s.ratio_ = r.i32("the ratio");
  s.blockFrames_ = r.i32("the frames per block");
  const int32_t blockCount = r.i32("the block count");
  const uint64_t wordCount = r.u64("the word count");
  // Each factor checked before the product: three int32 sizes overflow int64 together
  // (fuzz_bake_temporal_codec: signed overflow, undefined behaviour).
  if (s.dims_.minCoeff() < 1 || s.dims_.maxCoeff() > kMaxVoxels ||
      double(s.dims_.x()) * s.dims_.y() * s.dims_.z() > double(kMaxVoxels))
    r.fail("inconsistent header: expected dimensions >= 1 and at most 2^28 voxels");
  if (s.frameCount_ < 1) r.fail("inconsistent header: expected at least one frame");
  if (s.ratio_ != 1 && s.ratio_ != 2 && s.ratio_ != 4 && s.ratio_ != 8)
    r.fail("inconsistent header: expected ratio 1, 2, 4 or 8, got " + std::to_string(s.ratio_));
  if (s.blockFrames_ < 1 || s.blockFrames_ > kMaxBlockFrames)
    r.fail("inconsistent header: expected 1..64 frames per block");
  const size_t n = s.voxelCount();
  const int expectedBlocks =
      s.ratio_ == 1 ? 0 : (s.frameCount_ + s.blockFrames_ - 1) / s.blockFrames_;
  if (blockCount != expectedBlocks)
    r.fail("inconsistent header: expected " + std::to_string(expectedBlocks) + " blocks, got " +
           std::to_string(blockCount));
  for (int b = 0; b < blockCount; ++b) {
    TemporalBlock block;
    block.firstFrame = r.i32("a block header");
    block.frameCount = r.i32("a block header");
    const int expectedFrames = std::min(s.blockFrames_, s.frameCount_ - b * s.blockFrames_);
    if (block.firstFrame != b * s.blockFrames_ || block.frameCount != expectedFrames)
      r.fail("inconsistent header: block " + std::to_string(b) + " should hold frames " +
             std::to_string(b * s.blockFrames_) + ".." +
             std::to_string(b * s.blockFrames_ + expectedFrames - 1));
    int bits = 0;
    for (int k = 0; k < block.frameCount; ++k) {
      CoefficientPlane plane;
      plane.bits = r.i32("a coefficient header");
      plane.offset = r.f32("a coefficient header");
      plane.scale = r.f32("a coefficient header");
      if (plane.bits < 0 || plane.bits > 16)
        r.fail("inconsistent header: expected 0..16 bits per coefficient");
      if (!std::isfinite(plane.offset) || !std::isfinite(plane.scale))
        r.fail("inconsistent header: expected finite coefficient offset and scale");
      bits += plane.bits;
      block.planes.push_back(plane);
    }
    if (bits > 8 * block.frameCount / s.ratio_)
      r.fail("inconsistent header: block " + std::to_string(b) + " uses more bits than ratio " +
             std::to_string(s.ratio_) + " allows");
    s.blocks_.push_back(std::move(block));
  }
  const size_t expectedWords =
      s.ratio_ == 1 ? detail::rawWords(n, s.frameCount_) : detail::layOutBlocks(s.blocks_, n);
  if (wordCount != expectedWords)
    r.fail("inconsistent header: expected " + std::to_string(expectedWords) + " data words, got " +
           std::to_string(wordCount));
  s.words_.resize(expectedWords);
  r.bytes(s.words_.data(), 4 * expectedWords, "the data words");
  if constexpr (std::endian::native != std::endian::little)
    for (uint32_t& w : s.words_)
      w = (w >> 24) | ((w >> 8) & 0xff00u) | ((w << 8) & 0xff0000u) | (w << 24);
  return s;
}

}  // namespace kinvis
