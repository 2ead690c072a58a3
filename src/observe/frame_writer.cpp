#include "observe/frame_writer.h"

#include <cmath>
#include <cstdio>

#include "io/frame_file.h"
#include "util/output.h"

namespace millsim {

void FrameWriter::begin(const RunContext& ctx, const Frame& initial) {
  ctx_ = &ctx;
  dir_ = join_path(ctx.out_dir, "frames");
  make_output_dir(dir_, "frames directory");
  clock_ = SimClock::multiples(initial.time_s, ctx.scene.outputs.frames_every_s);
  if (clock_.tick(initial.time_s)) write(initial);
}

void FrameWriter::write(const Frame& f) {
  char name[64];
  std::snprintf(name, sizeof name, "frame_%06d", written_++);
  write_frame_binary(join_path(dir_, std::string(name) + ".msf"), f, ctx_->engine.name, ctx_->scene.name, ctx_->scene.resolved_toml);
  if (ctx_->scene.outputs.vtk) write_frame_vtk(join_path(dir_, std::string(name) + ".vtk"), f);
}

void FrameWriter::observe(const Frame& f) {
  if (clock_.tick(f.time_s)) write(f);
}

void FrameWriter::finish(Measurements& j, bool) { j.put_count("frames_written", written_); }

void FrameWriter::save(StateWriter& w) const {
  w.put("frames.clock", clock_);
  w.put("frames.written", written_);
}

void FrameWriter::resume(const RunContext& ctx, const Frame&, StateReader& r) {
  ctx_ = &ctx;
  dir_ = join_path(ctx.out_dir, "frames");
  make_output_dir(dir_, "frames directory");
  r.get("frames.clock", clock_);
  r.get("frames.written", written_);
}

}  // namespace millsim
