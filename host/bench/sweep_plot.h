// `phongcl sweep --plot FILE.png`: the sweep's points drawn by gnuplot (Debian's gnuplot-nox), log-log, in two
// panels: RMSE against light samples, one line per pattern with its fitted slope in the legend, and RMSE against
// render seconds with the Pareto front (the points no other point beats in both seconds and error).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "bench/sample_sweep.h"

namespace phongcl {

// The least-squares slope of log(rmse) against log(samples) over the points of one pattern with rmse > 0 (NaN
// with fewer than two such points). -1 is the 1/N of grid sampling on smooth integrands, -0.5 Monte Carlo's.
double fitted_slope(const std::vector<SweepPoint>& points, const std::string& sampling);

// Indices of the Pareto front over (median_seconds, rmse), ordered by seconds: a point is on it when no other
// point has both fewer seconds and a lower error (ties in both keep the first).
std::vector<std::size_t> pareto_front(const std::vector<SweepPoint>& points);

// Throws a UsageError naming the option when gnuplot is not on PATH, so that a sweep never runs for nothing.
void check_plot_tool();

// Writes the plot to `png` (through a temporary name: a failure leaves no file). `title`: the scene.
void write_sweep_plot(const std::vector<SweepPoint>& points, const std::filesystem::path& png,
                      const std::string& title);

}  // namespace phongcl
