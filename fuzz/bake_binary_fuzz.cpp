// One of a bake's binary files (FUZZ_KIND_*), decoded as `kinvis play` decodes it; what decodes
// is also used the way the player uses it (every frame of tracks and of the temporal codec), so
// a header that lies about sizes is caught here and not at drawing time.
#include <sstream>
#include <vector>

#include "fuzz_common.hpp"
#include "kinvis/bake/bake_files.hpp"
#include "kinvis/bake/temporal_codec.hpp"
#include "kinvis/bake/track_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  kinvis::fuzz::expectInputErrorOnly([&] {
#if defined(FUZZ_KIND_tracks)
    const kinvis::LoopedSequence loop = kinvis::decodeTracks(bytes, "tracks.bin");
    double total = 0;
    for (int f = 0; f < loop.frames; ++f) {
      const kinvis::LoopSample* s = loop.frame(f);
      for (size_t i = 0; i < loop.frameSize(f); ++i) total += double(s[i].x);
    }
    (void)total;
#elif defined(FUZZ_KIND_atlas_mesh)
    const kinvis::AtlasMesh mesh = kinvis::decodeAtlasMesh(bytes, "atlas-mesh.bin");
    for (const auto& t : mesh.triangles)
      for (int32_t v : t)
        if (v < 0 || size_t(v) >= mesh.positions.size()) std::abort();
#elif defined(FUZZ_KIND_surface_texture)
    const kinvis::SurfaceTextureImage image = kinvis::decodeSurfaceTexture(bytes, "surface-texture.bin");
    if (image.texels.size() != size_t(image.size) * size_t(image.size)) std::abort();
#elif defined(FUZZ_KIND_texture_layers)
    const std::string path = kinvis::fuzz::writeInput("surface-frames.bin", data, size);
    const kinvis::TextureLayers layers = kinvis::readTextureLayers(path);
    if (layers.texels.size() != size_t(layers.levels) * layers.frames * layers.size * layers.size) std::abort();
#elif defined(FUZZ_KIND_volume_bin)
    const kinvis::ScalarVolume v = kinvis::decodeScalarVolume(bytes, "volume.bin");
    if (v.values.size() != size_t(v.dims.prod())) std::abort();
#elif defined(FUZZ_KIND_temporal_codec)
    std::istringstream in(bytes);
    const kinvis::EncodedVolumeSequence seq = kinvis::readEncodedSequence(in, "particles.kvtc");
    std::vector<uint8_t> frame(seq.voxelCount());
    for (int f = 0; f < seq.frameCount(); ++f) kinvis::decodeFrame(seq, f, frame.data());
#else
#error "no FUZZ_KIND_"
#endif
  });
  return 0;
}
