// The motion that `ellitrack synth` renders: a pose CSV (io/result_csv.h:
// `frame,time,` the model's DoF names in metres / degrees, `score`, which is
// ignored), e.g. assets/motions/*.csv or an earlier pose.csv.
#pragma once

#include <string>
#include <vector>

#include "body/model.h"

namespace ellitrack::synth {

struct Motion {
  std::string file;
  std::vector<int> frames;          // the file's frame column
  std::vector<double> times;        // seconds
  std::vector<body::Pose> poses;    // metres / degrees, the model's DoF order
  double fps = 25.0;                // rows per second: (rows - 1) / (last time - first time), to 0.001 (whole when
                                    // every time fits it within 1 us); 25 for one row. Rows off the even spacing by
                                    // more than 15 % of a frame, or a rate below 1 frame/s (milliseconds for
                                    // seconds), are refused (LoadMotion).
};

// Throws InputError naming the file (and the column, e.g. "line 1: column
// 5" or "frame 3: l_knee_flexion") when the DoF columns are not the model's,
// a value is missing / NaN, the file has no rows, or the times do not
// increase.
Motion LoadMotion(const std::string& path, const body::BodyModel& model);

}  // namespace ellitrack::synth
