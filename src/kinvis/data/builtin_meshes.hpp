#pragma once
// Builtin triangle meshes (no file-format library): the paper's distorted sphere (Sec. VI), an
// ellipsoid (curvature varying over the surface, four umbilic points), a capsule (a cylinder with
// hemispherical, umbilic caps), a torus with known curvature, open cylinder, plane, two parallel
// sheets, and the user-study height field (Sec. VII). Closed shapes are welded, consistently
// oriented, with outward normals.
//
// Frames (world units): sphere at the origin, radius ~1; ellipsoid at the origin with its
// semi-axes along x, y, z; capsule and cylinder along z, centred, the cylinder from -h/2 to h/2;
// torus around the z axis in the xy plane; plane, sheets and heightfield over the square
// [-size/2, size/2]^2 in xy with normals towards +z.
#include <string>
#include <vector>

#include "kinvis/core/types.hpp"
#include "kinvis/data/builtin_spec.hpp"
#include "kinvis/mesh/tri_mesh.hpp"

namespace kinvis {

/// Names makeBuiltinMesh accepts: sphere, ellipsoid, capsule, torus, cylinder, plane, sheets, heightfield.
const std::vector<std::string>& builtinMeshNames();

/// True when name is one of builtinMeshNames().
bool isBuiltinMeshName(const std::string& name);

/// Builds the builtin mesh spec.name with its parameters; unknown names, unknown keys and
/// out-of-range values throw InputError. Deterministic for a given spec (seed= where random).
/// Keys: sphere n=28 (icosahedron frequency, 20 n^2 triangles) seed=1 amp=0.12 bumps=14;
/// ellipsoid a=1 b=0.7 c=0.45 (semi-axes along x, y, z) n=36; capsule r=0.5 h=1 (the straight
/// part's length) n=64;
/// torus R=1 r=0.4 n=96 (segments around z) jitter=0 seed=1; cylinder r=0.5 h=2 n=64;
/// plane size=2 n=64; sheets size=2 gap=0.5 n=32; heightfield size=2 n=128 seed=1
/// peaks=3 valleys=3 height=0.25.
TriMesh makeBuiltinMesh(const BuiltinSpec& spec);

/// Exact principal curvatures of a torus at a point (1/world units), sign convention: positive
/// where the surface bends away from the outward normal (a sphere of radius a has +1/a).
/// k1 is the curvature of larger magnitude; dir1/dir2 are unit tangent directions.
struct TorusCurvature {
  double k1 = 0, k2 = 0;
  Vec3d dir1{Vec3d::Zero()}, dir2{Vec3d::Zero()};
  Vec3d normal{Vec3d::Zero()};  ///< outward unit normal
};

/// Principal curvatures and directions of the torus (major radius R, minor radius r, axis z)
/// at the surface point closest to p (p need not lie exactly on the torus; p off the z axis).
TorusCurvature torusCurvatureAt(const Vec3d& p, double R, double r);

/// Distance from p to the torus surface (major R, minor r, axis z), world units.
double torusDistance(const Vec3d& p, double R, double r);

/// One Gaussian bump of the height field: z += height * exp(-|xy - centre|^2 / (2 sigma^2)).
struct HeightfieldBump {
  Vec2f center{Vec2f::Zero()};  ///< world xy
  float sigma = 0;              ///< world units
  float height = 0;             ///< world units; > 0 peak, < 0 valley
};

/// The height field's ground truth for the user study (Sec. VII): bumps[0] is the tallest peak,
/// bumps[1] the deepest valley; every other peak/valley is at most half as high/deep.
struct HeightfieldInfo {
  std::vector<HeightfieldBump> bumps;
  float size = 2;  ///< side of the square domain, world units
  /// Index of the tallest peak in bumps (always 0).
  int tallestPeak() const { return 0; }
  /// Index of the deepest valley in bumps (always 1).
  int deepestValley() const { return 1; }
  /// Height z of the surface at world (x, y).
  double heightAt(double x, double y) const;
  /// Local maxima and minima (x, y, z) on an (n+1) x (n+1) grid over the square, strict against
  /// all 8 neighbours, border excluded.
  void localExtrema(int n, std::vector<Vec3d>& maxima, std::vector<Vec3d>& minima) const;
};

/// The bumps that makeBuiltinMesh builds for the same heightfield spec (name must be heightfield).
HeightfieldInfo makeHeightfieldInfo(const BuiltinSpec& spec);

}  // namespace kinvis
