#pragma once
// Looped particle tracks on disk (docs/baking.md "tracks.bin"): what `kinvis play --tracks`
// draws as particles with no simulation. 32 bytes per particle per frame:
//   position 3 x float32 (world), normal and direction 2 x int16 each (octahedral unit vectors),
//   isovalue float32, id uint32, age uint16 (frames since birth), 2 bytes padding.
#include <string>

#include "kinvis/bake/loop.hpp"

namespace kinvis {

/// Bytes of one sample in tracks.bin.
constexpr size_t kTrackSampleBytes = 32;

/// The file contents for `loop` (face and barycentric coordinates are not stored).
std::string encodeTracks(const LoopedSequence& loop);
/// Parses tracks.bin; InputError(source, ...) for a wrong magic, newer version, truncation or
/// inconsistent frame offsets. Restored samples have face -1 and normals/directions within 1e-4.
LoopedSequence decodeTracks(std::string bytes, const std::string& source);

/// Octahedral encoding of a unit vector into two signed 16-bit values.
void encodeOctahedral(float x, float y, float z, int16_t out[2]);
/// Inverse of encodeOctahedral (a unit vector).
Vec3f decodeOctahedral(const int16_t in[2]);

}  // namespace kinvis
