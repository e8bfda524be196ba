// The work-weighted progress line (render/progress_line.h).
#include "render/progress_line.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace phongcl {

ProgressLine::ProgressLine(bool on_terminal, bool always, std::string label, const std::vector<double>& row_work,
                           std::size_t first_row, std::size_t rows, double width_fraction)
    : label_(std::move(label)),
      row_work_(row_work),
      tty_(isatty(STDERR_FILENO) != 0),
      always_(always),
      first_(first_row),
      rows_(rows),
      width_fraction_(width_fraction) {
  enabled_ = always || (on_terminal && tty_);
  for (std::size_t y = first_row; y < first_row + rows && y < row_work.size(); ++y)
    total_estimate_ += row_work[y] * width_fraction;
}

ProgressLine::~ProgressLine() {
  if (shown_ && tty_) std::fprintf(stderr, "\r%70s\r", "");
}

void ProgressLine::update(std::size_t row_end, double rays, double elapsed) {
  if (!enabled_) return;
  double fraction;
  if (total_estimate_ > 0) {
    double done = 0;  // the estimate of the rows done, so that the fraction grows as the estimate says
    for (std::size_t y = first_; y < row_end && y < row_work_.size(); ++y) done += row_work_[y];
    fraction = done * width_fraction_ / total_estimate_;
  } else {
    const double per_row = rays / std::max(1.0, static_cast<double>(row_end - first_));
    fraction = rays / std::max(1.0, rays + per_row * static_cast<double>(first_ + rows_ - row_end));
  }
  fraction = std::clamp(fraction, 0.0, 1.0);
  if (!always_ && elapsed < 1.0) return;  // a terminal gets no line for a short render
  const bool last = row_end >= first_ + rows_;
  char line[200];
  if (fraction > 0 && !last)
    std::snprintf(line, sizeof line, "%s %3d%%, %.1f s, about %.1f s left", label_.c_str(),
                  static_cast<int>(100.0 * fraction), elapsed, elapsed * (1.0 - fraction) / fraction);
  else
    std::snprintf(line, sizeof line, "%s %3d%%, %.1f s", label_.c_str(), static_cast<int>(100.0 * fraction), elapsed);
  if (tty_)
    std::fprintf(stderr, "\r%-70s", line);
  else
    std::fprintf(stderr, "%s\n", line);
  std::fflush(stderr);
  shown_ = true;
}

}  // namespace phongcl
