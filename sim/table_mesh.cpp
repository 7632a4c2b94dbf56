#include "table_mesh.hpp"

#include <dmc/errors.hpp>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace dmc::sim {

SimTK::PolygonalMesh brickMesh(const Vec3& half, double edgeLength, MeshTriangulation t) {
  if (!(edgeLength > 0.0) || !(half.minCoeff() > 0.0))
    throw std::invalid_argument("brickMesh: the half extents and the edge length must be > 0");
  // The resolution: the triangles grow with its square, and Simbody builds a tree over them and searches it
  // in every step (600, mesh_edge_length 1 mm on the 1.2 m table, took 26 s to set up; 2000 did not finish
  // in 90 s). 300 is 4 mm faces on that table.
  const double resolution = std::floor(half.maxCoeff() / edgeLength + 0.5);
  if (!(resolution <= kMaxMeshResolution)) {
    char what[200];
    std::snprintf(what, sizeof what, "scene.table.mesh_edge_length: %g m gives the table's mesh a resolution of %.0f "
                  "(extra vertices on its longest edge): at most %d", edgeLength, resolution, kMaxMeshResolution);
    throw ConfigError(what);
  }
  SimTK::PolygonalMesh quads =
      SimTK::PolygonalMesh::createBrickMesh(SimTK::Vec3(half.x(), half.y(), half.z()), static_cast<int>(resolution));
  if (t == MeshTriangulation::Diagonal) return quads;  // Simbody's TriangleMesh splits the quads itself
  SimTK::PolygonalMesh out;
  for (int v = 0; v < quads.getNumVertices(); ++v) out.addVertex(quads.getVertexPosition(v));
  for (int f = 0; f < quads.getNumFaces(); ++f) {
    const int n = quads.getNumVerticesForFace(f);
    SimTK::Vec3 centre(0);
    for (int k = 0; k < n; ++k) centre += quads.getVertexPosition(quads.getFaceVertex(f, k));
    const int c = out.addVertex(centre / n);
    for (int k = 0; k < n; ++k) {  // the quad's winding kept: the outward normals stay outward
      SimTK::Array_<int> tri(3);
      tri[0] = quads.getFaceVertex(f, k);
      tri[1] = quads.getFaceVertex(f, (k + 1) % n);
      tri[2] = c;
      out.addFace(tri);
    }
  }
  return out;
}

}  // namespace dmc::sim
