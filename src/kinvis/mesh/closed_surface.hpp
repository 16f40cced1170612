#pragma once
// Whether a mesh bounds a solid: every edge shared by exactly two faces that traverse it in
// opposite directions. From outside such a surface only the faces turned toward the eye can be
// seen, so the renderer may skip the others (back-face culling) without changing the picture.
#include <array>
#include <cstdint>
#include <vector>

#include "kinvis/core/types.hpp"

namespace kinvis {

/// Vertex classes of equal position (+0 and -0 equal): classOf[v] numbers the classes in the
/// order of their first vertex. Returns the number of classes.
int32_t equalPositionClasses(const std::vector<Vec3f>& positions, std::vector<int32_t>& classOf);

/// The result of findClosedSurface.
struct ClosedSurface {
  bool closed = false;            ///< every component is closed, consistently oriented, with volume
  std::vector<uint8_t> reversed;  ///< closed: 1 for the faces of components wound inward
};

/// Checks the surface with vertices matched by position, so a mesh split along texture seams or
/// sharp edges still counts. Degenerate faces (two corners at one position) are ignored. A
/// component whose faces wind inward (negative signed volume) is reported in `reversed`, so that
/// reversing those faces turns every component outward. Not closed: a boundary edge, an edge with
/// more than two faces, two faces traversing an edge the same way, or a component enclosing no
/// volume (a doubled sheet).
ClosedSurface findClosedSurface(const std::vector<Vec3f>& positions,
                                const std::vector<std::array<int32_t, 3>>& triangles);

}  // namespace kinvis
