// Tests render/mesh.hpp: each aircraft (and the missile) mesh is closed, left-right symmetric,
// nose forward, fin up, as big as shape_dimensions() says, with unit face normals; and the force
// paints.

#include "render/mesh.hpp"

#include <gtest/gtest.h>

#include <array>
#include <map>
#include <tuple>

namespace disnode::render {
namespace {

constexpr std::array<Shape, 5> kAllShapes = {Shape::small_jet, Shape::light_propeller,
                                             Shape::large_jet, Shape::generic, Shape::missile};
constexpr float kNormalTol = 1e-5f;
constexpr float kMirrorTol_m = 1e-5f;
constexpr double kSizeTol = 0.03;  // extent vs stated dimensions, relative
constexpr std::size_t kMinTriangles = 40, kMaxTriangles = 300;

class AircraftMesh : public ::testing::TestWithParam<Shape> {
 protected:
  Mesh mesh = make_aircraft_mesh(GetParam());
  ShapeDimensions dims = shape_dimensions(GetParam());

  Eigen::AlignedBox3f extent() const {
    Eigen::AlignedBox3f box;
    for (const MeshVertex& v : mesh.vertices) box.extend(v.position_body_m);
    return box;
  }
};

TEST_P(AircraftMesh, IsATriangleListOfAFewDozenToAFewHundredTriangles) {
  ASSERT_EQ(mesh.vertices.size() % 3, 0u);
  const std::size_t triangles = mesh.vertices.size() / 3;
  EXPECT_GE(triangles, kMinTriangles);
  EXPECT_LE(triangles, kMaxTriangles);
}

TEST_P(AircraftMesh, NormalsAreUnitAndPerpendicularToTheirFace) {
  for (std::size_t i = 0; i < mesh.vertices.size(); i += 3) {
    const Eigen::Vector3f a = mesh.vertices[i].position_body_m;
    const Eigen::Vector3f b = mesh.vertices[i + 1].position_body_m;
    const Eigen::Vector3f c = mesh.vertices[i + 2].position_body_m;
    const Eigen::Vector3f n = mesh.vertices[i].normal_body;
    EXPECT_NEAR(n.norm(), 1.0f, kNormalTol);
    EXPECT_NEAR(n.dot((b - a).normalized()), 0.0f, kNormalTol);
    EXPECT_NEAR(n.dot((c - a).normalized()), 0.0f, kNormalTol);
    EXPECT_GT((b - a).cross(c - a).norm(), 0.0f) << "degenerate triangle " << i / 3;
  }
}

TEST_P(AircraftMesh, IsClosedEveryEdgeSharedByAnEvenNumberOfTriangles) {
  // a closed surface uses each undirected edge twice (coinciding parts may add pairs)
  using Key = std::tuple<float, float, float, float, float, float>;
  std::map<Key, int> edges;
  for (std::size_t i = 0; i < mesh.vertices.size(); i += 3) {
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3f p = mesh.vertices[i + static_cast<std::size_t>(k)].position_body_m;
      Eigen::Vector3f q = mesh.vertices[i + static_cast<std::size_t>((k + 1) % 3)].position_body_m;
      if (std::tie(q.x(), q.y(), q.z()) < std::tie(p.x(), p.y(), p.z())) std::swap(p, q);
      ++edges[{p.x(), p.y(), p.z(), q.x(), q.y(), q.z()}];
    }
  }
  for (const auto& [edge, count] : edges) EXPECT_EQ(count % 2, 0);
}

// both meshes: each edge is walked once each way (faces wound consistently), the normals agree
// with the winding, and the enclosed volume is positive (counter-clockwise seen from outside),
// which the renderer's back-face culling relies on
TEST_P(AircraftMesh, FacesAreWoundCounterClockwiseSeenFromOutside) {
  for (const Detail detail : {Detail::full, Detail::far}) {
    const Mesh m = make_aircraft_mesh(GetParam(), detail);
    using Key = std::tuple<float, float, float, float, float, float>;
    std::map<Key, int> directed;
    double volume_m3 = 0;
    for (std::size_t i = 0; i < m.vertices.size(); i += 3) {
      const Eigen::Vector3f a = m.vertices[i].position_body_m;
      const Eigen::Vector3f b = m.vertices[i + 1].position_body_m;
      const Eigen::Vector3f c = m.vertices[i + 2].position_body_m;
      EXPECT_GT((b - a).cross(c - a).dot(m.vertices[i].normal_body), 0.0f) << "triangle " << i / 3;
      volume_m3 += a.cast<double>().dot(b.cast<double>().cross(c.cast<double>())) / 6;
      for (const auto& [p, q] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
        ++directed[{p.x(), p.y(), p.z(), q.x(), q.y(), q.z()}];
      }
    }
    for (const auto& [edge, count] : directed) {
      const auto& [px, py, pz, qx, qy, qz] = edge;
      const auto reverse = directed.find({qx, qy, qz, px, py, pz});
      EXPECT_EQ(count, reverse == directed.end() ? 0 : reverse->second)
          << (detail == Detail::full ? "full" : "far") << " edge " << px << "," << py << "," << pz
          << " -> " << qx << "," << qy << "," << qz;
    }
    EXPECT_GT(volume_m3, 0.0);
  }
}

TEST_P(AircraftMesh, IsSymmetricAboutTheBodyXzPlane) {
  // every vertex has a mirror image (y -> -y) somewhere in the mesh
  for (const MeshVertex& v : mesh.vertices) {
    const Eigen::Vector3f mirror(v.position_body_m.x(), -v.position_body_m.y(),
                                 v.position_body_m.z());
    bool found = false;
    for (const MeshVertex& w : mesh.vertices) {
      if ((w.position_body_m - mirror).norm() < kMirrorTol_m) {
        found = true;
        break;
      }
    }
    ASSERT_TRUE(found) << v.position_body_m.transpose();
  }
}

TEST_P(AircraftMesh, ExtentMatchesTheStatedDimensions) {
  const Eigen::AlignedBox3f box = extent();
  EXPECT_NEAR(box.sizes().x(), dims.length_m, kSizeTol * dims.length_m);
  EXPECT_NEAR(box.sizes().y(), dims.span_m, kSizeTol * dims.span_m);
  EXPECT_TRUE(box.contains(dims.eye_body_m.cast<float>()));
}

TEST_P(AircraftMesh, NoseForwardWingsSidewaysFinUp) {
  const Eigen::AlignedBox3f box = extent();
  // the nose is the frontmost point, on the centreline: its y is 0
  const MeshVertex* nose = &mesh.vertices.front();
  for (const MeshVertex& v : mesh.vertices) {
    if (v.position_body_m.x() > nose->position_body_m.x()) nose = &v;
  }
  EXPECT_NEAR(nose->position_body_m.y(), 0.0f, kMirrorTol_m);
  EXPECT_GT(box.max().x(), 0.3f * static_cast<float>(dims.length_m));
  // the wing tips are the widest points; the fin top is the highest (most negative z), standing
  // well above the body
  EXPECT_NEAR(box.max().y(), 0.5f * static_cast<float>(dims.span_m),
              kSizeTol * static_cast<float>(dims.span_m));
  EXPECT_LT(box.min().z(), -0.08f * static_cast<float>(dims.length_m));
  const MeshVertex* top = &mesh.vertices.front();
  for (const MeshVertex& v : mesh.vertices) {
    if (v.position_body_m.z() < top->position_body_m.z()) top = &v;
  }
  EXPECT_LT(top->position_body_m.x(), 0.0f) << "the highest point should be the tail fin";
}

TEST_P(AircraftMesh, IsMostlyPaintedInTheForceColour) {
  std::size_t painted = 0;
  for (const MeshVertex& v : mesh.vertices) painted += v.paint == 1.0f ? 1 : 0;
  EXPECT_GT(painted, mesh.vertices.size() / 2);
}

TEST_P(AircraftMesh, FarMeshHasTheSameExtentWithAFractionOfTheTriangles) {
  const Mesh far = make_aircraft_mesh(GetParam(), Detail::far);
  ASSERT_EQ(far.vertices.size() % 3, 0u);
  EXPECT_LE(3 * far.vertices.size(), mesh.vertices.size());
  Eigen::AlignedBox3f box;
  for (const MeshVertex& v : far.vertices) box.extend(v.position_body_m);
  EXPECT_LT((box.min() - extent().min()).norm(), kSizeTol * dims.length_m);
  EXPECT_LT((box.max() - extent().max()).norm(), kSizeTol * dims.length_m);
}

INSTANTIATE_TEST_SUITE_P(Shapes, AircraftMesh, ::testing::ValuesIn(kAllShapes));

TEST(ForceColour, EachForceHasItsDominantChannel) {
  const Eigen::Vector3f friendly = force_colour(force_friendly);
  const Eigen::Vector3f opposing = force_colour(force_opposing);
  const Eigen::Vector3f neutral = force_colour(force_neutral);
  const Eigen::Vector3f other = force_colour(force_other);
  EXPECT_GT(friendly.z(), friendly.x() + 0.4f);  // blue
  EXPECT_GT(friendly.z(), friendly.y() + 0.4f);
  EXPECT_GT(opposing.x(), opposing.y() + 0.4f);  // red
  EXPECT_GT(opposing.x(), opposing.z() + 0.4f);
  EXPECT_GT(neutral.y(), neutral.x() + 0.4f);  // green
  EXPECT_GT(neutral.y(), neutral.z() + 0.4f);
  EXPECT_LT(other.maxCoeff() - other.minCoeff(), 0.1f);  // grey
  EXPECT_EQ(force_colour(77), other);                    // unknown IDs paint as other
}

}  // namespace
}  // namespace disnode::render
