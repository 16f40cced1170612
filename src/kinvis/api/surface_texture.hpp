#pragma once
// The oriented surface texture of Sec. VIII (Fig. 17) as the public API sets it (parameters
// surface_texture, texture_length, texture_density, texture_width, texture_strength,
// texture_size): a static texture in the surface atlas, LIC or hatching along a principal
// direction field; and a cache that builds the atlas once per mesh and each texture once.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kinvis/bake/oriented_texture.hpp"
#include "kinvis/mesh/atlas.hpp"
#include "kinvis/particles/surface_domain.hpp"

namespace kinvis {

/// The choices of --surface-texture, in the order the viewer's combo lists them.
const std::vector<std::string>& surfaceTextureChoices();

/// The texture asked for. Lengths are fractions of the shape's box diagonal.
struct SurfaceTextureSettings {
  std::string spec = "none";  ///< none | lic:pcd1 | lic:pcd2 | hatch:pcd1 | hatch:pcd2
  float length = 0.03f;       ///< stroke length along the field, fraction of the box diagonal
  float density = 0;  ///< LIC: white noise fraction; hatch: surface fraction under strokes; 0 = by
                      ///< style (0.5, 0.3)
  float width = 0.003f;   ///< hatch stroke width, fraction of the box diagonal
  float strength = 1.0f;  ///< how strongly the texture modulates the surface colour, [0, 1]
  int size = 2048;        ///< atlas texels per side (not for `bake`, which has its atlas size)
};

/// The texture `spec` asks for with the other options of `cli`, world lengths for a shape of box
/// diagonal `diagonal`; nullopt for "none". ParameterError("surface_texture", ...) etc.
std::optional<OrientedTextureOptions> parseSurfaceTexture(const SurfaceTextureSettings& cli,
                                                          const std::string& spec, float diagonal);

/// Throws ParameterError unless the options are valid and, when a texture is asked for, `isSurface`.
void checkSurfaceTexture(const SurfaceTextureSettings& cli, bool isSurface);

/// The atlas of one surface, built once, and its oriented textures, each computed once per spec.
class SurfaceTextureCache {
 public:
  /// Builds the atlas (cli.size texels per side) and the mesh split along its seams; keeps the
  /// surface alive (it may outlive whoever loaded it).
  SurfaceTextureCache(std::shared_ptr<const SurfaceDomain> surface, const SurfaceTextureSettings& cli);
  /// The mesh with atlas coordinates (draw it with SurfacePass(AtlasMesh)).
  const AtlasMesh& atlasMesh() const { return atlasMesh_; }
  /// Texels per side.
  int size() const { return atlas_.size; }
  /// The R8 image for `spec` (not "none"), computed on first use.
  const std::vector<uint8_t>& image(const std::string& spec);

 private:
  std::shared_ptr<const SurfaceDomain> surface_;
  SurfaceTextureSettings cli_;
  SurfaceAtlas atlas_;
  AtlasMesh atlasMesh_;
  std::map<std::string, std::vector<uint8_t>> images_;
};

}  // namespace kinvis
