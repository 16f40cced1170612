// Compute-shader decoder of the temporal volume codec; it evaluates FrameDecodeTerms exactly as
// the CPU reference decodeFrame does (same terms, same order, float), so the two agree to within
// one level where a value sits on a rounding boundary.
#include "kinvis/render/temporal_decode.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "kinvis/core/error.hpp"

namespace kinvis {

namespace {

constexpr int kLocal = 4;  // work group of 4x4x4 voxels

const char* kCompute = R"(#version 450
layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(std430, binding = 0) readonly buffer Words { uint words[]; };
layout(r8, binding = 0) uniform writeonly image3D frameImage;
uniform ivec3 dims;
uniform int raw;          // 1: the bound range holds raw bytes, the frame from byte rawByte
uniform uint rawByte;
uniform float base;       // FrameDecodeTerms::base
uniform int termCount;
uniform int bits[64];
uniform float factor[64];
uniform uint planeWord[64];  // from the start of the bound range
void main() {
  ivec3 p = ivec3(gl_GlobalInvocationID);
  if (any(greaterThanEqual(p, dims))) return;
  uint v = uint(p.x) + uint(dims.x) * (uint(p.y) + uint(dims.y) * uint(p.z));
  float value;
  if (raw == 1) {
    uint b = rawByte + v;
    value = float((words[b >> 2] >> ((b & 3u) * 8u)) & 255u);
  } else {
    value = base;
    for (int k = 0; k < termCount; ++k) {
      uint nb = uint(bits[k]);
      uint pos = v * nb;
      uint w = planeWord[k] + (pos >> 5);
      uint shift = pos & 31u;
      uint q = words[w] >> shift;
      if (shift + nb > 32u) q |= words[w + 1u] << (32u - shift);
      q &= (1u << nb) - 1u;
      value += float(q) * factor[k];
    }
    value = clamp(floor(value + 0.5), 0.0, 255.0);
  }
  imageStore(frameImage, p, vec4(value / 255.0));
}
)";

GLuint computeProgram(const char* source) {
  GLuint shader = glCreateShader(GL_COMPUTE_SHADER);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  char log[4096] = "";
  if (!ok) {
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    glDeleteShader(shader);
    throw std::runtime_error(std::string("temporal decoder: shader compile failed: ") + log);
  }
  GLuint program = glCreateProgram();
  glAttachShader(program, shader);
  glLinkProgram(program);
  glDeleteShader(shader);
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    glGetProgramInfoLog(program, sizeof log, nullptr, log);
    glDeleteProgram(program);
    throw std::runtime_error(std::string("temporal decoder: program link failed: ") + log);
  }
  return program;
}

}  // namespace

