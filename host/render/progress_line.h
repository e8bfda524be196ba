// The progress line of a render on stderr: "rendering  42%, 3.1 s, about 4.2 s left". The percentage is of the
// expected work, not of rows: a pilot's per-row kernel time when there is one (app/pilot.h), else rays (primary +
// shadow), the rows still to come extrapolated from the rays per row measured so far. On a terminal
// it is one line rewritten in place, shown once the render has taken a second; `always` prints it from the first
// band on, one line per band, also into a pipe or file.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace phongcl {

class ProgressLine {
 public:
  // Rows [first_row, first_row + rows) of the image will be rendered; row_work is indexed by image row (may be
  // empty); width_fraction is the share of each row rendered (a crop window's width / the image width).
  ProgressLine(bool on_terminal, bool always, std::string label, const std::vector<double>& row_work,
               std::size_t first_row, std::size_t rows, double width_fraction);
  ~ProgressLine();  // clears the terminal line
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  // After the rows up to row_end (exclusive) are done, `rays` having been traced in all, `elapsed` seconds in.
  void update(std::size_t row_end, double rays, double elapsed);

 private:
  std::string label_;
  const std::vector<double>& row_work_;
  bool tty_ = false, enabled_ = false, always_ = false, shown_ = false;
  std::size_t first_ = 0, rows_ = 0;
  double total_estimate_ = 0, width_fraction_ = 1;
};

}  // namespace phongcl
