#pragma once
// Internal pieces shared by the builtin mesh makers (not part of the public data API).
#include <functional>

#include "kinvis/core/rng.hpp"
#include "kinvis/data/builtin_meshes.hpp"

namespace kinvis::builtin {

/// Quad grid of nu x nv cells over a parametric surface; pos(i, j) gives the vertex at grid
/// point (i, j), i in [0, nu] (or [0, nu) when wrapU), likewise j. Triangles are counter-clockwise
/// in (u, v), so the normal points along d/du x d/dv. flip(i, j) picks the other diagonal.
TriMesh gridMesh(int nu, int nv, bool wrapU, bool wrapV,
                 const std::function<Vec3d(int, int)>& pos,
                 const std::function<bool(int, int)>& flip = {});

/// Signed volume enclosed by a closed mesh (positive when its normals point outward).
double signedVolume(const TriMesh& mesh);

/// The paper's distorted sphere (Sec. VI): keys n, seed, amp, bumps.
TriMesh makeSphere(const BuiltinSpec& spec);
/// The unit geodesic sphere scaled to semi-axes a, b, c along x, y, z: keys a, b, c, n.
TriMesh makeEllipsoid(const BuiltinSpec& spec);
/// Sphere-capped cylinder along z (closed; the caps are umbilic everywhere): keys r, h, n.
TriMesh makeCapsule(const BuiltinSpec& spec);
/// Torus around the z axis: keys R, r, n, jitter, seed.
TriMesh makeTorus(const BuiltinSpec& spec);
/// Open tube along z: keys r, h, n.
TriMesh makeCylinder(const BuiltinSpec& spec);
/// Square in the xy plane: keys size, n.
TriMesh makePlane(const BuiltinSpec& spec);
/// Two parallel squares at z = -gap/2 and +gap/2: keys size, gap, n.
TriMesh makeSheets(const BuiltinSpec& spec);
/// Random Gaussian peaks and valleys (Sec. VII): keys size, n, seed, peaks, valleys, height.
TriMesh makeHeightfield(const BuiltinSpec& spec);

}  // namespace kinvis::builtin
