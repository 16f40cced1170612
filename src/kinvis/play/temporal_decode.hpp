#pragma once
// GPU playback of temporally compressed volume particle textures (Sec. V-B): the whole encoded
// sequence lives in one GPU buffer; a compute shader rebuilds one frame into a staging buffer of
// packed bytes, which is then uploaded into an R8 3-D texture (at ratio 1 the frame is uploaded
// straight from the sequence buffer, with no shader).
#include <epoxy/gl.h>

#include <cstddef>
#include <memory>
#include <vector>

#include "kinvis/bake/temporal_codec.hpp"
#include "kinvis/render/gl_program.hpp"

namespace kinvis {

/// Decodes frames of an EncodedVolumeSequence on the GPU; needs a current OpenGL 4.5 context for
/// its whole life.
class TemporalVolumeDecoder {
 public:
  /// Uploads the whole sequence once (one buffer), compiles one decode program per distinct bit
  /// allocation of its blocks and makes an R8 3-D texture of its dims (linear filtering, clamp to
  /// edge). The sequence need not outlive the decoder.
  explicit TemporalVolumeDecoder(const EncodedVolumeSequence& sequence);
  ~TemporalVolumeDecoder();
  TemporalVolumeDecoder(const TemporalVolumeDecoder&) = delete;
  TemporalVolumeDecoder& operator=(const TemporalVolumeDecoder&) = delete;

  /// Writes frame `frame` (0..frameCount-1) into texture() on the GPU (ratio 1: copies it from the
  /// uploaded data); texture fetches and reads issued afterwards see the new frame.
  void decode(int frame);
  /// The R8 3-D texture of the last decoded frame (undefined before the first decode).
  GLuint texture() const { return texture_; }
  /// Bytes uploaded to the GPU buffer (the encoded data; its read padding, the staging buffer and
  /// the texture are not counted).
  size_t gpuBytes() const { return gpuBytes_; }
  /// The frame in texture(), or -1 before the first decode.
  int frame() const { return frame_; }

 private:
  /// Uploads one frame of tightly packed voxels (x fastest) from byte `offset` of `buffer`.
  void uploadFrom(GLuint buffer, size_t offset);

  Vec3i dims_;
  int frameCount_ = 0, ratio_ = 1;
  std::vector<FrameDecodeTerms> terms_;  // per frame, ratio > 1
  std::vector<std::unique_ptr<GlProgram>> programs_;  // one per distinct bit allocation, ratio > 1
  std::vector<size_t> frameProgram_;     // index into programs_ per frame, ratio > 1
  GLuint buffer_ = 0, staging_ = 0, texture_ = 0;
  GLint bufferAlign_ = 1, maxBlockBytes_ = 0;
  size_t gpuBytes_ = 0, paddedBytes_ = 0;
  int frame_ = -1;
};

}  // namespace kinvis
