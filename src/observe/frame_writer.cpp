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
  every_ = ctx.scene.outputs.frames_every_s;
  next_ = std::ceil(initial.time_s / every_ - 1e-9) * every_;
  if (initial.time_s >= next_ - 1e-12) {
    write(initial);
    next_ += every_;
  }
}

void FrameWriter::write(const Frame& f) {
  char name[64];
  std::snprintf(name, sizeof name, "frame_%06d", written_++);
  write_frame_binary(join_path(dir_, std::string(name) + ".msf"), f, ctx_->engine.name, ctx_->scene.name, ctx_->scene.resolved_toml);
  if (ctx_->scene.outputs.vtk) write_frame_vtk(join_path(dir_, std::string(name) + ".vtk"), f);
}

void FrameWriter::observe(const Frame& f) {
  if (f.time_s < next_ - 1e-12) return;
  write(f);
  while (next_ <= f.time_s + 1e-12) next_ += every_;
}

void FrameWriter::finish(nlohmann::json& j, bool) { j["frames_written"] = written_; }

}  // namespace millsim
