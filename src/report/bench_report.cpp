#include "report/bench_report.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "engine/drum_geometry.h"
#include "engine/liner_profile.h"
#include "io/stl_file.h"
#include "run/bench_liggghts.h"
#include "util/error.h"
#include "util/format.h"
#include "util/output.h"

namespace millsim {
namespace {

std::string machine_line() {
  std::string cpu = "unknown CPU";
  std::ifstream f("/proc/cpuinfo");
  for (std::string line; std::getline(f, line);)
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  return cpu + ", " + std::to_string(std::thread::hardware_concurrency()) + " hardware threads";
}

/// The parts of a DEM step, as the child's phase_share names them (DemPhaseTimes, and what the steps leave).
constexpr const char* kPhases[] = {"drift", "rebuild", "owner", "partner", "gather", "serial", "observers"};

/// A row's contacts per particle, ns per contact-step (wall time over steps x contacts, each pair counted at
/// both particles) and, for a DEM row, its phase shares, joined by sep; empty cells where the row has none
/// (LIGGGHTS rows).
/// The options a bench row may run with, as its JSON flags.
constexpr const char* kOptionFlags[] = {"vibration", "particle_fields", "stl_liner"};

/// The cost of an option a row ran with (its JSON flag `flag`: --vibration, --particle-fields): each such row's wall
/// time over its twin's without it (same case, engine, threads, policy and load); "" when no row has it.
std::string option_cost_markdown(const std::vector<nlohmann::json>& rows, const char* flag, const std::string& with, const std::string& heading) {
  std::ostringstream md;
  // The twin has every other option as the row has it.
  const auto same_options = [&](const nlohmann::json& a, const nlohmann::json& b) {
    for (const char* o : kOptionFlags)
      if (std::string(o) != flag && a.value(o, false) != b.value(o, false)) return false;
    return true;
  };
  for (const auto& j : rows) {
    if (!j.value(flag, false)) continue;
    for (const auto& p : rows)
      if (!p.value(flag, false) && same_options(p, j) && p["case"] == j["case"] && p["engine"] == j["engine"] && p["threads"] == j["threads"] &&
          p["thread_policy"] == j["thread_policy"] && p["load"] == j["load"])
        md << "- " << j["case"].get<std::string>() << ", " << j["engine"].get<std::string>() << " (" << j["threads"].get<int>() << " thr): " << with
           << " " << format_number("%.3f", j["wall_s_per_sim_s"].get<double>() / p["wall_s_per_sim_s"].get<double>()) << "x the wall time without\n";
  }
  const std::string lines = md.str();
  return lines.empty() ? "" : "\n" + heading + ", one invocation:\n\n" + lines;
}

std::string contact_cost_cells(const nlohmann::json& j, const std::string& sep) {
  std::vector<std::string> cells;
  const double cpp = j.value("contacts_per_particle", 0.0);
  cells.push_back(cpp > 0 ? format_number("%.3f", cpp) : "");
  const double contact_steps = double(j["steps"].get<long>()) * cpp * double(j["particles"].get<size_t>());
  cells.push_back(contact_steps > 0 ? format_number("%.1f", 1e9 * j["wall_s"].get<double>() / contact_steps) : "");
  for (const char* phase : kPhases)
    cells.push_back(j.contains("phase_share") ? format_number("%.3f", j["phase_share"][phase].get<double>()) : "");
  std::string out;
  for (size_t i = 0; i < cells.size(); ++i) out += (i ? sep : "") + cells[i];
  return out;
}

}  // namespace

std::string bench_markdown(const std::vector<nlohmann::json>& rows) {
  std::ostringstream md;
  md << "Machine: " << machine_line() << "; millsim " MILLSIM_VERSION " (" MILLSIM_BUILD_TYPE ")\n\n"
     << "| case | engine | load | particles | dt s | wall s per simulated s | particle-steps/s | peak memory MB | x LIGGGHTS 1 rank | x LIGGGHTS 2 "
        "ranks |\n"
     << "|---|---|---|---|---|---|---|---|---|---|\n";
  auto peer = [&](const nlohmann::json& j, int ranks) -> std::string {
    for (const auto& p : rows)
      if (p["engine"] == "liggghts" && p["case"] == j["case"] && p["load"] == j["load"] && p["threads"].get<int>() == ranks)
        return format_number("%.2f", p["wall_s_per_sim_s"].get<double>() / j["wall_s_per_sim_s"].get<double>());
    return "";
  };
  for (const auto& j : rows) {
    std::string engine = j["engine"].get<std::string>() + " (" + j["precision"].get<std::string>() + ", " + std::to_string(j["threads"].get<int>()) +
                         (j["engine"] == "liggghts" ? " ranks" : " thr");
    if (j["thread_policy"] != "-") engine += ", " + j["thread_policy"].get<std::string>();
    if (j.value("vibration", false)) engine += ", shell vibration";
    if (j.value("particle_fields", false)) engine += ", particle fields";
    engine += ")";
    md << "| " << j["case"].get<std::string>() << " | " << engine << " | " << j["load"].get<std::string>() << " | " << j["particles"].get<size_t>()
       << " | " << format_number("%.3g", j["dt_s"].get<double>()) << " | " << format_number("%.2f", j["wall_s_per_sim_s"].get<double>()) << " | "
       << format_number("%.3g", j["particle_steps_per_s"].get<double>()) << " | " << format_number("%.0f", j["peak_rss_MB"].get<double>()) << " | "
       << (j["engine"] == "liggghts" ? "" : peer(j, 1)) << " | " << (j["engine"] == "liggghts" ? "" : peer(j, 2)) << " |\n";
  }
  md << option_cost_markdown(rows, "vibration", "with the shell's vibration model",
                             "Shell vibration (`--vibration`, [outputs.vibration] defaults: 8 sensors, 1 kHz ceiling)");
  md << option_cost_markdown(rows, "particle_fields", "with the particle fields", "Particle fields (`--particle-fields`, outputs.particle_forces)");
  md << option_cost_markdown(rows, "stl_liner", "with the liner as a mesh",
                             "The liner as a triangle mesh (`--stl-liner`: the case's bars exported as STL, mill.liner.kind = \"stl\")");
  md << "\nx LIGGGHTS: the LIGGGHTS row's wall s per simulated s over this row's (> 1: faster than the peer), same case and load. "
        "LIGGGHTS is timed over its whole run (settling included, from its Loop time line), the engines over the last "
        "stretch at full speed.\n";
  // Where the time goes: per contact, and for the DEM part by part.
  md << "\n| case | engine | load | contacts per particle | ns per contact-step | drift | rebuild | owner | partner | gather | serial | observers |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& j : rows) {
    if (j["engine"] == "liggghts") continue;
    md << "| " << j["case"].get<std::string>() << " | " << j["engine"].get<std::string>() << " (" << j["threads"].get<int>() << " thr) | "
       << j["load"].get<std::string>() << " | " << contact_cost_cells(j, " | ") << " |\n";
  }
  md << "\nContacts per particle: the mean over every 16th step of the timed stretch, a pair counted at both of its particles and a "
        "wall contact once; ns per contact-step: the stretch's wall time over steps x particles x that mean. The DEM's parts "
        "(shares of the stretch's wall time, thread 0's clock, a pass ending at its closing barrier): drift = half kick, drift "
        "and list check; rebuild = list builds; owner = pair and wall forces, and each thread's list of wall contacts; partner = "
        "each particle's sums and the second half kick; gather = drum torque, deepest overlap and the frame's totals per "
        "block, the frame's copy in the charge's order and the threads' wall contacts into it (neither on the bench's "
        "steps: its observers read only the totals); "
        "serial = adding up the blocks; "
        "observers = the rest of the stretch (health monitor, power meter, charge motion).\n";
  return md.str();
}

