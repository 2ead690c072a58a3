#include "app/child_runs.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <thread>

#include "scene/scene_size.h"
#include "util/error.h"

namespace millsim::app {

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

double child_run_cost(const Scene& s) { return estimate_scene_size(s).particles() * s.run.duration_s; }

bool run_children(std::vector<ChildRun>& runs, int jobs, bool quiet, bool restart) {
  char exe[4096] = {0};
  if (readlink("/proc/self/exe", exe, sizeof exe - 1) <= 0) throw RunError("cannot find the millsim executable (/proc/self/exe)");
  // Longest processing time first: with jobs < runs, the costliest runs share the cores from the start.
  std::vector<size_t> order(runs.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return runs[a].cost > runs[b].cost; });
  std::atomic<size_t> next{0};
  std::atomic<bool> interrupted{false};
  std::mutex io;
  auto worker = [&]() {
    for (size_t i; !interrupted && (i = next++) < runs.size();) {
      ChildRun& j = runs[order[i]];
      std::string why = "--restart";
      j.reuse = restart ? RunReuse::Start : run_reuse(j.out_dir, j.scene_toml, &why);
      if (j.reuse == RunReuse::Keep) {
        j.status = 0;
        j.wall_s = 0;
        if (!quiet) {
          std::lock_guard<std::mutex> lock(io);
          std::cerr << "  " << j.name << ": kept (" << why << ", " << j.out_dir << ")" << std::endl;
        }
        continue;
      }
      std::string cmd = shell_quote(exe) + " run ";
      if (j.reuse == RunReuse::Resume) {
        cmd += "--resume " + shell_quote(j.out_dir) + " --quiet";
      } else {
        std::error_code ec;
        std::filesystem::remove_all(j.out_dir, ec);  // no file of an earlier run may pass for this one's
        cmd += shell_quote(j.scene_path) + " --quiet --out " + shell_quote(j.out_dir);
        for (const auto& s : j.sets) cmd += " --set " + shell_quote(s);
      }
      cmd += (j.reuse == RunReuse::Resume ? " >> " : " > ") + shell_quote(j.out_dir + ".log") + " 2>&1";
      if (!quiet) {
        std::lock_guard<std::mutex> lock(io);
        std::cerr << "  run " << j.name << (j.reuse == RunReuse::Resume ? " (resumed: " + why + ")" : "") << " ..." << std::endl;
      }
      const auto s0 = std::chrono::steady_clock::now();
      const int st = std::system(cmd.c_str());
      j.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count();
      j.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
      if (j.status == kExitInterrupted || j.status == kExitTerminated || (WIFSIGNALED(st) && (WTERMSIG(st) == SIGINT || WTERMSIG(st) == SIGTERM)))
        interrupted = true;
      if (quiet) continue;
      std::lock_guard<std::mutex> lock(io);
      std::cerr << "  " << j.name << " finished in " << int(j.wall_s) << " s"
                << (j.status ? " (exit status " + std::to_string(j.status) + ", see " + j.out_dir + ".log)" : "") << std::endl;
    }
  };
  std::vector<std::thread> pool;
  for (int k = 0; k < std::max(1, std::min<int>(jobs, int(runs.size()))); ++k) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  return !interrupted;
}

}  // namespace millsim::app
