#pragma once
// Low-poly aircraft, built in code from one description per shape: a lofted fuselage, wing,
// tailplane and fin (plus a canopy, engines or a propeller where the type has them); and a
// missile, a lofted body with cruciform fins and canards. The full mesh has 108 to 276
// flat-shaded triangles; the far mesh, for aircraft a few pixels long, 36 to 92 (four-sided
// bodies, flat surfaces made of two faces back to back, no canopy, no canards). Every face is
// wound counter-clockwise seen from outside, its normal pointing out.
// Body frame: x out the nose, y out the right wing, z out the belly, metres, origin at the CG.

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "render/snapshot.hpp"

namespace disnode::render {

// One corner of a triangle.
struct MeshVertex {
  Eigen::Vector3f position_body_m = Eigen::Vector3f::Zero();
  Eigen::Vector3f normal_body = Eigen::Vector3f::UnitX();  // the face's unit normal
  float paint = 1;  // 1: the force colour; 0: dark trim (canopy, intakes, propeller)
};

// A triangle list: vertices 3i, 3i+1, 3i+2 make triangle i.
struct Mesh {
  std::vector<MeshVertex> vertices;
};

// The size of a shape and where its pilot sits.
struct ShapeDimensions {
  double length_m = 0;                                   // nose to tail along body x
  double span_m = 0;                                     // wing tip to wing tip along body y
  Eigen::Vector3d eye_body_m = Eigen::Vector3d::Zero();  // cockpit eye point

  // Half the diagonal of length and span: the sphere that the view-volume test and the tower's
  // zoom take for the aircraft.
  double bounding_radius_m() const { return 0.5 * std::hypot(length_m, span_m); }
};

// How finely a mesh is built.
enum class Detail { full, far };

// The mesh of a shape.
Mesh make_aircraft_mesh(Shape shape, Detail detail = Detail::full);

// The length, span and eye point of a shape (the mesh's extent).
ShapeDimensions shape_dimensions(Shape shape);

// The paint of a DIS force, RGB in 0..1 as stored in the image (no gamma step): other grey,
// friendly blue, opposing red, neutral green; unknown IDs paint as other.
Eigen::Vector3f force_colour(std::uint8_t force_id);

// The colour of dark trim (canopy glass, intakes, propeller), RGB in 0..1.
Eigen::Vector3f trim_colour();

}  // namespace disnode::render