std::string bench_csv(const std::vector<nlohmann::json>& rows) {
  std::ostringstream csv;
  // The machine and millsim's version are in bench.md's first line (no comment lines in a CSV).
  csv << "case,engine,precision,threads,thread_policy,load,particles,balls,coal,dt_s,steps,wall_s,cpu_s,wall_s_per_sim_s,particle_steps_per_s,"
         "peak_rss_MB,state_hash,contacts_per_particle,ns_per_contact_step";
  for (const char* phase : kPhases) csv << ",share_" << phase;
  csv << ",vibration,particle_fields,stl_liner\n";
  for (const auto& j : rows) {
    char line[512];
    std::snprintf(line, sizeof line, "%s,%s,%s,%d,%s,%s,%zu,%d,%d,%.6g,%ld,%.3f,%.3f,%.3f,%.4g,%.1f,%s", j["case"].get<std::string>().c_str(),
                  j["engine"].get<std::string>().c_str(), j["precision"].get<std::string>().c_str(), j["threads"].get<int>(),
                  j["thread_policy"].get<std::string>().c_str(), j["load"].get<std::string>().c_str(), j["particles"].get<size_t>(),
                  j["balls"].get<int>(), j["coal"].get<int>(), j["dt_s"].get<double>(), j["steps"].get<long>(), j["wall_s"].get<double>(),
                  j["cpu_s"].get<double>(), j["wall_s_per_sim_s"].get<double>(), j["particle_steps_per_s"].get<double>(),
                  j["peak_rss_MB"].get<double>(), j["state_hash"].get<std::string>().c_str());
    csv << line << "," << contact_cost_cells(j, ",");
    for (const char* o : kOptionFlags) csv << "," << (j.value(o, false) ? 1 : 0);
    csv << "\n";
  }
  return csv.str();
}

