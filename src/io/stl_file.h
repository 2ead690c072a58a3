// STL files: the triangles of an ASCII or binary STL (the two forms CAD tools write), for liners from CAD
// (mill.liner.kind = "stl", engine/liner_mesh.h). Facet normals in the file are not used: a triangle's
// orientation is its vertex order (right-hand rule), as LIGGGHTS and most CAD readers take it.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "engine/drum_mesh.h"

namespace millsim {

/// Reads the STL file `path`, every coordinate multiplied by unit_m (m per file unit: 1 for metres, 0.001 for
/// millimetres). ASCII ("solid" ... "endsolid") and binary (80-byte header, count, 50-byte records) are told
/// apart by their content, not the first word alone (binary files often begin with "solid" too).
/// Throws InputError naming the file and, where it applies, the line (ASCII) or triangle (1-based): a file
/// that cannot be read, is empty, truncated, malformed, has a non-finite coordinate, holds no triangle or more
/// than max_triangles. When checksum_hex is given, it receives the FNV-1a 64 of the file's bytes (16 hex digits),
/// taken from the same single read (mill.liner.stl_checksum).
std::vector<Triangle> read_stl(const std::string& path, double unit_m, std::size_t max_triangles, std::string* checksum_hex = nullptr);

/// Writes a binary STL (80-byte header naming `name`); throws OutputError on an I/O failure. Coordinates in m,
/// as float (the format's); facet normals from the vertex order.
void write_stl_binary(const std::string& path, const std::string& name, const std::vector<Triangle>& triangles);

}  // namespace millsim
