// The sweep plot (bench/sweep_plot.h): data and script to a temporary folder, then gnuplot.
#include "bench/sweep_plot.h"

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <unistd.h>

#include "core/error.h"

namespace phongcl {
namespace {

namespace fs = std::filesystem;

bool on_path(const std::string& tool) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':'))
    if (!dir.empty() && ::access((fs::path(dir) / tool).c_str(), X_OK) == 0) return true;
  return false;
}

// gnuplot's string quoting: single quotes, a quote doubled.
std::string quoted(const std::string& s) {
  std::string o = "'";
  for (char c : s) o += (c == '\'') ? std::string("''") : std::string(1, c);
  return o + "'";
}

std::vector<std::string> patterns_of(const std::vector<SweepPoint>& pts) {
  std::vector<std::string> out;
  for (const auto& p : pts)
    if (std::find(out.begin(), out.end(), p.sampling) == out.end()) out.push_back(p.sampling);
  return out;
}

}  // namespace

double fitted_slope(const std::vector<SweepPoint>& pts, const std::string& sampling) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& p : pts) {
    if (p.sampling != sampling || !(p.error.rmse > 0) || p.samples_requested == 0) continue;
    const double x = std::log(static_cast<double>(p.samples_requested)), y = std::log(p.error.rmse);
    n += 1;
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double d = n * sxx - sx * sx;
  if (n < 2 || !(d > 0)) return std::numeric_limits<double>::quiet_NaN();
  return (n * sxy - sx * sy) / d;
}

std::vector<std::size_t> pareto_front(const std::vector<SweepPoint>& pts) {
  std::vector<std::size_t> order(pts.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (pts[a].median_seconds != pts[b].median_seconds) return pts[a].median_seconds < pts[b].median_seconds;
    return pts[a].error.rmse < pts[b].error.rmse;
  });
  std::vector<std::size_t> front;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i : order)
    if (pts[i].error.rmse < best) {
      front.push_back(i);
      best = pts[i].error.rmse;
    }
  return front;
}

void check_plot_tool() {
  if (!on_path("gnuplot"))
    throw UsageError("--plot: needs gnuplot on PATH (Debian: apt-get install gnuplot-nox)");
}

void write_sweep_plot(const std::vector<SweepPoint>& pts, const fs::path& png, const std::string& title) {
  check_plot_tool();
  char templ[] = "/tmp/phongcl-plot-XXXXXX";
  if (!::mkdtemp(templ)) throw std::runtime_error("--plot: cannot create a temporary folder");
  const fs::path dir = templ;
  const std::vector<std::string> patterns = patterns_of(pts);
  // One data block per pattern (samples, seconds, rmse), then the Pareto front (seconds, rmse).
  {
    std::ofstream d(dir / "points.dat");
    d.precision(9);
    for (const auto& pat : patterns) {
      d << "# " << pat << "\n";
      for (const auto& p : pts)
        if (p.sampling == pat && p.error.rmse > 0)
          d << p.samples_requested << ' ' << p.median_seconds << ' ' << p.error.rmse << '\n';
      d << "\n\n";
    }
    d << "# pareto\n";
    for (std::size_t i : pareto_front(pts))
      if (pts[i].error.rmse > 0) d << pts[i].median_seconds << ' ' << pts[i].error.rmse << '\n';
  }
  fs::path tmp_png = png;
  tmp_png.replace_filename(png.filename().string().insert(0, 1, '.').append(".tmp.png"));
  {
    std::ofstream g(dir / "plot.gp");
    g << "set terminal pngcairo size 1400,600 font ',11'\n"
      << "set output " << quoted(tmp_png.string()) << "\n"
      << "set multiplot layout 1,2 title " << quoted("phongcl sweep: " + title) << "\n"
      << "set logscale xy\nset grid\nset key top right\nset format y '%.0e'\n";
    g << "set xlabel 'light samples per light'\nset ylabel 'RMSE against the reference'\n";
    g << "plot ";
    for (std::size_t k = 0; k < patterns.size(); ++k) {
      const double slope = fitted_slope(pts, patterns[k]);
      char label[128];
      if (patterns[k] == "adaptive")  // x is the mean of the samples it visited: no power law in the scene's count
        std::snprintf(label, sizeof label, "adaptive (x: mean samples traced)");
      else if (std::isnan(slope))
        std::snprintf(label, sizeof label, "%s", patterns[k].c_str());
      else
        std::snprintf(label, sizeof label, "%s (slope %.2f)", patterns[k].c_str(), slope);
      g << (k ? ", " : "") << quoted((dir / "points.dat").string()) << " index " << k
        << " using 1:3 with linespoints lw 2 title " << quoted(label);
    }
    g << "\nset xlabel 'render seconds (median)'\n";
    g << "plot ";
    for (std::size_t k = 0; k < patterns.size(); ++k)
      g << quoted((dir / "points.dat").string()) << " index " << k << " using 2:3 with points pt 7 ps 1.2 title "
        << quoted(patterns[k]) << ", ";
    g << quoted((dir / "points.dat").string()) << " index " << patterns.size()
      << " using 1:2 with steps lw 2 lc rgb 'black' title 'Pareto front'\n";
    g << "unset multiplot\n";
  }
  const std::string cmd = "gnuplot " + (dir / "plot.gp").string() + " 2>" + (dir / "gnuplot.log").string();
  const int rc = std::system(cmd.c_str());
  std::string log;
  {
    std::ifstream l(dir / "gnuplot.log");
    std::stringstream ss;
    ss << l.rdbuf();
    log = ss.str();
  }
  std::error_code ec;
  if (rc != 0 || !fs::exists(tmp_png)) {
    fs::remove(tmp_png, ec);
    fs::remove_all(dir, ec);
    throw std::runtime_error("--plot " + png.string() + ": gnuplot failed: " + log);
  }
  fs::rename(tmp_png, png);
  fs::remove_all(dir, ec);
}

}  // namespace phongcl
