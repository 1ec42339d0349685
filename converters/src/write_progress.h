#pragma once
// Progress of a writer, by values written. Private to dfnkit::converters.

#include <algorithm>
#include <cstdint>
#include <functional>

namespace dfn::io::detail {

// Progress by values written, reported every 2 %.
class Progress {
 public:
  Progress(std::uint64_t total_units, const std::function<void(double)>& callback)
      : total_(std::max<std::uint64_t>(total_units, 1)), callback_(callback) {
    step_ = std::max<std::uint64_t>(total_ / 50, 1);
    next_ = step_;
  }

  void advance(std::uint64_t units) {
    done_ += units;
    if (callback_ && done_ >= next_) {
      callback_(std::min(1.0, double(done_) / double(total_)));
      next_ = (done_ / step_ + 1) * step_;
    }
  }
  void finish() {
    if (callback_) callback_(1.0);
  }

 private:
  std::uint64_t total_, step_, next_, done_ = 0;
  const std::function<void(double)>& callback_;
};

}  // namespace dfn::io::detail
