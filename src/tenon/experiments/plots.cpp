#include "tenon/experiments/plots.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "tenon/core/error.h"

namespace tenon::experiments {
namespace {

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path);
  if (!out) throw IoError("cannot write " + path.string());
  out << text;
}

// Shell-quotes a path for the gnuplot command line.
std::string quoted(const std::string& text) {
  std::string result = "'";
  for (char c : text) {
    if (c == '\'')
      result += "'\\''";
    else
      result += c;
  }
  return result + "'";
}

bool run_gnuplot(const std::filesystem::path& script, std::string& error) {
  const std::string command = "gnuplot " + quoted(script.string()) + " 2>&1";
  const int status = std::system(command.c_str());
  if (status != 0) {
    error = "gnuplot failed on " + script.string() + " (exit status " + std::to_string(status) +
            "); is gnuplot installed?";
    return false;
  }
  return true;
}

// Time at which a run first had at most `regrasps` regrasps; < 0 if it never did.
double time_to_reach(const RunRecord& run, int regrasps) {
  for (const auto& point : run.improvements) {
    if (point.regrasps <= regrasps) return point.seconds;
  }
  return -1.0;
}

std::vector<const RunRecord*> anytime_runs(const std::vector<RunRecord>& runs,
                                           const std::string& instance) {
  std::vector<const RunRecord*> selected;
  for (const auto& run : runs) {
    if (run.instance == instance && planners::is_anytime_planner(run.planner) &&
        !run.improvements.empty()) {
      selected.push_back(&run);
    }
  }
  return selected;
}

const char* kSeriesColours[] = {"#d62728", "#2ca02c", "#1f77b4", "#ff7f0e", "#9467bd"};

}  // namespace

std::vector<RegraspSeries> regrasp_series(const std::vector<RunRecord>& runs,
                                          const std::string& instance) {
  std::map<int, std::vector<const RunRecord*>> by_final;
  for (const RunRecord* run : anytime_runs(runs, instance))
    by_final[run->final_regrasps].push_back(run);
  std::vector<RegraspSeries> series;
  for (const auto& [final_regrasps, members] : by_final) {
    RegraspSeries entry{final_regrasps, static_cast<int>(members.size()), {}};
    int top = 0;
    for (const RunRecord* run : members) top = std::max(top, run->improvements.front().regrasps);
    for (int level = top; level >= final_regrasps; --level) {
      std::vector<double> times;
      for (const RunRecord* run : members) {
        const double t = time_to_reach(*run, level);
        if (t >= 0) times.push_back(t);
      }
      if (times.empty()) continue;
      double mean = 0.0;
      for (double t : times) mean += t;
      mean /= static_cast<double>(times.size());
      double variance = 0.0;
      for (double t : times) variance += (t - mean) * (t - mean);
      variance /= static_cast<double>(times.size());
      entry.levels.push_back({level, static_cast<int>(times.size()), mean, std::sqrt(variance)});
    }
    series.push_back(std::move(entry));
  }
  return series;
}

