#pragma once
// Simple models of household objects: boxes and cylinders standing on z = 0, centred in x, y,
// outward-facing closed surfaces.
#include <Eigen/Core>

#include "core/virtual_sensor/triangle_mesh.h"

namespace affordance::core {

// A box of size (x, y, z) metres: 8 vertices, 12 triangles.
TriangleMesh MakeBox(const Eigen::Vector3f& size);

// An upright cylinder (axis z), `segments` >= 3 sides, with both caps.
TriangleMesh MakeCylinder(float diameter, float height, int segments = 48);

// A rectangle in the plane z = 0 of size (x, y), facing +z: 2 triangles.
TriangleMesh MakeRectangle(float size_x, float size_y);

// Splits every triangle into four at its edge midpoints, `levels` times (4^levels as many
// triangles, the same surface for flat faces): finely and evenly tessellated models.
TriangleMesh Subdivide(const TriangleMesh& mesh, int levels);

}  // namespace affordance::core
