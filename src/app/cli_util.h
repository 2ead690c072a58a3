// Helpers shared by the command implementations.
#pragma once

// Vector options (--set, positional file lists) take every occurrence whole: cxxopts would otherwise split a
// value at its commas (--set 'charge.ball_classes=[{...}, {...}]'). argv strings cannot hold a NUL.
#define CXXOPTS_VECTOR_DELIMITER '\0'
#include <cxxopts.hpp>
#include <string>

#include "scene/scene.h"
#include <vector>

namespace millsim::app {

/// Parses options; on a parse error throws InputError naming the command and the option.
cxxopts::ParseResult parse_or_throw(cxxopts::Options& opts, int argc, char** argv);

/// The value of a required --out: refused when missing or empty (an empty --out would write nothing).
std::string required_out(const cxxopts::ParseResult& r, const std::string& program, const char* what = "an output directory");

/// Prints help and returns true when --help was given.
bool handle_help(const cxxopts::Options& opts, const cxxopts::ParseResult& r);

/// Parses "0,5,10,15" into numbers; throws InputError naming the option.
std::vector<double> parse_number_list(const std::string& text, const std::string& option);

/// Splits "a,b,c" into its items (empty items dropped).
std::vector<std::string> parse_list(const std::string& text);

/// Finds a scene by path: as given, then under the scenes/ folder of the source tree.
std::string resolve_scene_path(const std::string& path);

/// The scenes/ folder of this millsim (env MILLSIM_SCENES, ./scenes, or the source tree's).
std::string scenes_dir();

}  // namespace millsim::app
