#include "observe/settled_bed_writer.h"

#include "io/frame_file.h"

namespace millsim {

void SettledBedWriter::begin(const RunContext& ctx, const Frame& initial) {
  ctx_ = &ctx;
  done_ = initial.time_s >= -0.5 * ctx.engine.dt_s;  // no settling in this run
}

void SettledBedWriter::observe(const Frame& f) {
  if (done_ || f.time_s < -0.5 * f.dt_s) return;
  write_frame_binary(join_path(ctx_->out_dir, "settled_bed.msf"), f, ctx_->engine.name, ctx_->scene.name, ctx_->scene.resolved_toml);
  done_ = true;
}

void SettledBedWriter::finish(Measurements&, bool) {}

void SettledBedWriter::save(StateWriter& w) const { w.put("settled_bed.done", done_); }

void SettledBedWriter::resume(const RunContext& ctx, const Frame&, StateReader& r) {
  ctx_ = &ctx;
  r.get("settled_bed.done", done_);
}

}  // namespace millsim
