#pragma once
// Temporal compression of time-varying R8 volumes (particle textures, Sec. V-B), after Lum, Ma and
// Clyne 2001: the paper compresses its volume particle textures by up to 8x.
//
// Scheme. Frames are cut into blocks of B = blockFrames consecutive frames (the last block holds
// the remaining L <= B frames, so 64-frame loops and odd counts like 10 both work). Per voxel, the
// block's L samples get an orthonormal DCT-II. At ratio R the block has a budget of 8*L/R bits per
// voxel, spread over its L coefficients by the classic bit allocation from the coefficient
// variances over all voxels, b_k = b + 1/2 log2(var_k / geometric mean of var) with b = budget /
// (number of non-constant coefficients), rounded, clamped to [0, 16] and then adjusted greedily
// (largest distortion var_k 4^-b_k first) until the bits add up to the budget. A coefficient with
// b_k bits is quantized uniformly over its range across voxels (offset and scale stored per block;
// the grid is shifted so that a zero coefficient, i.e. an empty voxel, is exact); one with 0 bits
// is dropped and decodes as its mean. Each kept coefficient is a bit-packed plane of b_k bits per
// voxel (x fastest), starting on a 32-bit word; each block starts on a 256-byte boundary, so a GPU
// can bind one block alone.
// At ratio 1 the frames are stored as they are: the round trip is byte-exact for any data.
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "kinvis/core/types.hpp"

namespace kinvis {

/// How a volume sequence is compressed.
struct TemporalCodecOptions {
  int ratio = 1;        ///< compression against 8-bit frames: 1, 2, 4 or 8
  int blockFrames = 8;  ///< frames per DCT block, 1..kMaxBlockFrames
};

/// Longest DCT block, frames (bounds the GPU decoder's per-frame uniforms).
inline constexpr int kMaxBlockFrames = 64;
/// Alignment of every block's first word in EncodedVolumeSequence::words(), bytes.
inline constexpr size_t kBlockAlignBytes = 256;

/// One DCT coefficient of a block: its bits per voxel and its dequantization.
struct CoefficientPlane {
  int bits = 0;             ///< bits per voxel, 0..16 (0: dropped, decodes as `offset`)
  float offset = 0;         ///< value of quantized level 0 (the mean when dropped), intensity units
  float scale = 0;          ///< step between quantized levels, intensity units
  uint32_t wordOffset = 0;  ///< first word of the plane, counted from the block's first word
};

/// One block of consecutive frames compressed together.
struct TemporalBlock {
  int firstFrame = 0;                    ///< first frame of the block
  int frameCount = 0;                    ///< frames in the block, L
  size_t wordOffset = 0;                 ///< first word of the block in words()
  size_t wordCount = 0;                  ///< words the block's planes use (padded to alignment)
  std::vector<CoefficientPlane> planes;  ///< L coefficients, DCT order (DC first)
};

/// What reconstructs one frame: value(v) = base + sum over terms of q_k(v) * factor_k, rounded.
/// The CPU and GPU decoders both evaluate exactly this, in this order, in float.
struct FrameDecodeTerms {
  /// One kept coefficient plane's contribution to the frame.
  struct Term {
    int bits = 0;          ///< bits per voxel of the plane
    float factor = 0;      ///< dequantization scale times the frame's DCT basis value
    size_t wordBegin = 0;  ///< first word of the plane in words()
  };
  float base = 0;           ///< sum of offset times basis over all coefficients, intensity units
  size_t blockWord = 0;     ///< first word of the frame's block in words()
  size_t blockWords = 0;    ///< words of the frame's block
  std::vector<Term> terms;  ///< kept planes, DCT order
};

/// A compressed sequence of R8 volumes; see the scheme at the top of this file.
class EncodedVolumeSequence {
 public:
  EncodedVolumeSequence() = default;
  /// Voxels per axis of every frame.
  Vec3i dims() const { return dims_; }
  /// Number of frames.
  int frameCount() const { return frameCount_; }
  /// Compression against 8-bit frames: 1, 2, 4 or 8.
  int ratio() const { return ratio_; }
  /// Frames per DCT block (the last block may be shorter).
  int blockFrames() const { return blockFrames_; }
  /// Voxels per frame.
  size_t voxelCount() const { return size_t(dims_.x()) * size_t(dims_.y()) * size_t(dims_.z()); }
  /// Bytes of the serialized sequence (header and data), as writeEncodedSequence writes it.
  size_t byteSize() const;
  /// byteSize() / frameCount(), bytes per frame.
  double bytesPerFrame() const { return frameCount_ ? double(byteSize()) / frameCount_ : 0.0; }
  /// The blocks (empty at ratio 1).
  const std::vector<TemporalBlock>& blocks() const { return blocks_; }
  /// The data: bit-packed planes, or at ratio 1 the raw frames, little-endian bytes in words.
  const std::vector<uint32_t>& words() const { return words_; }
  /// How frame `frame` is reconstructed (ratio > 1), shared by the CPU and GPU decoders.
  FrameDecodeTerms frameTerms(int frame) const;

 private:
  friend EncodedVolumeSequence encodeVolumeSequence(const uint8_t*, Vec3i, int,
                                                    const TemporalCodecOptions&);
  friend EncodedVolumeSequence readEncodedSequence(std::istream&, const std::string&);
  Vec3i dims_ = Vec3i::Zero();
  int frameCount_ = 0, ratio_ = 1, blockFrames_ = 8;
  std::vector<TemporalBlock> blocks_;
  std::vector<uint32_t> words_;
};

/// Compresses frameCount consecutive x-fastest volumes of dims voxels (frames[f * voxels + v]).
/// Deterministic on any thread count. Throws InputError("ratio" or "blockFrames") on bad options.
EncodedVolumeSequence encodeVolumeSequence(const uint8_t* frames, Vec3i dims, int frameCount,
                                           const TemporalCodecOptions& options);

/// CPU reference decoder: writes frame `frame` (voxelCount() bytes, x fastest) to out.
void decodeFrame(const EncodedVolumeSequence& sequence, int frame, uint8_t* out);

/// Writes the sequence in kinvis's own binary format: magic "KVTC", version, header, data.
void writeEncodedSequence(const EncodedVolumeSequence& sequence, std::ostream& out);

/// Reads what writeEncodedSequence wrote. Throws InputError(source, byte, ...) on a wrong magic, a
/// newer version, truncation or an inconsistent header.
EncodedVolumeSequence readEncodedSequence(std::istream& in, const std::string& source);

/// Words one bit-packed plane of `voxels` values of `bits` bits takes.
inline size_t planeWords(size_t voxels, int bits) {
  return (voxels * size_t(bits) + 31) / 32;
}

}  // namespace kinvis
