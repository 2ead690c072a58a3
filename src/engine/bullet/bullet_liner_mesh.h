// BulletLinerMesh: a mesh liner (engine/liner_mesh.h) as Bullet shapes. The mesh is cut into the shell's angular
// segments (each a kinematic body of its own, as the staves' compounds are), each a btBvhTriangleMeshShape —
// Bullet's shape for static and kinematic triangle meshes, with a bounding-volume tree over its triangles — with
// its internal-edge map (btTriangleInfoMap): Bullet's sphere-triangle test gives a sphere rolling over the seam
// of two triangles of one face, or near a concave edge, a tilted normal; btAdjustInternalEdgeContacts, called from
// the contact callback, turns it back to the face's. The mesh shape is the body's own shape, not a compound's
// child: the edge adjustment reads the triangle mesh from the body (a compound would hide it).
#pragma once

#include <btBulletCollisionCommon.h>
#include <BulletCollision/CollisionDispatch/btInternalEdgeUtility.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "engine/liner_mesh.h"

namespace millsim {

/// One angular segment of the mesh: its triangles, shape and edge map, and each local triangle's facet.
struct BulletMeshPart {
  std::unique_ptr<btTriangleMesh> triangles;
  std::unique_ptr<btBvhTriangleMeshShape> shape;
  std::unique_ptr<btTriangleInfoMap> edges;
  std::vector<std::int32_t> facet_of;  ///< facet (LinerMesh) of each of the part's triangles, by Bullet's triangle index
};

/// The mesh in `segments` angular segments (by each triangle's centroid, drum frame at angle 0); segments left
/// empty are not returned.
std::vector<BulletMeshPart> make_bullet_mesh_parts(const LinerMesh& mesh, int segments);

/// For a contact callback: when one side of the contact is a mesh part, its normal adjusted at internal edges.
void adjust_mesh_contact(btManifoldPoint& cp, const btCollisionObjectWrapper* w0, int part0, int index0, const btCollisionObjectWrapper* w1, int part1,
                         int index1);

}  // namespace millsim
