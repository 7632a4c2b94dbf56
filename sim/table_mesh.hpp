// The table of the mesh contact path (ContactModel::SimbodyMesh) as a triangle mesh of a brick. Simbody 3.7
// has no sphere-brick tracker, so the previous path meshes the table; its contact is an elastic foundation
// with one spring per triangle, at the triangle's centroid.
#pragma once

#include <dmc/spatial.hpp>

#include <SimTKcommon.h>

namespace dmc::sim {

/// How the brick's quadrilateral faces become triangles.
enum class MeshTriangulation {
  /// Simbody's own split (ContactGeometry::TriangleMesh from a PolygonalMesh): every quad along its v0-v2
  /// diagonal, the same way round on the whole face, so the mesh is not mirror symmetric: the triangles'
  /// centroids, where the springs sit, fall differently under a contact and under its mirror image.
  Diagonal,
  /// Each quad into four triangles around a vertex at its centre: the same faces, with the brick's mirror
  /// symmetries (a diagnostic of what the diagonal split decides).
  Centroid,
};

/// The largest resolution (ConfigError beyond it, naming the edge length): the extra vertices on the
/// brick's longest edge.
constexpr int kMaxMeshResolution = 300;

/// A brick of half extents `half` (m) at resolution max(half) / edgeLength (the rule Simbody's documentation
/// of PolygonalMesh::createBrickMesh gives for faces of edgeLength; createBrickMesh spreads those extra
/// vertices over the whole longest edge, so the faces come out about twice edgeLength), split into
/// triangles as `t` says.
SimTK::PolygonalMesh brickMesh(const Vec3& half, double edgeLength, MeshTriangulation t);

}  // namespace dmc::sim
