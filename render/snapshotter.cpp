#include "render/snapshotter.h"

#include <cmath>
#include <cstdio>

#include "util/error.h"
#include "util/output.h"

namespace millsim::render {

void Snapshotter::begin(const RunContext& ctx, const Frame& initial) {
  ctx_ = &ctx;
  if (ctx.out_dir.empty()) return;
  const SnapshotSpec& spec = ctx.scene.outputs.snapshots;
  if (!(spec.every_s > 0)) throw InputError("outputs.snapshots.every_s: must be > 0 s");
  options_ = options_from_scene(ctx.scene);
  // The renderer first: a missing OSMesa fails the run before any snapshot directory appears.
  renderer_ = std::make_unique<FrameRenderer>(spec.width_px, spec.height_px);
  dir_ = join_path(ctx.out_dir, "snapshots");
  make_output_dir(dir_, "snapshots directory");
  // The clock: multiples of every_s from the first one at or after the initial time.
  clock_ = SimClock::multiples(initial.time_s, spec.every_s);
  if (clock_.tick(initial.time_s)) write(initial);
}

void Snapshotter::write(const Frame& f) {
  RenderOptions o = options_;
  if (ctx_->scene.outputs.snapshots.caption) o.caption = caption_text(ctx_->scene, ctx_->engine.name, f.time_s);
  const Image im = renderer_->render(f, ctx_->geometry, o);
  char name[64];
  std::snprintf(name, sizeof name, "frame_%06d.png", written_);
  write_png(join_path(dir_, name), im);
  ++written_;
}

void Snapshotter::observe(const Frame& f) {
  if (renderer_ && clock_.tick(f.time_s)) write(f);
}

void Snapshotter::finish(Measurements& summary, bool) { summary.put_count("snapshots_written", written_); }

void Snapshotter::save(StateWriter& w) const {
  w.put("snapshots.clock", clock_);
  w.put("snapshots.written", written_);
}

void Snapshotter::resume(const RunContext& ctx, const Frame&, StateReader& r) {
  ctx_ = &ctx;
  if (!ctx.out_dir.empty()) {
    options_ = options_from_scene(ctx.scene);
    renderer_ = std::make_unique<FrameRenderer>(ctx.scene.outputs.snapshots.width_px, ctx.scene.outputs.snapshots.height_px);
    dir_ = join_path(ctx.out_dir, "snapshots");
    make_output_dir(dir_, "snapshots directory");
  }
  r.get("snapshots.clock", clock_);
  r.get("snapshots.written", written_);
}

}  // namespace millsim::render