std::string bench_liner_path(const std::string& dir, const std::string& case_name) {
  return std::filesystem::absolute(join_path(join_path(dir, "liners"), case_name + ".stl")).string();
}

std::vector<BenchRow> plan_bench(const BenchRequest& q) {
  std::vector<BenchRow> plan;
  for (const auto& c : q.cases) {
    for (const auto& e : q.engines) {
      if (e == "bullet") {
        for (const auto& v : q.bullet_variants) plan.push_back({c, e, v[0], std::vector<std::string>(v.begin() + 1, v.end())});
        continue;
      }
      if (e != "dem") {
        plan.push_back({c, e, "", {}});
        continue;
      }
      for (const auto& v : q.dem_variants) plan.push_back({c, e, v[0], std::vector<std::string>(v.begin() + 1, v.end())});
    }
    if (q.stl_liner) {
      // Every engine row again with the case's liner read from its STL (written by run_bench before the rows run).
      const size_t n = plan.size();
      for (size_t k = 0; k < n; ++k) {
        if (plan[k].case_name != c || plan[k].engine == "liggghts") continue;
        BenchRow row = plan[k];
        row.variant += row.variant.empty() ? "STL liner" : ", STL liner";
        row.sets.insert(row.sets.end(), {"mill.liner.kind=stl", "mill.liner.stl_file=\"" + bench_liner_path(q.dir, c) + "\""});
        plan.push_back(row);
      }
    }
    if (q.liggghts)
      for (int ranks : {1, 2}) plan.push_back({c, "liggghts", std::to_string(ranks), {}});
  }
  return plan;
}

int run_bench(const BenchRequest& q, const ProcessFn& process) {
  check_bench_timing(q.timing);
  if (q.liggghts && !liggghts_available()) throw InputError("--liggghts: liggghts or mpirun is not on the PATH (Debian: liggghts, openmpi-bin)");
  const std::vector<BenchRow> plan = plan_bench(q);
  if (q.stl_liner) {
    // Each case's liner as the STL its --stl-liner rows read (millsim export liner's mesh).
    make_output_dir(q.dir);
    for (const auto& c : q.cases)
      for (const auto& bc : bench_cases())
        if (bc.name == c) {
          const Scene s = bench_case_scene(bc, q.resolve(bc.scene), "dem", q.timing, q.extra);
          make_output_dir(join_path(q.dir, "liners"));
          write_stl_binary(bench_liner_path(q.dir, c), c + " liner", liner_triangles(make_drum_geometry(s)));
        }
  }
  // Every row's scene is loaded and validated before the first child runs.
  for (const auto& row : plan)
    for (const auto& bc : bench_cases())
      if (bc.name == row.case_name) {
        std::vector<std::string> sets = row.sets;
        sets.insert(sets.end(), q.extra.begin(), q.extra.end());
        bench_case_scene(bc, q.resolve(bc.scene), row.engine == "bullet" ? "bullet" : "dem", q.timing, sets);
      }
  make_output_dir(q.dir);
  const std::string exe = self_executable();
  std::vector<nlohmann::json> rows;
  // The tables are rewritten (atomically) after every row, so a long bench that is stopped keeps the rows it finished.
  auto write_tables = [&]() {
    write_file_atomic(join_path(q.dir, "bench.csv"), bench_csv(rows));
    const std::string md = bench_markdown(rows);
    write_file_atomic(join_path(q.dir, "bench.md"), md);
    return md;
  };
  for (const auto& row : plan) {
    if (!q.quiet)
      std::cerr << "bench: " << row.case_name << " (" << row.engine << (row.variant.empty() ? "" : " " + row.variant) << (q.busy ? ", 1 core busy" : "")
                << ") ..." << std::flush;
    rows.push_back(launch_bench_row(process, exe, row, q.timing, q.extra, q.busy));
    if (!q.quiet) std::cerr << " " << rows.back()["wall_s_per_sim_s"].get<double>() << " wall s per simulated s" << std::endl;
    write_tables();
  }
  std::cout << write_tables();
  return 0;
}

}  // namespace millsim
