// WallHit: where a sphere meets a wall of the DEM's drum (a box, a mesh facet or an end wall).
#pragma once

#include <Eigen/Core>

namespace millsim {

struct WallHit {
  Eigen::Vector3d point;   ///< closest point of the wall to the sphere centre, mill frame. m
  Eigen::Vector3d normal;  ///< unit normal from the wall towards the sphere centre
  double overlap_m = 0;    ///< radius minus the centre's distance from the wall (> 0 touching). m
};

}  // namespace millsim
