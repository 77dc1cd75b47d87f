#include "eval/sensitivity_summary.h"

#include <algorithm>
#include <cmath>

namespace ellitrack::eval {

std::vector<DofMedian> MedianSensitivity(const io::FrameTable& sensitivity) {
  std::vector<DofMedian> out;
  for (std::size_t c = 0; c < sensitivity.names.size(); ++c) {
    std::vector<double> values;
    for (const io::FrameRow& row : sensitivity.rows)
      if (c < row.values.size() && !std::isnan(row.values[c])) values.push_back(row.values[c]);
    if (values.empty()) continue;
    std::sort(values.begin(), values.end());
    const std::size_t n = values.size();
    const double median = n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
    out.push_back({sensitivity.names[c], median});
  }
  std::sort(out.begin(), out.end(), [](const DofMedian& a, const DofMedian& b) {
    return a.median != b.median ? a.median < b.median : a.name < b.name;
  });
  return out;
}

}  // namespace ellitrack::eval
