#include "vtu_zlib.h"

#include <zlib.h>

#include <algorithm>
#include <climits>
#include <cstring>
#include <new>

#include "dfnkit/kernel/check.h"

namespace dfn::io::detail {

namespace {

// deflate's largest ratio (zlib's FAQ: 1032:1); a block that claims more cannot be real.
constexpr std::uint64_t kMaxZlibRatio = 1032;

std::uint64_t load_header_value(const unsigned char* p, std::size_t size, bool swap) {
  unsigned char b[8] = {};
  for (std::size_t i = 0; i < size; ++i) b[i] = swap ? p[size - 1 - i] : p[i];
  if (size == 4) {
    std::uint32_t v;
    std::memcpy(&v, b, 4);
    return v;
  }
  std::uint64_t v;
  std::memcpy(&v, b, 8);
  return v;
}

[[noreturn]] void fail(const ArrayPlace& place, const std::string& msg) {
  place.src.fail_byte(place.at, place.what + ": " + msg);
}

}  // namespace

// ----- writing

struct BlockCompressor::Stream {
  z_stream z{};
};

BlockCompressor::BlockCompressor(int level) : z_(std::make_unique<Stream>()) {
  if (deflateInit(&z_->z, level) != Z_OK) throw std::bad_alloc();
  pending_.reserve(kVtuBlockSize);
}

BlockCompressor::~BlockCompressor() { deflateEnd(&z_->z); }

void BlockCompressor::flush_block(const unsigned char* p, std::size_t n) {
  z_stream& z = z_->z;
  [[maybe_unused]] const int reset = deflateReset(&z);
  DFN_ASSERT(reset == Z_OK, "a deflate stream resets");
  const std::size_t old = out_.size();
  const std::size_t bound = std::size_t(deflateBound(&z, uLong(n)));
  out_.resize(old + bound);
  z.next_in = const_cast<Bytef*>(p);
  z.avail_in = uInt(n);
  z.next_out = out_.data() + old;
  z.avail_out = uInt(bound);
  [[maybe_unused]] const int r = deflate(&z, Z_FINISH);
  DFN_ASSERT(r == Z_STREAM_END, "deflate finishes a block within deflateBound");
  const std::size_t used = bound - z.avail_out;
  out_.resize(old + used);
  sizes_.push_back(used);
}

void BlockCompressor::add(const unsigned char* p, std::size_t n) {
  total_ += n;
  // Fill the pending block first; whole blocks straight from the input.
  if (!pending_.empty()) {
    const std::size_t take = std::min(n, kVtuBlockSize - pending_.size());
    pending_.insert(pending_.end(), p, p + take);
    p += take;
    n -= take;
    if (pending_.size() < kVtuBlockSize) return;
    flush_block(pending_.data(), pending_.size());
    pending_.clear();
  }
  for (; n >= kVtuBlockSize; p += kVtuBlockSize, n -= kVtuBlockSize) flush_block(p, kVtuBlockSize);
  pending_.insert(pending_.end(), p, p + n);
}

void BlockCompressor::finish(std::vector<std::uint64_t>& header, std::vector<unsigned char>& blocks) {
  if (!pending_.empty()) flush_block(pending_.data(), pending_.size());
  header.clear();
  header.push_back(sizes_.size());
  header.push_back(kVtuBlockSize);
  header.push_back(total_ % kVtuBlockSize);  // 0: the last block is full (VTK's convention)
  header.insert(header.end(), sizes_.begin(), sizes_.end());
  blocks.swap(out_);
  out_.clear();
  pending_.clear();
  sizes_.clear();
  total_ = 0;
}

// ----- reading

CompressedHeader read_compressed_header(ByteReader& in, std::size_t header_size, bool swap, std::uint64_t want,
                                        const ArrayPlace& place) {
  CompressedHeader h;
  const unsigned char* p = in.next(3 * header_size);
  h.blocks = load_header_value(p, header_size, swap);
  h.block_size = load_header_value(p + header_size, header_size, swap);
  const std::uint64_t last = load_header_value(p + 2 * header_size, header_size, swap);
  const std::string counts = "compressed header (" + std::to_string(h.blocks) + " blocks of " +
                             std::to_string(h.block_size) + " bytes, last " + std::to_string(last) + ")";
  // Each block needs a size in the header: the count is bounded by the data present.
  if (h.blocks > in.left_bound() / header_size)
    fail(place, counts + ": more blocks than the data left could describe (corrupt or truncated header)");
  if (h.blocks > 0 && h.block_size == 0) fail(place, counts + ": blocks of 0 bytes");
  if (last > h.block_size) fail(place, counts + ": the last block is larger than a block");
  if (h.blocks == 0) {
    if (want != 0) fail(place, counts + " holds no data, expected " + std::to_string(want) + " bytes");
    return h;
  }
  h.last_size = last == 0 ? h.block_size : last;
  // (blocks - 1) x block_size + last, compared with want without overflow.
  const bool fits = h.last_size <= want && h.blocks - 1 <= (want - h.last_size) / h.block_size;
  const std::uint64_t total = fits ? (h.blocks - 1) * h.block_size + h.last_size : 0;
  if (!fits || total != want)
    fail(place, counts + " inflates to " + (fits ? std::to_string(total) : std::string("more")) + " bytes, expected " +
                    std::to_string(want));
  h.sizes.resize(std::size_t(h.blocks));
  p = in.next(std::size_t(h.blocks) * header_size);
  for (std::size_t b = 0; b < h.sizes.size(); ++b) {
    const std::uint64_t c = load_header_value(p + b * header_size, header_size, swap);
    const std::uint64_t u = b + 1 == h.sizes.size() ? h.last_size : h.block_size;
    if (c > in.left_bound() || h.compressed_bytes > in.left_bound() - c)
      fail(place, "compressed blocks of " + std::to_string(h.compressed_bytes + c) +
                      "+ bytes run past the end of the data (truncated file?)");
    if (c == 0 || u / kMaxZlibRatio > c)
      fail(place, "compressed block " + std::to_string(b) + " of " + std::to_string(c) + " bytes cannot inflate to " +
                      std::to_string(u));
    h.sizes[b] = c;
    h.compressed_bytes += c;
  }
  return h;
}

void inflate_blocks(ByteReader& in, const CompressedHeader& h, unsigned char* dst, const ArrayPlace& place) {
  z_stream z{};
  if (inflateInit(&z) != Z_OK) throw std::bad_alloc();
  struct End {
    z_stream& z;
    ~End() { inflateEnd(&z); }
  } end{z};
  for (std::size_t b = 0; b < h.sizes.size(); ++b) {  // bounded: the blocks, checked against the data
    const std::uint64_t u = b + 1 == h.sizes.size() ? h.last_size : h.block_size;
    const std::uint64_t c = h.sizes[b];
    const unsigned char* p = in.next(std::size_t(c));
    [[maybe_unused]] const int reset = inflateReset(&z);
    DFN_ASSERT(reset == Z_OK, "an inflate stream resets");
    // zlib counts in uInt: a block beyond 4 GiB (no writer makes one) goes in slices.
    std::uint64_t in_left = c, out_left = u;
    z.next_in = const_cast<Bytef*>(p);
    z.next_out = dst;
    int r = Z_OK;
    for (;;) {  // bounded: each turn consumes input or fills output, or stops
      const uInt ai = uInt(std::min<std::uint64_t>(in_left, UINT_MAX)), ao = uInt(std::min<std::uint64_t>(out_left, UINT_MAX));
      z.avail_in = ai;
      z.avail_out = ao;
      r = inflate(&z, Z_FINISH);
      in_left -= ai - z.avail_in;
      out_left -= ao - z.avail_out;
      if (r == Z_STREAM_END || (r != Z_OK && r != Z_BUF_ERROR)) break;
      if ((ai == z.avail_in && ao == z.avail_out) || out_left == 0 || in_left == 0) break;
    }
    if (r != Z_STREAM_END || out_left != 0) {
      std::string why = r == Z_DATA_ERROR ? std::string("is not valid zlib data") + (z.msg ? std::string(" (") + z.msg + ")" : "")
                        : r == Z_STREAM_END ? "inflates to " + std::to_string(u - out_left) + " bytes, expected " + std::to_string(u)
                        : in_left == 0      ? "ends before its zlib stream does (truncated block)"
                                            : "inflates to more than " + std::to_string(u) + " bytes";
      fail(place, "compressed block " + std::to_string(b) + " of " + std::to_string(h.sizes.size()) + " " + why);
    }
    if (in_left != 0)
      fail(place, "compressed block " + std::to_string(b) + ": " + std::to_string(in_left) +
                      " bytes follow the end of its zlib stream");
    dst += u;
  }
}

}  // namespace dfn::io::detail
