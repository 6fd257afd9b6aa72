// A bounded histogram of values over a fixed range at a fixed resolution, for exact and
// deterministic quantiles of everything seen so far in constant memory (the lid closure's
// learned apertures and the lower lid's position).
#pragma once
#include <vector>

namespace gazeflow {

class ValueHistogram {
 public:
  // Values in [lo, hi], binned every `resolution`; outside values count at the ends.
  ValueHistogram(double lo, double hi, double resolution);

  void add(double v);  // non-finite values are ignored
  int total() const { return total_; }
  // The q-quantile (0..1) of the values seen, at the bin's value; NaN when empty.
  double quantile(double q) const;

 private:
  double lo_, resolution_;
  std::vector<int> counts_;
  int total_ = 0;
};

}  // namespace gazeflow
