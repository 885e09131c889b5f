#include "render/mesh.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>
#include <span>

namespace disnode::render {

namespace {

using Eigen::Vector3f;

constexpr float kTrim = 0;
constexpr float kPaint = 1;
constexpr int kFullSides = 8, kFarSides = 4;  // sides of a body's cross-section
constexpr float kDegenerateArea_m2 = 1e-8f;   // twice the area below which a triangle is dropped

// a cross-section of a lofted body: an octagon (or diamond) around (x, y, z)
struct Station {
  float x_m, y_m, z_m, half_width_m, half_height_m;
};

// a closed lofted body; minor bodies (canopies) are left out of the far mesh
struct Body {
  std::vector<Station> stations;  // front to back
  float paint = kPaint, cap_paint = kPaint;
  bool minor = false;
};

// a lifting surface: planform corners, thickness along axis (z for wings, y for fins); minor
// surfaces (a missile's canards) are left out of the far mesh
struct Surface {
  Vector3f root_le, root_te, tip_le, tip_te;
  float root_thickness_m = 0, tip_thickness_m = 0;
  bool vertical = false;  // a fin: thickness along y
  bool mirrored = false;  // also its mirror image in the x-z plane
  float paint = kPaint;
  bool minor = false;
};

// one shape
struct Airframe {
  std::vector<Body> bodies;
  std::vector<Surface> surfaces;
};

// a far body's outline: the front, the first and last of the widest, and the back station
std::vector<Station> far_stations(const std::vector<Station>& stations) {
  const auto area = [](const Station& s) { return s.half_width_m * s.half_height_m; };
  float widest = 0;
  for (const Station& s : stations) widest = std::max(widest, area(s));
  const auto wide = [&](const Station& s) { return area(s) >= 0.9f * widest; };
  const auto first = std::find_if(stations.begin(), stations.end(), wide);
  const auto last = std::find_if(stations.rbegin(), stations.rend(), wide);
  std::vector<Station> outline = {stations.front()};
  for (const Station* s : {&*first, &*last, &stations.back()}) {
    if (s->x_m != outline.back().x_m) outline.push_back(*s);
  }
  return outline;
}

// collects triangles with their flat normals, each wound counter-clockwise seen from outside
// (so its normal points out and the renderer can cull the faces turned away)
class Builder {
 public:
  explicit Builder(Mesh& mesh) : mesh_(mesh) {}

  // one triangle of a convex part, turned to face away from a point inside that part; a
  // degenerate one (from a ring that shrinks to a point) is dropped
  void triangle(const Vector3f& a, const Vector3f& b, const Vector3f& c, const Vector3f& inside,
                float paint) {
    const Vector3f normal = (b - a).cross(c - a);
    if (normal.norm() < kDegenerateArea_m2) return;
    if (normal.dot(a + b + c - 3 * inside) >= 0) {
      face(a, b, c, normal.normalized(), paint);
    } else {
      face(a, c, b, -normal.normalized(), paint);
    }
  }

  void quad(const Vector3f& a, const Vector3f& b, const Vector3f& c, const Vector3f& d,
            const Vector3f& inside, float paint) {
    triangle(a, b, c, inside, paint);
    triangle(a, c, d, inside, paint);
  }

