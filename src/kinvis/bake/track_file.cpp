#include "kinvis/bake/track_file.hpp"

#include <algorithm>
#include <cmath>

#include "kinvis/bake/binary_io.hpp"

namespace kinvis {

namespace {

constexpr char kMagic[9] = "kvtracks";
constexpr uint32_t kTrackFileVersion = 1;

struct PackedSample {
  float x, y, z;
  int16_t normal[2], direction[2];
  float iso;
  uint32_t id;
  uint16_t age;
  uint16_t pad;
};
static_assert(sizeof(PackedSample) == kTrackSampleBytes);

int16_t snorm16(float v) { return int16_t(std::lround(std::clamp(v, -1.0f, 1.0f) * 32767.0f)); }

}  // namespace

void encodeOctahedral(float x, float y, float z, int16_t out[2]) {
  const float l1 = std::abs(x) + std::abs(y) + std::abs(z);
  if (!(l1 > 0)) {
    out[0] = out[1] = 0;
    return;
  }
  float u = x / l1, v = y / l1;
  if (z < 0) {  // fold the lower half over the diagonals
    const float fu = (1 - std::abs(v)) * (u >= 0 ? 1.f : -1.f);
    const float fv = (1 - std::abs(u)) * (v >= 0 ? 1.f : -1.f);
    u = fu, v = fv;
  }
  out[0] = snorm16(u);
  out[1] = snorm16(v);
}

Vec3f decodeOctahedral(const int16_t in[2]) {
  const float u = float(in[0]) / 32767.0f, v = float(in[1]) / 32767.0f;
  Vec3f n(u, v, 1 - std::abs(u) - std::abs(v));
  if (n.z() < 0) {
    const float x = (1 - std::abs(v)) * (u >= 0 ? 1.f : -1.f);
    const float y = (1 - std::abs(u)) * (v >= 0 ? 1.f : -1.f);
    n.x() = x, n.y() = y;
  }
  const float len = n.norm();
  return len > 0 ? Vec3f(n / len) : Vec3f(0, 0, 1);
}

std::string encodeTracks(const LoopedSequence& loop) {
  BinaryWriter out(kMagic, kTrackFileVersion);
  out.put(uint32_t(loop.frames));
  out.put(uint32_t(loop.stepsPerFrame));
  out.put(uint64_t(loop.particleCount));
  std::vector<uint64_t> starts(loop.frameStart.begin(), loop.frameStart.end());
  out.putArray(starts);
  std::vector<PackedSample> packed(loop.samples.size());
  for (size_t i = 0; i < packed.size(); ++i) {
    const LoopSample& s = loop.samples[i];
    PackedSample& p = packed[i];
    p = {s.x, s.y, s.z, {0, 0}, {0, 0}, s.iso, s.id, uint16_t(std::clamp(s.age, 0.f, 65535.f)), 0};
    encodeOctahedral(s.nx, s.ny, s.nz, p.normal);
    encodeOctahedral(s.dx, s.dy, s.dz, p.direction);
  }
  out.putArray(packed);
  return out.bytes();
}

LoopedSequence decodeTracks(std::string bytes, const std::string& source) {
  BinaryReader in(std::move(bytes), source, kMagic, kTrackFileVersion);
  LoopedSequence loop;
  loop.frames = int(in.get<uint32_t>());
  loop.stepsPerFrame = int(in.get<uint32_t>());
  loop.particleCount = in.get<uint64_t>();
  if (loop.frames < 1 || loop.frames > 1 << 20 || loop.stepsPerFrame < 1) {
    in.fail(8, "frame count " + std::to_string(loop.frames) + " or steps per frame " +
                   std::to_string(loop.stepsPerFrame) + " out of range");
  }
  const size_t at = in.position();
  const auto starts = in.getArray<uint64_t>(size_t(loop.frames) + 1);
  const auto packed = in.getArray<PackedSample>();
  in.expectEnd();
  if (starts.front() != 0 || starts.back() != packed.size() ||
      !std::is_sorted(starts.begin(), starts.end())) {
    in.fail(at, "frame offsets do not match the " + std::to_string(packed.size()) + " samples");
  }
  loop.frameStart.assign(starts.begin(), starts.end());
  loop.samples.resize(packed.size());
  for (size_t i = 0; i < packed.size(); ++i) {
    const PackedSample& p = packed[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      in.fail(at, "sample " + std::to_string(i) + " has a non-finite position");
    }
    const Vec3f n = decodeOctahedral(p.normal), d = decodeOctahedral(p.direction);
    loop.samples[i] = {p.x, p.y, p.z, d.x(), d.y(), d.z(), n.x(), n.y(), n.z(),
                       -1, 0.f, 0.f, p.iso, p.id, float(p.age)};
  }
  return loop;
}

}  // namespace kinvis