TemporalVolumeDecoder::TemporalVolumeDecoder(const EncodedVolumeSequence& sequence)
    : dims_(sequence.dims()), frameCount_(sequence.frameCount()), ratio_(sequence.ratio()) {
  KINVIS_CHECK(frameCount_ > 0, "empty sequence");
  if (ratio_ > 1)
    for (int f = 0; f < frameCount_; ++f) terms_.push_back(sequence.frameTerms(f));
  glGetIntegerv(GL_SHADER_STORAGE_BUFFER_OFFSET_ALIGNMENT, &bufferAlign_);
  glGetIntegerv(GL_MAX_SHADER_STORAGE_BLOCK_SIZE, &maxBlockBytes_);
  // Blocks start on kBlockAlignBytes, so each can be bound alone.
  KINVIS_CHECK(bufferAlign_ > 0 && kBlockAlignBytes % size_t(bufferAlign_) == 0,
               "shader storage offset alignment " + std::to_string(bufferAlign_));
  program_ = computeProgram(kCompute);
  const std::vector<uint32_t>& words = sequence.words();
  gpuBytes_ = 4 * words.size();
  glCreateBuffers(1, &buffer_);
  // A sequence of constant frames has no words; GL wants a non-empty buffer to bind all the same.
  const uint32_t none = 0;
  glNamedBufferStorage(buffer_, GLsizeiptr(std::max<size_t>(gpuBytes_, 4)),
                       words.empty() ? &none : words.data(), 0);
  glCreateTextures(GL_TEXTURE_3D, 1, &texture_);
  glTextureStorage3D(texture_, 1, GL_R8, dims_.x(), dims_.y(), dims_.z());
  glTextureParameteri(texture_, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTextureParameteri(texture_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  for (GLenum w : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
    glTextureParameteri(texture_, w, GL_CLAMP_TO_EDGE);
}

TemporalVolumeDecoder::~TemporalVolumeDecoder() {
  if (texture_) glDeleteTextures(1, &texture_);
  if (buffer_) glDeleteBuffers(1, &buffer_);
  if (program_) glDeleteProgram(program_);
}

void TemporalVolumeDecoder::decode(int frame) {
  KINVIS_CHECK(frame >= 0 && frame < frameCount_,
               "frame " + std::to_string(frame) + " of " + std::to_string(frameCount_));
  const size_t voxels = size_t(dims_.x()) * size_t(dims_.y()) * size_t(dims_.z());
  glUseProgram(program_);
  auto uniform = [&](const char* name) { return glGetUniformLocation(program_, name); };
  glUniform3i(uniform("dims"), dims_.x(), dims_.y(), dims_.z());
  size_t rangeBegin = 0, rangeBytes = 0;
  if (ratio_ == 1) {
    const size_t first = size_t(frame) * voxels;
    rangeBegin = first - first % size_t(bufferAlign_);
    rangeBytes = std::min(gpuBytes_ - rangeBegin, (first - rangeBegin + voxels + 3) / 4 * 4);
    glUniform1i(uniform("raw"), 1);
    glUniform1ui(uniform("rawByte"), GLuint(first - rangeBegin));
  } else {
    const FrameDecodeTerms& t = terms_[size_t(frame)];
    rangeBegin = 4 * t.blockWord, rangeBytes = 4 * t.blockWords;
    GLint bits[kMaxBlockFrames];
    GLfloat factor[kMaxBlockFrames];
    GLuint planeWord[kMaxBlockFrames];
    const GLsizei n = GLsizei(t.terms.size());
    for (GLsizei k = 0; k < n; ++k) {
      bits[k] = t.terms[size_t(k)].bits, factor[k] = t.terms[size_t(k)].factor;
      planeWord[k] = GLuint(t.terms[size_t(k)].wordBegin - t.blockWord);
    }
    glUniform1i(uniform("raw"), 0);
    glUniform1f(uniform("base"), t.base);
    glUniform1i(uniform("termCount"), n);
    if (n > 0) {
      glUniform1iv(uniform("bits"), n, bits);
      glUniform1fv(uniform("factor"), n, factor);
      glUniform1uiv(uniform("planeWord"), n, planeWord);
    }
  }
  KINVIS_CHECK(rangeBytes <= size_t(maxBlockBytes_),
               "one block of " + std::to_string(rangeBytes) + " bytes exceeds the GPU's " +
                   std::to_string(maxBlockBytes_) + "-byte storage block limit");
  if (rangeBytes == 0) rangeBegin = 0, rangeBytes = 4;  // no planes: nothing is read
  glBindBufferRange(GL_SHADER_STORAGE_BUFFER, 0, buffer_, GLintptr(rangeBegin),
                    GLsizeiptr(rangeBytes));
  glBindImageTexture(0, texture_, 0, GL_TRUE, 0, GL_WRITE_ONLY, GL_R8);
  glDispatchCompute(GLuint((dims_.x() + kLocal - 1) / kLocal),
                    GLuint((dims_.y() + kLocal - 1) / kLocal),
                    GLuint((dims_.z() + kLocal - 1) / kLocal));
  // Texture fetches (the ray caster) and reads (glGetTextureImage) must see the new frame.
  glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_TEXTURE_UPDATE_BARRIER_BIT |
                  GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
  frame_ = frame;
}

}  // namespace kinvis
