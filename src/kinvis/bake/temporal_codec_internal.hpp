#pragma once
// Shared by the temporal codec's encoder and reader: the data layout follows from the header alone.
#include "kinvis/bake/temporal_codec.hpp"

namespace kinvis::detail {

/// Header bytes before the blocks: magic, version, dims, frames, ratio, blockFrames, blocks, words.
inline constexpr size_t kSequenceHeaderBytes = 44;
/// Header bytes of one block of L frames: first frame, L, then bits, offset, scale per coefficient.
inline size_t blockHeaderBytes(int frames) {
  return 8 + 12 * size_t(frames);
}

/// Lays the blocks out one after another from word 0 (plane and block word offsets, block word
/// counts, blocks aligned to kBlockAlignBytes); returns the total word count.
inline size_t layOutBlocks(std::vector<TemporalBlock>& blocks, size_t voxels) {
  constexpr size_t align = kBlockAlignBytes / 4;
  size_t word = 0;
  for (TemporalBlock& block : blocks) {
    block.wordOffset = word;
    size_t inBlock = 0;
    for (CoefficientPlane& plane : block.planes) {
      plane.wordOffset = uint32_t(inBlock);
      inBlock += planeWords(voxels, plane.bits);
    }
    block.wordCount = (inBlock + align - 1) / align * align;
    word += block.wordCount;
  }
  return word;
}

/// Words of raw frames at ratio 1.
inline size_t rawWords(size_t voxels, int frames) {
  return (voxels * size_t(frames) + 3) / 4;
}

}  // namespace kinvis::detail
