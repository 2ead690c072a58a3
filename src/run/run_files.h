// RunFiles: the files `millsim run` owns in its output folder (DIR). A fresh run into a folder that holds an
// earlier run's files clears them first, so that no frame, picture or table of the earlier run sits beside
// the new summary (where the Python reader, render or a study would take it for the new run's). Only the
// names below are removed; any other file in DIR is kept, and so is a subfolder that still holds one. A
// resumed run (--resume DIR) clears nothing: the folder is its own.
//
// The names: summary.json, manifest.json, checkpoint.msc, settled_bed.msf, every table an observer writes
// (timeseries.csv, flights.csv, ...), each picture with its gnuplot script and log (NAME.png, NAME.gp,
// NAME.gp.log), in frames/: frame_NNNNNN.msf, frame_NNNNNN.vtp, drum_NNNNNN.vtp and frames.pvd, and in
// snapshots/: frame_NNNNNN.png. frames/ and snapshots/ go too when the clear leaves them empty.
#pragma once

#include <string>
#include <vector>

namespace millsim {

/// Whether `relative` (a path inside a run's folder, '/'-separated: "flights.csv", "frames/frame_000003.msf")
/// names a file millsim run writes.
bool is_run_file(const std::string& relative);

/// The files of an earlier run cleared from a folder.
struct ClearedRun {
  std::vector<std::string> files;  ///< the removed files, relative to the folder, sorted
  bool had_checkpoint = false;     ///< checkpoint.msc was among them (an unfinished run's state)
};

/// Removes every run file (is_run_file) in `dir`, frames/ and snapshots/, and those two when left empty.
/// Throws OutputError naming the file that cannot be removed.
ClearedRun clear_earlier_run(const std::string& dir);

/// One line for the user: "DIR: cleared N files of an earlier run (...)", or "" when nothing was cleared.
std::string cleared_run_line(const std::string& dir, const ClearedRun& c);

}  // namespace millsim
