// VtkWriter: a run's frames as ParaView-ready VTK XML files (docs/paraview.md).
//  - particles (.vtp PolyData): one vertex per particle at its centre (m, mill frame of scene/scene.h) with the
//    point arrays id (int, the particle's index: the same in every frame, the .msf order and particles.csv's
//    id), species (int: 0 ball, 1 coal, as the .msf species byte and particles.csv), radius_m (m),
//    speed_m_s (m/s), velocity_m_s (3, m/s) and omega_rad_s (3, angular velocity, rad/s); positions and
//    these arrays are 32-bit floats (7 significant digits, what ParaView draws; the .msf frame beside
//    holds the doubles);
//  - the drum (.vtp PolyData): the triangles of DrumMesh (engine/drum_mesh.h) posed at the frame's drum angle,
//    with the cell array wall (int: 0 shell stave, 1 lifter, 2 end wall);
//  - both with the field arrays (64-bit floats) TimeValue (the frame's simulated time, s; t = 0 when the
//    drum starts to turn) and drum_angle_rad (drum rotation since t = 0, positive in the rotation direction, rad);
//  - a collection (.pvd) that lists the files by time, particles as part 0 and the drum as part 1.
// Binary files hold their arrays as appended raw bytes in this machine's byte order (stated in the file's
// byte_order attribute; UInt64 block headers); ascii files hold them as text, each number in the shortest
// form that reads back as the same value of its type, so both encodings carry the same numbers.
#pragma once

#include <string>
#include <vector>

#include "engine/drum_mesh.h"
#include "engine/frame.h"
#include "scene/scene_enums.h"

namespace millsim {

// VtkEncoding (binary or ascii) is the scene's outputs.vtk_encoding enum (scene/scene_enums.h).

/// Codes of the drum file's `wall` cell array.
enum class DrumWallCode : int { Stave = 0, Lifter = 1, EndWall = 2 };

/// Writes the particles of a frame atomically.
void write_particles_vtp(const std::string& path, const Frame& f, VtkEncoding encoding);

/// Writes the drum atomically: `mesh_at_zero` (the mesh at drum angle 0) posed at drum angle
/// `drum_angle_rad` (rad, from t = 0 in the direction of rotation), at simulated time `time_s` (s).
void write_drum_vtp(const std::string& path, const DrumMesh& mesh_at_zero, double time_s, double drum_angle_rad, VtkEncoding encoding);

/// One file of a collection.
struct PvdDataSet {
  double time_s = 0;  ///< the `timestep` attribute: the frame's simulated time. s
  int part = 0;       ///< 0 particles, 1 drum
  std::string file;   ///< path relative to the .pvd file
};

/// Writes a ParaView collection file atomically, its data sets in the order given.
void write_pvd(const std::string& path, const std::vector<PvdDataSet>& sets);

}  // namespace millsim
