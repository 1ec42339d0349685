#pragma once
// The writers' parallel formatting: items cut into chunks of a fixed size, each chunk
// formatted into its own in-memory buffer (in parallel, on oneTBB), and the buffers written
// in chunk order, so the bytes are those of the sequential writer for any thread count.
// At most one wave of chunks is held at once. Private to dfnkit::converters.
#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cstddef>
#include <memory>
#include <vector>

#include "output_buffer.h"

namespace dfn::io::detail {

class ParallelFormat {
 public:
  /// Items per chunk (at most; fewer for short ranges, so that progress still comes in about
  /// 64 steps), and chunks per wave. The bytes do not depend on the chunks: they are joined.
  static constexpr std::size_t kMaxChunk = 1 << 14, kMinChunk = 256, kWave = 32;

  /// Formats items [first, last): format(buffer, begin, end) writes items [begin, end)
  /// into buffer; then `out` gets the buffers in order and done(items) is called after each.
  template <class Format, class Done>
  void run(OutputBuffer& out, std::size_t first, std::size_t last, Format&& format, Done&& done) {
    const std::size_t chunk = std::clamp<std::size_t>((last - first) / 64, kMinChunk, kMaxChunk);
    if (buffers_.empty())
      for (std::size_t k = 0; k < kWave; ++k) buffers_.push_back(std::make_unique<OutputBuffer>(std::size_t(1) << 16));
    for (std::size_t wave = first; wave < last; wave += chunk * kWave) {  // bounded: the items
      const std::size_t wave_end = std::min(last, wave + chunk * kWave);
      const std::size_t chunks = (wave_end - wave + chunk - 1) / chunk;
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, chunks, 1), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t k = r.begin(); k != r.end(); ++k) {
          OutputBuffer& b = *buffers_[k];
          b.clear();
          format(b, wave + k * chunk, std::min(wave_end, wave + (k + 1) * chunk));
        }
      });
      for (std::size_t k = 0; k < chunks; ++k) {
        out.bytes(buffers_[k]->data(), buffers_[k]->size());
        done(std::min(wave_end, wave + (k + 1) * chunk) - (wave + k * chunk));
      }
    }
  }

 private:
  std::vector<std::unique_ptr<OutputBuffer>> buffers_;
};

}  // namespace dfn::io::detail
