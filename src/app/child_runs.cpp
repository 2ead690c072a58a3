#include "app/child_runs.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <thread>

#include "util/error.h"

namespace millsim::app {

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

void run_children(std::vector<ChildRun>& runs, int jobs, bool quiet) {
  char exe[4096] = {0};
  if (readlink("/proc/self/exe", exe, sizeof exe - 1) <= 0) throw RunError("cannot find the millsim executable (/proc/self/exe)");
  std::atomic<size_t> next{0};
  std::mutex io;
  auto worker = [&]() {
    for (size_t i; (i = next++) < runs.size();) {
      ChildRun& j = runs[i];
      std::string cmd = shell_quote(exe) + " run " + shell_quote(j.scene_path) + " --quiet --out " + shell_quote(j.out_dir);
      for (const auto& s : j.sets) cmd += " --set " + shell_quote(s);
      cmd += " > " + shell_quote(j.out_dir + ".log") + " 2>&1";
      if (!quiet) {
        std::lock_guard<std::mutex> lock(io);
        std::cerr << "  run " << j.name << " ..." << std::endl;
      }
      const auto s0 = std::chrono::steady_clock::now();
      const int st = std::system(cmd.c_str());
      j.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count();
      j.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
      if (quiet) continue;
      std::lock_guard<std::mutex> lock(io);
      std::cerr << "  " << j.name << " finished in " << int(j.wall_s) << " s"
                << (j.status ? " (exit status " + std::to_string(j.status) + ", see " + j.out_dir + ".log)" : "") << std::endl;
    }
  };
  std::vector<std::thread> pool;
  for (int k = 0; k < std::max(1, std::min<int>(jobs, int(runs.size()))); ++k) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
}

}  // namespace millsim::app
