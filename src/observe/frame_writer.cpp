#include "observe/frame_writer.h"

#include <cmath>
#include <cstdio>

#include "io/frame_file.h"
#include "util/output.h"

namespace millsim {
namespace {

std::string frame_name(const char* stem, int k) {
  char name[64];
  std::snprintf(name, sizeof name, "%s_%06d", stem, k);
  return name;
}

}  // namespace

void FrameWriter::begin(const RunContext& ctx, const Frame& initial) {
  ctx_ = &ctx;
  dir_ = join_path(ctx.out_dir, "frames");
  vtk_ = ctx.scene.outputs.vtk;
  encoding_ = ctx.scene.outputs.vtk_encoding;
  if (vtk_) drum_ = make_drum_mesh(ctx.geometry);
  make_output_dir(dir_, "frames directory");
  clock_ = SimClock::multiples(initial.time_s, ctx.scene.outputs.frames_every_s);
  if (clock_.tick(initial.time_s)) write(initial);
}

void FrameWriter::write(const Frame& f) {
  write_frame_binary(join_path(dir_, frame_name("frame", written_) + ".msf"), f, ctx_->engine.name, ctx_->scene.name, ctx_->scene.resolved_toml);
  if (vtk_) {
    write_particles_vtp(join_path(dir_, frame_name("frame", written_) + ".vtp"), f, encoding_);
    write_drum_vtp(join_path(dir_, frame_name("drum", written_) + ".vtp"), drum_, f.time_s, f.drum_angle_rad, encoding_);
  }
  // Counted once all its files are there: a frame whose writing failed is not listed.
  frame_times_s_.push_back(f.time_s);
  ++written_;
}

void FrameWriter::observe(const Frame& f) {
  if (clock_.tick(f.time_s)) write(f);
}

std::vector<PvdDataSet> FrameWriter::collection() const {
  std::vector<PvdDataSet> sets;
  for (int k = 0; k < int(frame_times_s_.size()); ++k) {
    sets.push_back({frame_times_s_[k], 0, frame_name("frame", k) + ".vtp"});
    sets.push_back({frame_times_s_[k], 1, frame_name("drum", k) + ".vtp"});
  }
  return sets;
}

// A partial run (interrupted, or stopped by a health check) lists the frames it wrote.
void FrameWriter::finish(Measurements& j, bool) {
  if (vtk_) write_pvd(join_path(dir_, "frames.pvd"), collection());
  j.put_count("frames_written", written_);
}

void FrameWriter::save(StateWriter& w) const {
  w.put("frames.clock", clock_);
  w.put("frames.times_s", frame_times_s_);
}

// As begin(), without writing the frame (it was seen before the checkpoint).
void FrameWriter::resume(const RunContext& ctx, const Frame&, StateReader& r) {
  ctx_ = &ctx;
  dir_ = join_path(ctx.out_dir, "frames");
  vtk_ = ctx.scene.outputs.vtk;
  encoding_ = ctx.scene.outputs.vtk_encoding;
  if (vtk_) drum_ = make_drum_mesh(ctx.geometry);
  make_output_dir(dir_, "frames directory");
  r.get("frames.clock", clock_);
  r.get("frames.times_s", frame_times_s_);
  written_ = int(frame_times_s_.size());
}

}  // namespace millsim
