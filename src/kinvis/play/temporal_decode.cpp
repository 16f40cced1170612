// Compute-shader decoder of the temporal volume codec; it evaluates FrameDecodeTerms exactly as
// the CPU reference decodeFrame does (same terms, same order, float), so the two agree to within
// one level where a value sits on a rounding boundary.
//
// Why it is shaped like this (it must be fast on Mesa llvmpipe, too):
// - One invocation decodes 32 consecutive voxels: 32 values of b bits are exactly b whole words,
//   so every plane read is a word-aligned load and no value straddles the group's edge.
// - The bit counts are compile-time constants (one program per distinct bit allocation, i.e. at
//   most one per block), so the unrolled extraction uses constant shifts and masks, no branches.
// - Results go out as packed bytes, one 32-bit store per 4 voxels, into a staging buffer that
//   glTextureSubImage3D uploads; an r8 imageStore per voxel is far slower on llvmpipe.
#include "kinvis/play/temporal_decode.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "kinvis/core/error.hpp"

namespace kinvis {

namespace {

constexpr int kGroupVoxels = 32;  // voxels per invocation: b-bit values fill exactly b words
constexpr int kLocalSize = 64;    // invocations per work group
// The last group of a plane may read up to 16 words past its end (its values are discarded);
// the sequence buffer is padded so that those reads stay inside it.
constexpr size_t kReadPadWords = 16;

/// Appends text and integers (as decimal) to `s`.
template <typename... Parts>
void append(std::string& s, const Parts&... parts) {
  auto one = [&s](const auto& part) {
    if constexpr (std::is_integral_v<std::decay_t<decltype(part)>>)
      s += std::to_string(part);
    else
      s += part;
  };
  (one(parts), ...);
}

/// GLSL of the decoder for frames whose kept planes have `bits` bits per voxel, in DCT order.
/// Uniforms (per frame): groups to decode, base, and the factor and first word of each plane.
std::string decodeSource(const std::vector<int>& bits) {
  const size_t n = bits.size(), arrayLength = std::max<size_t>(n, 1);
  std::string s;
  append(s, "#version 450\nlayout(local_size_x = ", kLocalSize, ") in;\n");
  s += "layout(std430, binding = 0) readonly buffer Words { uint words[]; };\n";
  s += "layout(std430, binding = 1) writeonly buffer Frame { uint frameWords[]; };\n";
  s += "layout(location = 0) uniform uint groupCount;\n";
  s += "layout(location = 1) uniform float base;\n";
  append(s, "layout(location = 2) uniform float factor[", arrayLength, "];\n");
  append(s, "layout(location = ", 2 + arrayLength, ") uniform uint planeWord[", arrayLength,
         "];\n");
  s += "void main() {\n  uint g = gl_GlobalInvocationID.x;\n  if (g >= groupCount) return;\n";
  for (int j = 0; j < kGroupVoxels; ++j) append(s, "  float a", j, " = base;\n");
  // Terms in DCT order, as the CPU decoder adds them, so the float sums are the same.
  for (size_t k = 0; k < n; ++k) {
    const int b = bits[k];
    append(s, "  {\n    uint w = planeWord[", k, "] + g * ", b, "u;\n");
    for (int i = 0; i < b; ++i) append(s, "    uint d", i, " = words[w + ", i, "u];\n");
    append(s, "    float f = factor[", k, "];\n");
    for (int j = 0; j < kGroupVoxels; ++j) {
      const int pos = j * b, word = pos >> 5, shift = pos & 31;
      append(s, "    a", j, " += float(((d", word, " >> ", shift, "u)");
      if (shift + b > 32)  // the value straddles two words
        append(s, " | (d", word + 1, " << ", 32 - shift, "u)");
      append(s, ") & ", (1u << b) - 1u, "u) * f;\n");
    }
    s += "  }\n";
  }
  // Round and clamp as decodeFrame does; pack 4 voxels (x fastest) little-endian into each word.
  for (int m = 0; m < kGroupVoxels / 4; ++m) {
    append(s, "  frameWords[g * ", kGroupVoxels / 4, "u + ", m, "u] = ");
    for (int c = 0; c < 4; ++c)
      append(s, c ? " | " : "", "(uint(clamp(floor(a", 4 * m + c, " + 0.5), 0.0, 255.0)) << ",
             8 * c, "u)");
    s += ";\n";
  }
  return s + "}\n";
}


/// Sets tightly packed pixel unpacking for its lifetime and restores the caller's state after.
class TightUnpack {
 public:
  TightUnpack() {
    for (size_t i = 0; i < std::size(kNames); ++i) {
      glGetIntegerv(kNames[i], &saved_[i]);
      glPixelStorei(kNames[i], kNames[i] == GL_UNPACK_ALIGNMENT ? 1 : 0);
    }
    glGetIntegerv(GL_PIXEL_UNPACK_BUFFER_BINDING, &savedBuffer_);
  }
  ~TightUnpack() {
    for (size_t i = 0; i < std::size(kNames); ++i) glPixelStorei(kNames[i], saved_[i]);
    glBindBuffer(GL_PIXEL_UNPACK_BUFFER, GLuint(savedBuffer_));
  }
  TightUnpack(const TightUnpack&) = delete;
  TightUnpack& operator=(const TightUnpack&) = delete;