  // a closed body through the stations; ends that are not points get a cap
  void loft(std::span<const Station> stations, int sides, float paint, float cap_paint) {
    assert(stations.size() >= 2);
    // octagons flat on top, diamonds pointed (so they keep the body's full width and height)
    const float turn = sides == kFarSides ? 0.0f : 0.5f;
    const auto ring = [sides, turn](const Station& s, int i) {
      const float angle = 2 * std::numbers::pi_v<float> * (static_cast<float>(i) + turn) /
                          static_cast<float>(sides);
      return Vector3f(s.x_m, s.y_m + s.half_width_m * std::cos(angle),
                      s.z_m + s.half_height_m * std::sin(angle));
    };
    const auto centre = [](const Station& s) { return Vector3f(s.x_m, s.y_m, s.z_m); };

    // the skin, one band of quads between consecutive stations (a convex frustum: its axis'
    // midpoint is inside)
    for (std::size_t k = 0; k + 1 < stations.size(); ++k) {
      const Vector3f inside = 0.5f * (centre(stations[k]) + centre(stations[k + 1]));
      for (int i = 0; i < sides; ++i) {
        const int j = (i + 1) % sides;
        quad(ring(stations[k], i), ring(stations[k], j), ring(stations[k + 1], j),
             ring(stations[k + 1], i), inside, paint);
      }
    }

    // end caps, fans around the centre, facing away from the next station
    const Station* ends[2][2] = {{&stations.front(), &stations[1]},
                                 {&stations.back(), &stations[stations.size() - 2]}};
    for (const auto& [end, next] : ends) {
      const Vector3f inside = 0.5f * (centre(*end) + centre(*next));
      for (int i = 0; i < sides; ++i)
        triangle(centre(*end), ring(*end, i), ring(*end, (i + 1) % sides), inside, cap_paint);
    }
  }

  // a surface with a diamond section, thickest at 40 % chord, closed at root and tip
  void thick_surface(const Surface& s, const Vector3f& le0, const Vector3f& te0,
                     const Vector3f& le1, const Vector3f& te1) {
    const Vector3f axis = s.vertical ? Vector3f::UnitY() : Vector3f::UnitZ();
    const Vector3f mid0 = le0 + 0.4f * (te0 - le0), mid1 = le1 + 0.4f * (te1 - le1);
    const Vector3f up0 = mid0 + 0.5f * s.root_thickness_m * axis;
    const Vector3f down0 = mid0 - 0.5f * s.root_thickness_m * axis;
    const Vector3f up1 = mid1 + 0.5f * s.tip_thickness_m * axis;
    const Vector3f down1 = mid1 - 0.5f * s.tip_thickness_m * axis;
    const Vector3f inside = 0.5f * (mid0 + mid1);

    // upper and lower skins, front and back of the thickest line, then the root and tip ribs
    quad(le0, le1, up1, up0, inside, s.paint);
    quad(up0, up1, te1, te0, inside, s.paint);
    quad(le0, down0, down1, le1, inside, s.paint);
    quad(down0, te0, te1, down1, inside, s.paint);
    quad(le0, up0, te0, down0, inside, s.paint);
    quad(le1, down1, te1, up1, inside, s.paint);
  }

  // the surface as one flat quad, twice back to back so that it is seen from either side
  void flat_surface(const Surface& s, const Vector3f& le0, const Vector3f& te0, const Vector3f& le1,
                    const Vector3f& te1) {
    for (const float side : {1.0f, -1.0f}) {
      const Vector3f inside = 0.5f * (le0 + te1) - side * (le1 - le0).cross(te0 - le0);
      quad(le0, le1, te1, te0, inside, s.paint);
    }
  }

  void airframe(const Airframe& a, Detail detail) {
    for (const Body& body : a.bodies) {
      if (detail == Detail::full) {
        loft(body.stations, kFullSides, body.paint, body.cap_paint);
      } else if (!body.minor) {
        loft(far_stations(body.stations), kFarSides, body.paint, body.cap_paint);
      }
    }
    const Vector3f mirror(1, -1, 1);
    for (const Surface& s : a.surfaces) {
      if (detail == Detail::far && s.minor) continue;
      const auto build = [&](const Vector3f& le0, const Vector3f& te0, const Vector3f& le1,
                             const Vector3f& te1) {
        if (detail == Detail::full) {
          thick_surface(s, le0, te0, le1, te1);
        } else {
          flat_surface(s, le0, te0, le1, te1);
        }
      };
      build(s.root_le, s.root_te, s.tip_le, s.tip_te);
      if (s.mirrored) {
        build(s.root_le.cwiseProduct(mirror), s.root_te.cwiseProduct(mirror),
              s.tip_le.cwiseProduct(mirror), s.tip_te.cwiseProduct(mirror));
      }
    }
  }

