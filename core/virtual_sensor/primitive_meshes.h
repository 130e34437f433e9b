#pragma once
// Simple models of household objects: boxes, cylinders and open containers (pots, bowls)
// standing on z = 0, centred in x, y, outward-facing closed surfaces.
#include <Eigen/Core>
#include <vector>

#include "core/virtual_sensor/triangle_mesh.h"

namespace affordance::core {

// A box of size (x, y, z) metres: 8 vertices, 12 triangles.
TriangleMesh MakeBox(const Eigen::Vector3f& size);

// An upright cylinder (axis z), `segments` >= 3 sides, with both caps.
TriangleMesh MakeCylinder(float diameter, float height, int segments = 48);

// The surface swept by revolving `profile` (radius, z) about the z axis in `segments` >= 3 steps.
// The profile's first and last points lie on the axis (radius 0), the others off it; it is
// traced so that the solid lies to its left in the (radius, z) plane (outward up the outside,
// inward down the inside), which makes the surface closed and outward-facing.
TriangleMesh MakeLathe(const std::vector<Eigen::Vector2f>& profile, int segments = 48);

// An open pot: an upright cylinder of outer `diameter` and `height` without its top cap, walls
// and floor `wall` thick, so that its inside and rim are seen from above.
TriangleMesh MakePot(float diameter, float height, float wall, int segments = 48);

// An open bowl: outer `diameter` at the rim, `height`, a flat foot 0.4 times the rim's diameter,
// a wall curved as a quarter ellipse from the foot to the rim, `wall` thick.
TriangleMesh MakeBowl(float diameter, float height, float wall, int segments = 48);

// A mug: MakePot with a handle on its +x side, a bar of square section `wall` * 2.5 whose outer
// face is `reach` out from the wall over the middle 60% of the height, joined to the wall by two
// arms. The handle's boxes overlap the wall: a surface to be rendered, not a closed solid.
TriangleMesh MakeMug(float diameter, float height, float wall, float reach, int segments = 48);

// A sphere of `diameter` resting on z = 0 (a lathe of a half circle, `segments` around and
// segments / 2 along).
TriangleMesh MakeSphere(float diameter, int segments = 32);

// A rectangle in the plane z = 0 of size (x, y), facing +z: 2 triangles.
TriangleMesh MakeRectangle(float size_x, float size_y);

// Splits every triangle into four at its edge midpoints, `levels` times (4^levels as many
// triangles, the same surface for flat faces): finely and evenly tessellated models.
TriangleMesh Subdivide(const TriangleMesh& mesh, int levels);

}  // namespace affordance::core