bool plot_regrasps(const std::vector<RunRecord>& runs, const std::string& instance,
                   const std::string& folder, const std::string& stem, std::string& error) {
  const std::filesystem::path dir(folder);
  std::filesystem::create_directories(dir);
  const auto series = regrasp_series(runs, instance);
  std::ostringstream data;
  data << "# " << instance << ": mean seconds to reach each regrasp count, by final regrasps\n";
  for (const auto& s : series) {
    data << "# final " << s.final_regrasps << " regrasps (" << s.runs << " runs)\n";
    data << "# mean_s regrasps stddev_s runs\n";
    for (const auto& level : s.levels) {
      data << level.mean_seconds << ' ' << level.regrasps << ' ' << level.stddev_seconds << ' '
           << level.runs << "\n";
    }
    data << "\n\n";
  }
  write_text(dir / (stem + ".dat"), data.str());

  int total = 0;
  int top = 1;
  for (const auto& s : series) {
    total += s.runs;
    for (const auto& level : s.levels) top = std::max(top, level.regrasps);
  }
  std::ostringstream script;
  script << "set terminal pngcairo size 900,600 font 'Sans,12'\n"
         << "set output " << quoted((dir / (stem + ".png")).string()) << "\n"
         << "set title '" << instance << ": time to plans with fewer regrasps (" << total
         << " runs; bars: one standard deviation)'\n"
         << "set xlabel 'planning time (s, domains excluded)'\n"
         << "set ylabel 'regrasps in the best plan'\n"
         << "set yrange [-0.5:" << top + 0.5 << "]\n"
         << "set ytics 1\n"
         << "set xrange [0:*]\n"
         << "set grid\n"
         << "set key top right box opaque\n";
  script << "plot ";
  for (std::size_t i = 0; i < series.size(); ++i) {
    if (i > 0) script << ", \\\n     ";
    script << quoted((dir / (stem + ".dat")).string()) << " index " << i
           << " using 1:2:3 with xerrorbars pt 7 ps 1.3 lw 1.5 lc rgb '" << kSeriesColours[i % 5]
           << "' title '" << series[i].runs << (series[i].runs == 1 ? " run" : " runs")
           << " ending with " << series[i].final_regrasps
           << (series[i].final_regrasps == 1 ? " regrasp'" : " regrasps'");
  }
  if (series.empty()) script << "NaN notitle";
  script << "\n";
  write_text(dir / (stem + ".gp"), script.str());
  return run_gnuplot(dir / (stem + ".gp"), error);
}

bool plot_transfers(const std::vector<RunRecord>& runs, const std::string& instance,
                    const std::string& folder, const std::string& stem, std::string& error) {
  const std::filesystem::path dir(folder);
  std::filesystem::create_directories(dir);
  const auto selected = anytime_runs(runs, instance);
  std::ostringstream data;
  int potential = 0;
  double limit = 0.0;
  double longest = 0.0;
  for (const RunRecord* run : selected) {
    potential = std::max(potential, run->potential_transfers);
    limit = std::max(limit, run->time_limit);
    longest = std::max(longest, run->planner_seconds);
    data << "# seed " << run->seed << ": seconds transfers_solved\n";
    for (const auto& point : run->improvements) {
      data << point.seconds << ' ' << run->potential_transfers - point.regrasps << "\n";
    }
    // Hold the last value to the end of the run so each step line spans the whole run.
    data << run->planner_seconds << ' ' << run->transfers_solved << "\n\n\n";
  }
  write_text(dir / (stem + ".dat"), data.str());

  std::ostringstream script;
  script << "set terminal pngcairo size 900,600 font 'Sans,12'\n"
         << "set output " << quoted((dir / (stem + ".png")).string()) << "\n"
         << "set title '" << instance << ": transfers solved over time (" << selected.size()
         << " runs, limit " << limit << " s)'\n"
         << "set xlabel 'planning time (s, domains excluded)'\n"
         << "set ylabel 'transfers solved'\n"
         << "set yrange [0:" << potential + 1 << "]\n"
         << "set xrange [0:" << (longest > 0 ? 1.05 * longest : 1.0) << "]\n"
         << "set grid\n"
         << "set key bottom right box opaque\n"
         << "set arrow from graph 0, first " << potential << " to graph 1, first " << potential
         << " nohead dt 2 lc rgb '#555555'\n"
         << "set label 'potential: " << potential << "' at graph 0.02, first " << potential
         << " offset 0,0.6\n";
  script << "plot ";
  for (std::size_t i = 0; i < selected.size(); ++i) {
    if (i > 0) script << ", \\\n     ";
    script << quoted((dir / (stem + ".dat")).string()) << " index " << i
           << " using 1:2 with steps lw 1.5 " << (i == 0 ? "title 'one line per seed'" : "notitle");
  }
  if (selected.empty()) script << "NaN notitle";
  script << "\n";
  write_text(dir / (stem + ".gp"), script.str());
  return run_gnuplot(dir / (stem + ".gp"), error);
}

}  // namespace tenon::experiments