 private:
  // the three corners as given, with the face's unit normal
  void face(const Vector3f& a, const Vector3f& b, const Vector3f& c, const Vector3f& unit,
            float paint) {
    mesh_.vertices.push_back({a, unit, paint});
    mesh_.vertices.push_back({b, unit, paint});
    mesh_.vertices.push_back({c, unit, paint});
  }

  Mesh& mesh_;
};

// a wing or tailplane pair
Surface wing(Vector3f root_le, Vector3f root_te, Vector3f tip_le, Vector3f tip_te,
             float root_thickness_m, float tip_thickness_m, float paint = kPaint) {
  return {root_le, root_te, tip_le, tip_te, root_thickness_m, tip_thickness_m, false, true, paint};
}

// a fin (or pylon, or propeller blade): chords in the x-z plane
Surface fin(Vector3f root_le, Vector3f root_te, Vector3f tip_le, Vector3f tip_te, float thickness_m,
            float paint = kPaint) {
  return {root_le, root_te, tip_le, tip_te, thickness_m, 0.5f * thickness_m, true, false, paint};
}

// an F-16-sized fighter: 15 m long, 10 m span, swept wing, single fin, bubble canopy
Airframe small_jet() {
  return {{{{{8.0f, 0, 0.1f, 0, 0},
             {6.0f, 0, 0, 0.45f, 0.5f},
             {3.0f, 0, 0, 0.8f, 0.8f},
             {-3.0f, 0, 0, 0.95f, 0.85f},
             {-6.2f, 0, -0.1f, 0.6f, 0.6f},
             {-7.0f, 0, -0.1f, 0.45f, 0.45f}},
            kPaint,
            kTrim},
           {{{5.2f, 0, -0.45f, 0, 0},
             {3.8f, 0, -0.75f, 0.42f, 0.4f},
             {1.6f, 0, -0.7f, 0.38f, 0.35f},
             {0.2f, 0, -0.55f, 0, 0}},
            kTrim,
            kTrim,
            true}},
          {wing({2.5f, 0.8f, 0.1f}, {-3.5f, 0.8f, 0.1f}, {-2.6f, 5.0f, 0.1f}, {-4.0f, 5.0f, 0.1f},
                0.3f, 0.08f),
           wing({-4.6f, 0.6f, 0.0f}, {-7.0f, 0.6f, 0.0f}, {-6.4f, 2.8f, 0.05f},
                {-7.3f, 2.8f, 0.05f}, 0.15f, 0.05f),
           fin({-3.6f, 0, -0.7f}, {-6.9f, 0, -0.7f}, {-6.1f, 0, -4.0f}, {-7.2f, 0, -4.0f}, 0.2f)}};
}

// a Cessna-sized high-wing single: 8 m long, 11 m span, two-blade propeller stopped vertical
Airframe light_propeller() {
  return {{{{{3.4f, 0, 0.05f, 0, 0},
             {3.2f, 0, 0.05f, 0.35f, 0.35f},
             {2.2f, 0, 0, 0.55f, 0.6f},
             {0.6f, 0, -0.1f, 0.58f, 0.75f},
             {-1.2f, 0, -0.1f, 0.5f, 0.6f},
             {-4.5f, 0, -0.25f, 0.12f, 0.2f}}},
           {{{1.9f, 0, -0.45f, 0, 0},
             {1.1f, 0, -0.62f, 0.5f, 0.28f},
             {-0.6f, 0, -0.62f, 0.48f, 0.25f},
             {-1.2f, 0, -0.55f, 0, 0}},
            kTrim,
            kTrim,
            true}},
          {wing({1.1f, 0.3f, -0.85f}, {-0.5f, 0.3f, -0.85f}, {0.9f, 5.5f, -0.95f},
                {-0.4f, 5.5f, -0.95f}, 0.2f, 0.12f),
           wing({-3.4f, 0.1f, -0.25f}, {-4.5f, 0.1f, -0.25f}, {-3.8f, 1.7f, -0.25f},
                {-4.5f, 1.7f, -0.25f}, 0.1f, 0.06f),
           fin({-2.9f, 0, -0.4f}, {-4.5f, 0, -0.4f}, {-4.0f, 0, -1.7f}, {-4.6f, 0, -1.7f}, 0.12f),
           fin({3.45f, 0, 0.05f}, {3.3f, 0, 0.05f}, {3.45f, 0, -0.95f}, {3.3f, 0, -0.95f}, 0.18f,
               kTrim),
           fin({3.45f, 0, 0.05f}, {3.3f, 0, 0.05f}, {3.45f, 0, 1.05f}, {3.3f, 0, 1.05f}, 0.18f,
               kTrim)}};
}

// an airliner: 40 m long, 36 m span, swept low wing, two podded engines, dark intakes
Airframe large_jet() {
  Airframe a{
      {{{{20.0f, 0, 0.4f, 0, 0},
         {18.2f, 0, 0.2f, 1.3f, 1.4f},
         {15.0f, 0, 0, 2.0f, 2.05f},
         {-9.0f, 0, 0, 2.0f, 2.05f},
         {-16.5f, 0, -0.7f, 1.0f, 1.1f},
         {-20.0f, 0, -1.2f, 0, 0}}},
       {{{18.7f, 0, -0.5f, 0, 0},
         {17.6f, 0, -1.15f, 1.0f, 0.45f},
         {16.4f, 0, -1.45f, 1.1f, 0.5f},
         {15.4f, 0, -1.5f, 0, 0}},
        kTrim,
        kTrim,
        true}},
      {wing({4.5f, 1.8f, 1.2f}, {-4.0f, 1.8f, 1.2f}, {-8.5f, 18.0f, 0.2f}, {-10.5f, 18.0f, 0.2f},
            0.9f, 0.25f),
       wing({-13.6f, 0.9f, -0.7f}, {-18.2f, 0.9f, -0.7f}, {-17.6f, 7.0f, -1.2f},
            {-19.6f, 7.0f, -1.2f}, 0.35f, 0.12f),
       fin({-11.8f, 0, -1.8f}, {-18.6f, 0, -1.8f}, {-17.4f, 0, -9.0f}, {-20.0f, 0, -9.0f}, 0.5f)}};
  for (const float y : {-6.5f, 6.5f}) {
    a.bodies.push_back(
        {{{4.8f, y, 2.3f, 1.05f, 1.05f}, {3.0f, y, 2.3f, 1.2f, 1.2f}, {0.2f, y, 2.3f, 0.8f, 0.8f}},
         kPaint,
         kTrim});
    a.surfaces.push_back(
        fin({3.0f, y, 1.3f}, {0.0f, y, 1.3f}, {2.8f, y, 0.6f}, {-1.0f, y, 0.6f}, 0.3f));
  }
  return a;
}

// anything else: a plain straight-wing aircraft, 12 m long, 10 m span
Airframe generic() {
  return {{{{{6.0f, 0, 0, 0, 0},
             {4.5f, 0, 0, 0.6f, 0.6f},
             {-2.0f, 0, 0, 0.7f, 0.7f},
             {-6.0f, 0, -0.2f, 0.25f, 0.25f}}}},
          {wing({1.5f, 0.6f, 0}, {-0.8f, 0.6f, 0}, {0.8f, 5.0f, 0}, {-0.6f, 5.0f, 0}, 0.25f, 0.12f),
           wing({-4.6f, 0.2f, -0.2f}, {-6.0f, 0.2f, -0.2f}, {-5.3f, 2.0f, -0.2f},
                {-6.0f, 2.0f, -0.2f}, 0.1f, 0.06f),
           fin({-4.2f, 0, -0.5f}, {-6.0f, 0, -0.5f}, {-5.5f, 0, -2.2f}, {-6.1f, 0, -2.2f}, 0.14f)}};
}

// a heat-seeking air-to-air missile: 3 m long, 0.13 m body, cruciform tail fins 0.6 m tip to
// tip and smaller canards behind the seeker; a dark nozzle
Airframe missile() {
  constexpr float r = 0.065f;  // body radius
  Airframe a{{{{{1.5f, 0, 0, 0, 0},
                {1.4f, 0, 0, 0.035f, 0.035f},
                {1.25f, 0, 0, 0.06f, 0.06f},
                {1.1f, 0, 0, r, r},
                {-1.42f, 0, 0, r, r},
                {-1.5f, 0, 0, 0.055f, 0.055f}},
               kPaint,
               kTrim}},
             {}};
  // four surfaces in a cross: a pair mirrored across the x-z plane, one standing up and one
  // hanging down; roots inside the body (its octagon's flats are inside the stated radius)
  const auto cross = [&a](float root_le, float root_te, float tip_le, float tip_te, float tip,
                          float thickness_m, bool minor) {
    constexpr float root = 0.8f * r;
    Surface across = wing({root_le, root, 0}, {root_te, root, 0}, {tip_le, tip, 0},
                          {tip_te, tip, 0}, thickness_m, 0.5f * thickness_m);
    across.minor = minor;
    a.surfaces.push_back(across);
    for (const float side : {-1.0f, 1.0f}) {
      Surface upright = fin({root_le, 0, side * root}, {root_te, 0, side * root},
                            {tip_le, 0, side * tip}, {tip_te, 0, side * tip}, thickness_m);
      upright.minor = minor;
      a.surfaces.push_back(upright);
    }
  };
  cross(-1.12f, -1.48f, -1.36f, -1.5f, 0.3f, 0.012f, false);
  cross(1.02f, 0.82f, 0.86f, 0.8f, 0.2f, 0.01f, true);
  return a;
}

Airframe airframe(Shape shape) {
  switch (shape) {
    case Shape::small_jet:
      return small_jet();
    case Shape::light_propeller:
      return light_propeller();
    case Shape::large_jet:
      return large_jet();
    case Shape::generic:
      return generic();
    case Shape::missile:
      return missile();
  }
  return generic();
}

}  // namespace

Mesh make_aircraft_mesh(Shape shape, Detail detail) {
  Mesh mesh;
  Builder(mesh).airframe(airframe(shape), detail);
  return mesh;
}

ShapeDimensions shape_dimensions(Shape shape) {
  switch (shape) {
    case Shape::small_jet:
      return {15.0, 10.0, {4.0, 0.0, -0.8}};
    case Shape::light_propeller:
      return {8.0, 11.0, {0.8, -0.3, -0.4}};
    case Shape::large_jet:
      return {40.0, 36.0, {17.0, -0.5, -1.2}};
    case Shape::generic:
      return {12.0, 10.0, {3.5, 0.0, -0.8}};
    case Shape::missile:
      return {3.0, 0.6, {1.2, 0.0, 0.0}};  // the seeker's place, for a view from it
  }
  return {};
}

Eigen::Vector3f force_colour(std::uint8_t force_id) {
  switch (force_id) {
    case force_friendly:
      return {0.20f, 0.42f, 0.95f};
    case force_opposing:
      return {0.92f, 0.18f, 0.14f};
    case force_neutral:
      return {0.20f, 0.78f, 0.28f};
    default:
      return {0.80f, 0.80f, 0.76f};
  }
}

Eigen::Vector3f trim_colour() {
  return {0.10f, 0.11f, 0.13f};
}

}  // namespace disnode::render
