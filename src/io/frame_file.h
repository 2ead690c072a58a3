// Particle frame files.
//  - millsim binary frames (.msf): self-describing, read back by `millsim render` and the analysis tools.
//    Layout (little-endian): 8 bytes "MSFRAME1"; uint64 n = length of a JSON header; the header (step,
//    time_s, drum_angle_rad, drum_speed_rad_s, particles, engine, scene_toml: the resolved scene); then
//    for every particle, as arrays in this order: position (3 x f64, m), velocity (3 x f64, m/s),
//    angular velocity (3 x f64, rad/s), radius (f64, m), mass (f64, kg), species (u8: 0 ball, 1 coal); then
//    the arrays the header lists under "arrays" (format "millsim frame 2"; absent in format 1), in this order
//    where present: contacts (u16: touching neighbours and walls), contact_force_N, normal_force_N,
//    pressure_Pa (f64 each: Frame's particle fields, outputs.particle_forces; docs/particle_fields.md).
// The ParaView files beside them are io/vtk_writer.h's.
#pragma once

#include <string>

#include "engine/frame.h"

namespace millsim {

/// A frame read back from a file, with what it says about its run.
struct StoredFrame {
  Frame frame;
  std::string engine;      ///< engine that produced it
  std::string scene_toml;  ///< the resolved scene of the run
  std::string scene_name;  ///< its name
};

/// Writes a binary frame atomically.
void write_frame_binary(const std::string& path, const Frame& f, const std::string& engine, const std::string& scene_name,
                        const std::string& scene_toml);
/// Reads a binary frame; throws InputError naming the file on a bad or truncated file.
StoredFrame read_frame_binary(const std::string& path);

}  // namespace millsim