 private:
  static constexpr GLenum kNames[] = {GL_UNPACK_ALIGNMENT,    GL_UNPACK_ROW_LENGTH,
                                      GL_UNPACK_IMAGE_HEIGHT, GL_UNPACK_SKIP_PIXELS,
                                      GL_UNPACK_SKIP_ROWS,    GL_UNPACK_SKIP_IMAGES};
  GLint saved_[std::size(kNames)] = {};
  GLint savedBuffer_ = 0;
};

}  // namespace

TemporalVolumeDecoder::TemporalVolumeDecoder(const EncodedVolumeSequence& sequence)
    : dims_(sequence.dims()), frameCount_(sequence.frameCount()), ratio_(sequence.ratio()) {
  KINVIS_CHECK(frameCount_ > 0, "empty sequence");
  glGetIntegerv(GL_SHADER_STORAGE_BUFFER_OFFSET_ALIGNMENT, &bufferAlign_);
  glGetIntegerv(GL_MAX_SHADER_STORAGE_BLOCK_SIZE, &maxBlockBytes_);
  // Blocks start on kBlockAlignBytes, so each can be bound alone.
  KINVIS_CHECK(bufferAlign_ > 0 && kBlockAlignBytes % size_t(bufferAlign_) == 0,
               "shader storage offset alignment " + std::to_string(bufferAlign_));
  const size_t voxels = sequence.voxelCount();
  if (ratio_ > 1) {
    // Frames of one block share its bit allocation, so a sequence needs few programs.
    std::map<std::vector<int>, size_t> programOfBits;
    for (int f = 0; f < frameCount_; ++f) {
      terms_.push_back(sequence.frameTerms(f));
      std::vector<int> bits;
      for (const FrameDecodeTerms::Term& t : terms_.back().terms) bits.push_back(t.bits);
      auto [it, added] = programOfBits.try_emplace(bits, programs_.size());
      if (added)
        programs_.push_back(std::make_unique<GlProgram>("temporal decoder", decodeSource(bits).c_str()));
      frameProgram_.push_back(it->second);
    }
    const size_t groups = (voxels + kGroupVoxels - 1) / kGroupVoxels;
    KINVIS_CHECK((groups + kLocalSize - 1) / kLocalSize <= 65535,
                 "volume of " + std::to_string(voxels) + " voxels exceeds the decoder's dispatch");
    glCreateBuffers(1, &staging_);
    glNamedBufferStorage(staging_, GLsizeiptr(groups * kGroupVoxels), nullptr, 0);
  }
  const std::vector<uint32_t>& words = sequence.words();
  gpuBytes_ = 4 * words.size();
  paddedBytes_ = gpuBytes_ + 4 * kReadPadWords;
  glCreateBuffers(1, &buffer_);
  glNamedBufferStorage(buffer_, GLsizeiptr(paddedBytes_), nullptr, GL_DYNAMIC_STORAGE_BIT);
  if (!words.empty()) glNamedBufferSubData(buffer_, 0, GLsizeiptr(gpuBytes_), words.data());
  const uint32_t zeros[kReadPadWords] = {};
  glNamedBufferSubData(buffer_, GLintptr(gpuBytes_), sizeof zeros, zeros);
  glCreateTextures(GL_TEXTURE_3D, 1, &texture_);
  glTextureStorage3D(texture_, 1, GL_R8, dims_.x(), dims_.y(), dims_.z());
  glTextureParameteri(texture_, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTextureParameteri(texture_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  for (GLenum w : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
    glTextureParameteri(texture_, w, GL_CLAMP_TO_EDGE);
}

TemporalVolumeDecoder::~TemporalVolumeDecoder() {
  if (texture_) glDeleteTextures(1, &texture_);
  if (staging_) glDeleteBuffers(1, &staging_);
  if (buffer_) glDeleteBuffers(1, &buffer_);
}

void TemporalVolumeDecoder::uploadFrom(GLuint buffer, size_t offset) {
  TightUnpack tight;
  glBindBuffer(GL_PIXEL_UNPACK_BUFFER, buffer);
  glTextureSubImage3D(texture_, 0, 0, 0, 0, dims_.x(), dims_.y(), dims_.z(), GL_RED,
                      GL_UNSIGNED_BYTE, reinterpret_cast<const void*>(offset));
}

void TemporalVolumeDecoder::decode(int frame) {
  KINVIS_CHECK(frame >= 0 && frame < frameCount_,
               "frame " + std::to_string(frame) + " of " + std::to_string(frameCount_));
  const size_t voxels = size_t(dims_.x()) * size_t(dims_.y()) * size_t(dims_.z());
  if (ratio_ == 1) {
    // Raw frames: a buffer-to-texture copy, no shader.
    uploadFrom(buffer_, size_t(frame) * voxels);
    frame_ = frame;
    return;
  }
  const FrameDecodeTerms& t = terms_[size_t(frame)];
  const GLsizei n = GLsizei(t.terms.size());
  GLfloat factor[kMaxBlockFrames];
  GLuint planeWord[kMaxBlockFrames];
  for (GLsizei k = 0; k < n; ++k) {
    factor[k] = t.terms[size_t(k)].factor;
    planeWord[k] = GLuint(t.terms[size_t(k)].wordBegin - t.blockWord);
  }
  const size_t groups = (voxels + kGroupVoxels - 1) / kGroupVoxels;
  programs_[frameProgram_[size_t(frame)]]->use();
  glUniform1ui(0, GLuint(groups));
  glUniform1f(1, t.base);
  if (n > 0) {
    glUniform1fv(2, n, factor);
    glUniform1uiv(2 + n, n, planeWord);
  }
  // The block and the words its last groups read past the end of its last plane.
  const size_t rangeBegin = 4 * t.blockWord;
  const size_t rangeBytes = std::min(paddedBytes_ - rangeBegin, 4 * (t.blockWords + kReadPadWords));
  KINVIS_CHECK(rangeBytes <= size_t(maxBlockBytes_),
               "one block of " + std::to_string(rangeBytes) + " bytes exceeds the GPU's " +
                   std::to_string(maxBlockBytes_) + "-byte storage block limit");
  glBindBufferRange(GL_SHADER_STORAGE_BUFFER, 0, buffer_, GLintptr(rangeBegin),
                    GLsizeiptr(rangeBytes));
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, staging_);
  glDispatchCompute(GLuint((groups + kLocalSize - 1) / kLocalSize), 1, 1);
  // The upload reads the staging buffer the shader wrote; fetches then see the texture update.
  glMemoryBarrier(GL_PIXEL_BUFFER_BARRIER_BIT);
  uploadFrom(staging_, 0);
  frame_ = frame;
}

}  // namespace kinvis
