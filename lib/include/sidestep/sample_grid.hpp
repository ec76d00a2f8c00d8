// The N-sample time grid t_k = k T / (N - 1) of docs/algorithm.md section 6.
#pragma once

namespace sidestep {

template <typename Scalar>
struct SampleGrid {
  int samples = 0;
  Scalar duration = Scalar(0);

  Scalar time(int k) const { return duration * Scalar(k) / Scalar(samples - 1); }
  Scalar step() const { return duration / Scalar(samples - 1); }

  // First sample strictly after t (samples if none).
  int first_after(Scalar t) const {
    int k = static_cast<int>(t / step());
    if (k < 0) k = 0;
    while (k < samples && !(time(k) > t)) ++k;
    while (k > 0 && time(k - 1) > t) --k;
    return k;
  }
  // Last sample strictly before t (-1 if none).
  int last_before(Scalar t) const {
    int k = first_after(t);
    while (k > 0 && !(time(k - 1) < t)) --k;
    return k - 1;
  }
};

}  // namespace sidestep
