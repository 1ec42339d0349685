#pragma once
// zlib-compressed DataArrays in VTK's block layout (vtkZLibDataCompressor, as VTK, ParaView
// and meshio write them): the array's bytes are cut into blocks of `block size` bytes, each
// deflated apart; a header of header_type integers comes first:
//
//   [number of blocks, block size, size of the last block, compressed size of each block]
//
// The last block's size is 0 when that block is full (VTK writes 0, meshio the full size;
// both are read). Raw appended data holds the header and then the blocks; base64 data
// (inline or appended) encodes the header and the blocks apart (VTK) or together.
// Private to dfnkit::converters.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "vtu_xml.h"

namespace dfn::io::detail {

// ----- writing

/// Deflates bytes as they come into blocks of kVtuBlockSize bytes; finish() gives the
/// header and the compressed blocks. The same input gives the same bytes.
class BlockCompressor {
 public:
  explicit BlockCompressor(int level);
  ~BlockCompressor();
  BlockCompressor(const BlockCompressor&) = delete;
  BlockCompressor& operator=(const BlockCompressor&) = delete;

  void add(const unsigned char* p, std::size_t n);
  /// The header values (as UInt64) and the blocks, then ready for the next array.
  void finish(std::vector<std::uint64_t>& header, std::vector<unsigned char>& blocks);

 private:
  void flush_block(const unsigned char* p, std::size_t n);

  struct Stream;
  std::unique_ptr<Stream> z_;
  std::vector<unsigned char> pending_;  // the current block, not yet full
  std::vector<std::uint64_t> sizes_;
  std::vector<unsigned char> out_;
  std::uint64_t total_ = 0;
};

/// VTK's default block size (vtkXMLWriter::BlockSize), which meshio uses too.
inline constexpr std::size_t kVtuBlockSize = std::size_t(1) << 15;

// ----- reading

/// Where a compressed array's bytes come from: raw in the mapped file, or decoded from base64.
class ByteReader {
 public:
  virtual ~ByteReader() = default;
  /// The next n bytes, valid until the next call; throws ParseError (truncated) when fewer are left.
  virtual const unsigned char* next(std::size_t n) = 0;
  /// At least as many bytes as are left.
  virtual std::uint64_t left_bound() const = 0;
};

/// A compressed array's header, checked.
struct CompressedHeader {
  std::uint64_t blocks = 0, block_size = 0, last_size = 0;  // last_size: the real one, never 0
  std::vector<std::uint64_t> sizes;                         // compressed size of each block
  std::uint64_t compressed_bytes = 0;                       // their sum
};

/// Where errors of one array are reported: the file, a byte offset, and what the array is.
struct ArrayPlace {
  const Source& src;
  std::size_t at;
  const std::string& what;
};

/// Reads and checks the header of a compressed array that must hold `want` bytes once
/// inflated: the counts fit the data present, the sizes add up to `want`, and no block
/// claims more than zlib's largest ratio, so that nothing is allocated for sizes a corrupt
/// file announces. `header_size` is 4 (UInt32) or 8 (UInt64).
CompressedHeader read_compressed_header(ByteReader& in, std::size_t header_size, bool swap, std::uint64_t want,
                                        const ArrayPlace& place);

/// Inflates the blocks that follow the header into dst (`want` bytes, as checked); each
/// block must inflate to exactly its size.
void inflate_blocks(ByteReader& in, const CompressedHeader& h, unsigned char* dst, const ArrayPlace& place);

}  // namespace dfn::io::detail
