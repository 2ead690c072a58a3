#include "engine/bullet/bullet_liner_mesh.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "scene/shell_angle.h"

namespace millsim {

std::vector<BulletMeshPart> make_bullet_mesh_parts(const LinerMesh& m, int segments) {
  segments = std::max(1, segments);
  std::vector<BulletMeshPart> parts(static_cast<size_t>(segments));
  for (auto& p : parts) p.triangles = std::make_unique<btTriangleMesh>(true, false);
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    const auto& v = m.triangles[t];
    const Eigen::Vector3d a = m.vertices[size_t(v[0])], b = m.vertices[size_t(v[1])], c = m.vertices[size_t(v[2])];
    const Eigen::Vector3d g = (a + b + c) / 3;
    const int s = std::clamp(int(shell_theta_deg(g.y(), g.z()) / 360 * segments), 0, segments - 1);  // by the centroid's shell angle
    auto bt = [](const Eigen::Vector3d& x) { return btVector3(btScalar(x.x()), btScalar(x.y()), btScalar(x.z())); };
    parts[size_t(s)].triangles->addTriangle(bt(a), bt(b), bt(c), false);  // no welding: the mesh is welded already
    parts[size_t(s)].facet_of.push_back(m.facet_of[t]);
  }
  std::erase_if(parts, [](const BulletMeshPart& p) { return p.facet_of.empty(); });
  for (auto& p : parts) {
    p.shape = std::make_unique<btBvhTriangleMeshShape>(p.triangles.get(), true);
    p.shape->setMargin(0);  // the triangles are the surface: no margin
    p.edges = std::make_unique<btTriangleInfoMap>();
    btGenerateInternalEdgeInfo(p.shape.get(), p.edges.get());
  }
  return parts;
}

void adjust_mesh_contact(btManifoldPoint& cp, const btCollisionObjectWrapper* w0, int part0, int index0, const btCollisionObjectWrapper* w1, int part1,
                         int index1) {
  const auto is_mesh = [](const btCollisionObjectWrapper* w) {
    return w->getCollisionObject()->getCollisionShape()->getShapeType() == TRIANGLE_MESH_SHAPE_PROXYTYPE;
  };
  if (is_mesh(w0)) btAdjustInternalEdgeContacts(cp, w0, w1, part0, index0);
  else if (is_mesh(w1)) btAdjustInternalEdgeContacts(cp, w1, w0, part1, index1);
}

}  // namespace millsim
