// Helpers shared by the command implementations: the options every scene command repeats (SCENE, --set,
// --engine, --out, --quiet) with the same names, help and checks in every command, engine names, number
// lists and the messages of missing options.
#pragma once

// Vector options (--set, positional file lists) take every occurrence whole: cxxopts would otherwise split a
// value at its commas (--set 'charge.ball_classes=[{...}, {...}]'). argv strings cannot hold a NUL.
#define CXXOPTS_VECTOR_DELIMITER '\0'
#include <cxxopts.hpp>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace millsim {
struct SweepOptions;
}  // namespace millsim

namespace millsim::app {

/// Adds -h/--help (the last option of the help text) and parses argv into `r`; on a parse error throws
/// InputError naming the command and the option. Returns false when --help was given: the help is printed
/// and the command exits 0.
bool parse_command(cxxopts::Options& opts, int argc, char** argv, cxxopts::ParseResult& r);

// ---- The scene options. Each add_* declares the option; the matching reader checks and returns it.

/// A text option's value, "" when it was not given. Text options that may be left out are declared without
/// a default value, so the help shows no empty '(default: "")'.
std::string text_arg(const cxxopts::ParseResult& r, const std::string& name);

/// SCENE, the command's one positional argument (option name "scene").
void add_scene_option(cxxopts::Options& opts, const std::string& help = "scene file");
/// The SCENE given, resolved by resolve_scene_path; refused when missing (`example` is a scene file the
/// message suggests).
std::string scene_arg(const cxxopts::ParseResult& r, const std::string& program, const std::string& example = "scenes/paper/fill0.toml");

/// --set section.key=value, repeatable, applied in the order given.
void add_set_option(cxxopts::Options& opts, const std::string& help = "override a scene key, section.key=value (repeatable)");
/// The --set values in the order given (none: empty).
std::vector<std::string> set_args(const cxxopts::ParseResult& r);

/// --engine: one engine name (default "" = the scene's engine.kind) or, for the commands that sweep
/// engines, a comma-separated list (see parse_engine_list).
void add_engine_option(cxxopts::Options& opts, const std::string& help, const std::string& default_value);

/// --out DIR: the output directory, created if missing. With a default_dir the option may be left out;
/// without one it is required.
void add_out_option(cxxopts::Options& opts, const std::string& help = "output directory", const std::string& default_dir = "");
/// The --out directory (or its default). Refused when missing without a default, or empty (an empty
/// --out would write nothing); `what` says what is allowed.
std::string out_arg(const cxxopts::ParseResult& r, const std::string& program, const char* what = "an output directory");

/// --quiet: no progress on stderr (the progress line, the per-run lines); results and errors still printed.
void add_quiet_option(cxxopts::Options& opts);
/// --quiet was given.
bool quiet(const cxxopts::ParseResult& r);

/// --jobs: runs in parallel, 0 = one per core; InputError when negative.
int jobs_arg(const cxxopts::ParseResult& r);

/// --own-beds: every run settles its own charge. By default the runs of a command that share a mill,
/// charge, contact laws and settling start from one settled bed (run/shared_bed.h) kept in DIR/beds.
void add_bed_option(cxxopts::Options& opts);
/// How a command's sweep runs (run/sweep.h): `jobs` at once, --quiet, --restart, and shared beds under
/// DIR/beds unless --own-beds.
SweepOptions sweep_args(const cxxopts::ParseResult& r, const std::string& dir, int jobs = 1);
/// Whether to draw a progress line: stderr is a terminal and --quiet was not given.
bool progress_line(const cxxopts::ParseResult& r);

// ---- Values.

/// An engine name: "bullet" or "dem"; anything else is refused naming `option`.
EngineKind parse_engine(const std::string& name, const std::string& option = "--engine");
/// A comma-separated list of engine names ("bullet,dem"), each checked by parse_engine.
std::vector<EngineKind> parse_engine_list(const std::string& text, const std::string& option = "--engine");

/// What a number list (parse_number_list) accepts.
struct NumberListRule {
  double lo = -1e308, hi = 1e308;                                    ///< every item within [lo, hi]
  std::string allowed = "a comma-separated list such as 0,5,10,15";  ///< for the messages
  bool allow_empty = false;                                          ///< "" is an empty list, not refused
  std::string refusal = "is not a finite number";                    ///< "OPTION: 'item' <refusal>; allowed: ..."
};
/// Parses "0,5,10,15" into finite numbers; throws InputError naming the option and what is allowed.
std::vector<double> parse_number_list(const std::string& text, const std::string& option, const NumberListRule& rule = {});

/// Splits "a,b,c" into its items (empty items dropped).
std::vector<std::string> parse_list(const std::string& text);

/// Refuses a missing required option: "PROGRAM: --NAME: missing; allowed: ALLOWED".
void require_option(const cxxopts::ParseResult& r, const std::string& name, const std::string& program, const std::string& allowed);

/// The command line as given (argv joined with spaces), for manifests.
std::string command_line(int argc, char** argv);

/// Finds a scene by path: as given, then under the scenes/ folder of the source tree.
std::string resolve_scene_path(const std::string& path);

/// The scenes/ folder of this millsim (env MILLSIM_SCENES, ./scenes, or the source tree's).
std::string scenes_dir();

}  // namespace millsim::app
