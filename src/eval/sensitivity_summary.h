// Which DoF the images determine least over a run: the median over frames
// of each column of a run's sensitivity.csv (track/sensitivity.h: score rise
// for a move of ±1 cm / ±1° of one DoF, in the tracker's score units).
#pragma once

#include <string>
#include <vector>

#include "io/frame_csv.h"

namespace ellitrack::eval {

struct DofMedian {
  std::string name;
  double median = 0.0;  // over the frames where the column has a value
};

// Median of every column with at least one value (NaN fields skipped),
// ascending by median (ties by name): the least determined DoF first.
std::vector<DofMedian> MedianSensitivity(const io::FrameTable& sensitivity);

}  // namespace ellitrack::eval
