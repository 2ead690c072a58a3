// Hostile signals: SIGTERM, SIGINT and SIGKILL sent to a millsim process that has children (a sweep's
// `millsim run`, a bench row, a figure's gnuplot), or while a sweep settles its shared bed. Whatever the
// parent gets, no child goes on without it (util/process_launcher.h: one process group for the children, the
// signal forwarded to it, a child that dies with its parent), the parent waits for them and exits 128 +
// the signal saying how to continue; the launcher leaves no zombie on any exit path.
#include <doctest/doctest.h>

#include <dirent.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_helpers.h"
#include "util/error.h"
#include "util/process_launcher.h"

using namespace millsim;
using namespace millsim::test;
namespace fs = std::filesystem;

extern char** environ;

namespace {

const std::string kLab = std::string(MILLSIM_SCENES_DIR) + "/lab/lab_mill.toml";
/// A lab-mill DEM run that settles briefly and then turns for a long time (it is always stopped).
const std::string kLong = " --engine dem --set run.settle_s=0.02 --set run.startup_s=0 --set run.spinup_s=0 --set run.duration_s=600";

using Clock = std::chrono::steady_clock;

/// Waits up to `limit_s` for `ok`, polling every 20 ms; returns whether it came true.
bool wait_for(const std::function<bool()>& ok, double limit_s) {
  const auto end = Clock::now() + std::chrono::duration<double>(limit_s);
  while (!ok()) {
    if (Clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

/// A process of this test: `sh -c 'exec CMD'` with its output into `log`.
pid_t start_shell(const std::string& cmd, const std::string& log) {
  const std::string line = "exec " + cmd + " > '" + log + "' 2>&1";
  std::vector<char*> argv = {const_cast<char*>("sh"), const_cast<char*>("-c"), const_cast<char*>(line.c_str()), nullptr};
  pid_t pid = -1;
  REQUIRE(posix_spawnp(&pid, "sh", nullptr, nullptr, argv.data(), environ) == 0);
  return pid;
}

/// Whether `pid` is a live process (a zombie is not).
bool alive(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string stat;
  if (!std::getline(f, stat)) return false;
  const size_t p = stat.rfind(')');
  return p != std::string::npos && p + 2 < stat.size() && stat[p + 2] != 'Z';
}

/// The processes whose parent is `parent` (from /proc/PID/stat).
std::vector<pid_t> children_of(pid_t parent) {
  std::vector<pid_t> out;
  DIR* d = opendir("/proc");
  if (!d) return out;
  while (dirent* e = readdir(d)) {
    const pid_t pid = std::atoi(e->d_name);
    if (pid <= 0) continue;
    std::ifstream f(std::string("/proc/") + e->d_name + "/stat");
    std::string stat;
    if (!std::getline(f, stat)) continue;
    const size_t p = stat.rfind(')');
    if (p == std::string::npos) continue;
    std::istringstream rest(stat.substr(p + 2));
    char state = 0;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid == parent && state != 'Z') out.push_back(pid);
  }
  closedir(d);
  return out;
}

/// The exit status of `pid` as a shell gives it (128 + the signal that killed it), waiting at most
/// `limit_s`; -1 when it is still running then.
int wait_status(pid_t pid, double limit_s) {
  int st = 0;
  const bool ended = wait_for([&] { return waitpid(pid, &st, WNOHANG) == pid; }, limit_s);
  if (!ended) return -1;
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

/// Kills what the test started and what is left of it (by the PIDs it found), and reaps `pid`.
void kill_left(pid_t pid, const std::vector<pid_t>& others) {
  for (pid_t o : others)
    if (alive(o)) kill(o, SIGKILL);
  if (alive(pid)) {
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
  }
  waitpid(pid, nullptr, WNOHANG);
}

/// The end of a case that ran a command into `dir` with its output in dir + ".out": whatever is left of it
/// killed and reaped, both removed.
void clean_up(pid_t pid, const std::vector<pid_t>& others, const std::string& dir) {
  kill_left(pid, others);
  fs::remove_all(dir);
  fs::remove(dir + ".out");
}

/// The zombie children of this process (ended, not reaped).
std::vector<pid_t> zombies() {
  std::vector<pid_t> out;
  DIR* d = opendir("/proc");
  if (!d) return out;
  while (dirent* e = readdir(d)) {
    const pid_t pid = std::atoi(e->d_name);
    if (pid <= 0) continue;
    std::ifstream f(std::string("/proc/") + e->d_name + "/stat");
    std::string stat;
    if (!std::getline(f, stat) || stat.rfind(')') == std::string::npos) continue;
    std::istringstream rest(stat.substr(stat.rfind(')') + 2));
    char state = 0;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid == getpid() && state == 'Z') out.push_back(pid);
  }
  closedir(d);
  return out;
}

/// The second word of `pid`'s command line (a millsim command: "run", "bench"), "" when it has none.
std::string command_of(pid_t pid) {
  const std::string cmdline = slurp("/proc/" + std::to_string(pid) + "/cmdline");
  const size_t a = cmdline.find('\0');
  if (a == std::string::npos) return "";
  const size_t b = cmdline.find('\0', a + 1);
  return cmdline.substr(a + 1, b == std::string::npos ? std::string::npos : b - a - 1);
}

/// The first child of `parent` running millsim `command` (waiting at most `limit_s`), or 0.
pid_t first_child(pid_t parent, const std::string& command, double limit_s) {
  pid_t c = 0;
  wait_for(
      [&] {
        for (pid_t k : children_of(parent))
          if (command_of(k) == command) c = k;
        return c != 0;
      },
      limit_s);
  return c;
}

/// A study of one lab-mill scene into `dir`, whose run lasts until it is stopped.
pid_t start_study(const std::string& dir) {
  return start_shell(std::string(MILLSIM_BINARY) + " study " + kLab + " --jobs 1 --quiet --out " + dir + kLong, dir + ".out");
}

}  // namespace

TEST_SUITE("hostile") {
  TEST_CASE("signals: SIGTERM to a study stops its running child too; the study waits, exits 143, and the run is resumable, not failed") {
    const std::string dir = temp_dir("sig_study_term");
    const pid_t study = start_study(dir);
    const pid_t child = first_child(study, "run", 20);
    REQUIRE(child != 0);
    REQUIRE(wait_for([&] { return fs::exists(dir + "/runs/lab_mill.log"); }, 10));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the child is stepping
    const auto t0 = Clock::now();
    kill(study, SIGTERM);
    const int status = wait_status(study, 15);
    const bool child_left = alive(child);
    INFO(slurp(dir + ".out"));
    CHECK(status == 143);
    CHECK_FALSE(child_left);  // it does not go on to finish into runs/
    CHECK(std::chrono::duration<double>(Clock::now() - t0).count() < 10);
    kill_left(study, {child});
    // The child stopped with a checkpoint, marked interrupted: not a failure, and the same command resumes it.
    CHECK(fs::exists(dir + "/runs/lab_mill/checkpoint.msc"));
    const std::string summary = slurp(dir + "/runs/lab_mill/summary.json");
    CHECK(summary.find("\"interrupted\": true") != std::string::npos);
    CHECK(summary.find("\"failed\": true") == std::string::npos);
    const std::string out = slurp(dir + ".out");
    CHECK(out.find("interrupted") != std::string::npos);
    CHECK(out.find("resumes") != std::string::npos);
    fs::remove_all(dir);
    fs::remove(dir + ".out");
  }

  TEST_CASE("signals: SIGKILL to a study does not leave its child running") {
    const std::string dir = temp_dir("sig_study_kill");
    const pid_t study = start_study(dir);
    const pid_t child = first_child(study, "run", 20);
    REQUIRE(child != 0);
    REQUIRE(wait_for([&] { return fs::exists(dir + "/runs/lab_mill.log"); }, 10));
    kill(study, SIGKILL);
    CHECK(wait_status(study, 5) == 128 + SIGKILL);
    // The orphan is told to stop (SIGTERM): it writes its checkpoint and ends within seconds.
    CHECK(wait_for([&] { return !alive(child); }, 10));
    clean_up(study, {child}, dir);
  }

  TEST_CASE("signals: SIGTERM or SIGINT to convergence while it settles the shared bed exits 143 or 130 and says how to continue") {
    for (const int sig : {SIGTERM, SIGINT}) {
      CAPTURE(sig);
      const std::string dir = temp_dir("sig_conv_bed_" + std::to_string(sig));
      // A settling of 60 simulated seconds: the signal comes while the bed settles, before any run.
      const pid_t conv = start_shell(std::string(MILLSIM_BINARY) + " convergence " + kLab + " --engine dem --quick --quiet --out " + dir +
                                         " --set run.settle_s=60 --set run.startup_s=0 --set run.spinup_s=0 --set run.duration_s=0.02",
                                     dir + ".out");
      REQUIRE(wait_for([&] { return fs::exists(dir + "/beds"); }, 20));
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
      kill(conv, sig);
      const int status = wait_status(conv, 15);
      const std::string out = slurp(dir + ".out");
      INFO(out);
      CHECK(status == 128 + sig);
      CHECK(out.find("interrupted") != std::string::npos);
      CHECK(out.find("same command") != std::string::npos);
      CHECK(out.find("run failed") == std::string::npos);
      CHECK_FALSE(fs::exists(dir + "/runs/dem_default_0.000000/summary.json"));  // no run started
      clean_up(conv, {}, dir);
    }
  }

  TEST_CASE("signals: SIGTERM to a study while it settles its shared bed exits 143 and leaves no temporary file; the same command then runs") {
    const std::string dir = temp_dir("sig_study_bed");
    const std::string cmd = std::string(MILLSIM_BINARY) + " study " + kLab + " --engine dem --jobs 1 --quiet --out " + dir +
                            " --set run.startup_s=0 --set run.spinup_s=0 --set run.duration_s=0.02";
    // A settling of 60 simulated seconds: the signal comes while the study itself settles the bed.
    const pid_t study = start_shell(cmd + " --set run.settle_s=60", dir + ".out");
    REQUIRE(wait_for([&] { return fs::exists(dir + "/beds"); }, 20));
    std::this_thread::sleep_for(std::chrono::milliseconds(800));  // the bed's timeseries.csv is being written
    kill(study, SIGTERM);
    const int status = wait_status(study, 15);
    INFO(slurp(dir + ".out"));
    CHECK(status == 143);
    std::vector<std::string> left;
    for (const auto& e : fs::recursive_directory_iterator(dir))
      if (e.path().filename().string().find(".tmp.") != std::string::npos) left.push_back(e.path().string());
    CHECK_MESSAGE(left.empty(), "left: " << (left.empty() ? std::string() : left.front()));
    // The same command with a short settling: the study runs to its end, and no temporary is left either.
    const pid_t again = start_shell(cmd + " --set run.settle_s=0.02", dir + ".out2");
    CHECK(wait_status(again, 120) == 0);
    for (const auto& e : fs::recursive_directory_iterator(dir)) CHECK(e.path().filename().string().find(".tmp.") == std::string::npos);
    fs::remove(dir + ".out2");
    clean_up(study, {}, dir);
  }

  TEST_CASE("signals: SIGTERM to bench stops its row's child with it") {
    const std::string dir = temp_dir("sig_bench");
    const pid_t bench = start_shell(std::string(MILLSIM_BINARY) + " bench --engine dem --cases scale-1k --settle 300 --quiet --out " + dir, dir + ".out");
    const pid_t child = first_child(bench, "bench", 20);
    REQUIRE(child != 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    kill(bench, SIGTERM);
    const int status = wait_status(bench, 15);
    INFO(slurp(dir + ".out"));
    CHECK(status == 143);
    CHECK_FALSE(alive(child));
    clean_up(bench, {child}, dir);
  }

  TEST_CASE("signals: a figure's gnuplot does not outlive SIGTERM or SIGKILL to its run") {
    for (const int sig : {SIGTERM, SIGKILL}) {
      CAPTURE(sig);
      const std::string dir = temp_dir("sig_gnuplot_" + std::to_string(sig));
      fs::create_directories(dir + "/bin");
      {
        // A gnuplot that writes its PID and hangs.
        std::ofstream g(dir + "/bin/gnuplot");
        g << "#!/bin/sh\necho $$ > '" << dir << "/gnuplot.pid'\nexec sleep 60\n";
      }
      fs::permissions(dir + "/bin/gnuplot", fs::perms::owner_all);
      const pid_t run = start_shell("env PATH=" + dir + "/bin:$PATH " + std::string(MILLSIM_BINARY) + " run " + kLab +
                                        " --quiet --engine dem --set run.settle_s=0.02 --set run.startup_s=0 --set run.spinup_s=0 "
                                        "--set run.duration_s=0.02 --out " + dir + "/run",
                                    dir + ".out");
      REQUIRE(wait_for([&] { return !slurp(dir + "/gnuplot.pid").empty(); }, 30));
      const pid_t gp = std::atoi(slurp(dir + "/gnuplot.pid").c_str());
      REQUIRE(gp > 0);
      REQUIRE(wait_for([&] { return alive(gp); }, 5));
      kill(run, sig);
      const int status = wait_status(run, 10);
      INFO(slurp(dir + ".out"));
      CHECK(status == 128 + sig);
      CHECK(wait_for([&] { return !alive(gp); }, 5));
      clean_up(run, {gp}, dir);
    }
  }

  TEST_CASE("signals: the launcher's child does not outlive a parent that exits (status 2), aborts (an exception no one catches) or is killed") {
    const std::string dir = temp_dir("sig_parent_exit");
    fs::create_directories(dir);
    int k = 0;
    for (const std::string how : {"exit", "abort", "kill"}) {
      CAPTURE(how);
      const std::string pidfile = dir + "/child" + std::to_string(k) + ".pid";
      const std::string go = dir + "/go" + std::to_string(k++);  // the test has seen the child alive: the parent may end
      // The parent: this test forked, a launcher in a second thread running `sleep`, the first thread ending it.
      const pid_t parent = fork();
      REQUIRE(parent >= 0);
      if (parent == 0) {
        std::thread([&] {
          ProcessSpec s;
          s.argv = {"sh", "-c", "echo $$ > '" + pidfile + "'; exec sleep 60"};
          try {
            launch_process(s);
          } catch (...) {
          }
        }).detach();
        wait_for([&] { return !slurp(pidfile).empty(); }, 10);
        wait_for([&] { return fs::exists(go); }, 10);
        if (how == "exit") std::_Exit(kExitInput);
        if (how == "abort") {
          std::signal(SIGABRT, SIG_DFL);  // not the test framework's report of a crash
          std::abort();
        }
        pause();
        std::_Exit(0);
      }
      REQUIRE(wait_for([&] { return !slurp(pidfile).empty(); }, 10));
      const pid_t child = std::atoi(slurp(pidfile).c_str());
      REQUIRE(wait_for([&] { return alive(child); }, 5));
      if (how == "kill") kill(parent, SIGKILL);
      std::ofstream(go) << "go\n";
      CHECK(wait_status(parent, 10) != -1);
      CHECK(wait_for([&] { return !alive(child); }, 5));
      kill_left(parent, {child});
    }
    fs::remove_all(dir);
  }

  TEST_CASE("signals: the launcher leaves no zombie: a child that ran, one killed by a signal, one that could not start") {
    const std::vector<pid_t> before = zombies();
    ProcessSpec ok;
    ok.argv = {"true"};
    CHECK(launch_process(ok).exit_status == 0);
    ProcessSpec killed;
    killed.argv = {"sh", "-c", "kill -KILL $$"};
    CHECK(launch_process(killed).term_signal == SIGKILL);
    ProcessSpec missing;
    missing.argv = {"/nonexistent/millsim-no-such-program"};
    CHECK_THROWS_AS(launch_process(missing), RunError);
    CHECK(zombies() == before);
  }
}
