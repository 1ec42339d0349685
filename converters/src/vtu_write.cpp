// VTK XML UnstructuredGrid (.vtu) writer (see vtu.h for what is written).
//
// Speed: arrays go out in chunks, straight from the mesh where its layout is VTK's (points,
// offsets, tags) and through a small scratch buffer otherwise; text and base64 are written
// into the output buffer (output_buffer.h) in place.

#include "dfnkit/io/vtu.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cstring>
#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "dfnkit/io/atomic_file.h"
#include "dfnkit/io/parse_error.h"
#include "dfnkit/kernel/check.h"
#include "dfnkit/kernel/error.h"
#include "base64.h"
#include "mesh_writable.h"
#include "output_buffer.h"
#include "vtu_common.h"
#include "vtu_zlib.h"
#include "write_progress.h"

namespace dfn::io {

namespace {

using namespace detail;
using dfn::kernel::InputError;

static_assert(sizeof(Point3) == 3 * sizeof(double), "Points are written straight from Mesh::nodes");
static_assert(sizeof(int) == 4, "cell_physical and cell_entity are written as Int32");

constexpr const char* kByteOrder =
    std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian";

// One DataArray to write: either contiguous native data or a function that fills a range.
struct OutArray {
  std::string name;
  Scalar type;
  int components;
  std::uint64_t values;  // scalar values (tuples times components)
  const void* direct = nullptr;
  std::function<void(std::size_t first, std::size_t count, void* out)> fill;
  std::uint64_t bytes() const { return values * std::uint64_t(info(type).size); }
};

constexpr std::size_t kChunk = std::size_t(1) << 14;  // values per chunk: 128 KiB of Int64, ~70 progress steps per million values

// Calls f(pointer to native bytes, count) for consecutive chunks of the array's values.
template <class F>
void for_each_chunk(const OutArray& a, std::vector<unsigned char>& scratch, F&& f) {
  const std::size_t size = std::size_t(info(a.type).size);
  for (std::uint64_t first = 0; first < a.values; first += kChunk) {
    const std::size_t count = std::size_t(std::min<std::uint64_t>(kChunk, a.values - first));
    const unsigned char* p;
    if (a.direct) {
      p = static_cast<const unsigned char*>(a.direct) + first * size;
    } else {
      a.fill(std::size_t(first), count, scratch.data());
      p = scratch.data();
    }
    f(p, count);
  }
}

template <class T>
char* format_value(char* p, char* end, const unsigned char* src) {
  T v;
  std::memcpy(&v, src, sizeof(T));
  std::to_chars_result r;
  if constexpr (sizeof(T) == 1)
    r = std::to_chars(p, end, int(v));
  else
    r = std::to_chars(p, end, v);  // shortest digits that read back exactly, for doubles
  DFN_ASSERT(r.ec == std::errc(), "the ASCII buffer is large enough for any value");
  return r.ptr;
}

// Values as text, twelve a line (a tuple a line for vectors), formatted in place.
void write_ascii_values(OutputBuffer& out, Progress& progress, const OutArray& a,
                        std::vector<unsigned char>& scratch) {
  const int per_line = a.components > 1 ? a.components : 12;
  std::uint64_t index = 0;
  for_each_chunk(a, scratch, [&](const unsigned char* p, std::size_t count) {
    const std::size_t room = count * 26 + 2;  // the longest value (a double) and a separator each
    char* o = out.room(room);
    char* end = o + room;
    const std::size_t size = std::size_t(info(a.type).size);
    for (std::size_t i = 0; i < count; ++i, ++index) {
      const unsigned char* v = p + i * size;
      switch (a.type) {
        case Scalar::Int8: o = format_value<std::int8_t>(o, end, v); break;
        case Scalar::UInt8: o = format_value<std::uint8_t>(o, end, v); break;
        case Scalar::Int16: o = format_value<std::int16_t>(o, end, v); break;
        case Scalar::UInt16: o = format_value<std::uint16_t>(o, end, v); break;
        case Scalar::Int32: o = format_value<std::int32_t>(o, end, v); break;
        case Scalar::UInt32: o = format_value<std::uint32_t>(o, end, v); break;
        case Scalar::Int64: o = format_value<std::int64_t>(o, end, v); break;
        case Scalar::UInt64: o = format_value<std::uint64_t>(o, end, v); break;
        case Scalar::Float32: o = format_value<float>(o, end, v); break;
        case Scalar::Float64: o = format_value<double>(o, end, v); break;
      }
      *o++ = (index + 1) % std::uint64_t(per_line) == 0 ? '\n' : ' ';
    }
    out.done(o);
    progress.advance(count);
  });
}

// XML attribute text: the five markup characters and the whitespace that attribute-value
// normalisation would otherwise turn into spaces are written as references.
std::string xml_escape(const std::string& s) {
  std::string out;
  for (char ch : s) {
    const unsigned char c = static_cast<unsigned char>(ch);
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      case '\t': out += "&#9;"; break;
      case '\n': out += "&#10;"; break;
      case '\r': out += "&#13;"; break;
      default:
        if (c < 0x20)
          throw InputError("physical group name " + quoted(s) +
                           " contains a control character, which a .vtu (XML) cannot hold");
        out += ch;
    }
  }
  return out;
}

// The checks of every writer, then what a .vtu cannot hold.
void check_vtu_writable(const Mesh& m) {
  constexpr const char* kFormat = ".vtu";
  check_writable(m, kFormat);
  for (std::size_t i = 0; i < m.node_count(); ++i)
    if (!dfn::kernel::is_finite(m.nodes[i]))
      reject_unwritable(kFormat, "node " + std::to_string(i) + " has a non-finite coordinate");
  for (const PhysicalGroup& g : m.physical_groups)
    if (g.dim < 0 || g.dim > 3)
      reject_unwritable(kFormat, "physical group " + quoted(g.name) + " has dimension " + std::to_string(g.dim));
}

void check_vtu_options(const VtuWriteOptions& o) {
  if (o.compression == VtuCompression::Zlib && o.encoding == VtuEncoding::Ascii)
    throw InputError("zlib compression applies to binary .vtu data (appended raw or base64), not to ASCII");
  if (o.compression_level < 1 || o.compression_level > 9)
    throw InputError("zlib compression level " + std::to_string(o.compression_level) + " is not in 1..9");
}

std::vector<OutArray> point_data_arrays(const Mesh& m) {
  std::vector<OutArray> a;
  if (!m.node_tags.empty()) a.push_back({"node_tag", Scalar::Int64, 1, m.node_tags.size(), m.node_tags.data(), {}});
  return a;
}

std::vector<OutArray> cell_data_arrays(const Mesh& m) {
  std::vector<OutArray> a;
  const std::uint64_t c = m.cell_count();
  OutArray coarse{"coarse_id", Scalar::Int64, 1, c, nullptr, {}};
  if (!m.cell_coarse_id.empty())
    coarse.direct = m.cell_coarse_id.data();
  else
    coarse.fill = [](std::size_t, std::size_t count, void* out) {
      std::fill_n(static_cast<std::int64_t*>(out), count, std::int64_t(-1));
    };
  a.push_back(std::move(coarse));
  a.push_back({"physical", Scalar::Int32, 1, c, m.cell_physical.data(), {}});
  a.push_back({"dim", Scalar::Int8, 1, c, nullptr, [&m](std::size_t first, std::size_t count, void* out) {
                 auto* o = static_cast<std::int8_t*>(out);
                 for (std::size_t i = 0; i < count; ++i) o[i] = std::int8_t(cell_dimension(m.cell_types[first + i]));
               }});
  a.push_back({"entity", Scalar::Int32, 1, c, m.cell_entity.data(), {}});
  if (!m.cell_tags.empty()) a.push_back({"element_tag", Scalar::Int64, 1, c, m.cell_tags.data(), {}});
  return a;
}

OutArray points_array(const Mesh& m) {
  return {"Points", Scalar::Float64, 3, 3 * std::uint64_t(m.node_count()), m.nodes.data(), {}};
}

std::vector<OutArray> cells_arrays(const Mesh& m) {
  std::vector<OutArray> a;
  const std::uint64_t c = m.cell_count();
  OutArray conn{"connectivity", Scalar::Int64, 1, m.cell_nodes.size(), m.cell_nodes.data(), {}};
  const bool has_prism = std::find(m.cell_types.begin(), m.cell_types.end(), CellType::Prism) != m.cell_types.end();
  if (has_prism) {
    conn.direct = nullptr;
    conn.fill = [&m](std::size_t first, std::size_t count, void* out) {
      auto* o = static_cast<std::int64_t*>(out);
      // The cell holding value `first`, then walk forward.
      std::size_t cell = std::size_t(std::upper_bound(m.cell_offsets.begin(), m.cell_offsets.end(), std::int64_t(first)) -
                                     m.cell_offsets.begin()) - 1;
      for (std::size_t i = 0; i < count; ++i) {
        const std::size_t v = first + i;
        while (std::int64_t(v) >= m.cell_offsets[cell + 1]) ++cell;
        const std::size_t local = v - std::size_t(m.cell_offsets[cell]);
        o[i] = m.cell_types[cell] == CellType::Prism
                   ? m.cell_nodes[std::size_t(m.cell_offsets[cell]) + std::size_t(kPrismVtk[local])]
                   : m.cell_nodes[v];
      }
    };
  }
  a.push_back(std::move(conn));
  a.push_back({"offsets", Scalar::Int64, 1, c, m.cell_offsets.data() + 1, {}});
  a.push_back({"types", Scalar::UInt8, 1, c, nullptr, [&m](std::size_t first, std::size_t count, void* out) {
                 auto* o = static_cast<std::uint8_t*>(out);
                 for (std::size_t i = 0; i < count; ++i) o[i] = std::uint8_t(vtk_type(m.cell_types[first + i]));
               }});
  return a;
}

class VtuWriter {
 public:
  VtuWriter(const Mesh& m, std::ostream& out, const VtuWriteOptions& opt) : m_(m), os_(out), opt_(opt) {}

  void run() {
    check_vtu_options(opt_);
    check_vtu_writable(m_);
    DFN_PRECONDITION(m_.is_valid(), "write_vtu takes a valid mesh (Mesh::is_valid)");
    const std::vector<OutArray> pd = point_data_arrays(m_), cd = cell_data_arrays(m_), cells = cells_arrays(m_);
    const OutArray pts = points_array(m_);
    std::uint64_t total = pts.values;
    for (const auto* group : {&pd, &cd, &cells})
      for (const OutArray& a : *group) total += a.values;
    OutputBuffer out(&os_, "write failed (vtu output stream)");
    Progress progress(total, opt_.progress);
    scratch_.resize(kChunk * 8);
    if (zlib() && opt_.encoding == VtuEncoding::AppendedRaw) {
      // The offsets in the XML need the compressed sizes: every array is compressed first,
      // in the order of the appended data (held in memory: a fraction of the mesh).
      for (const auto* group : {&pd, &cd})
        for (const OutArray& a : *group) compressed_.push_back(compress(a, progress));
      compressed_.push_back(compress(pts, progress));
      for (const OutArray& a : cells) compressed_.push_back(compress(a, progress));
    }

    out.put(header());
    section(out, progress, "PointData", pd);
    section(out, progress, "CellData", cd);
    section(out, progress, "Points", {pts});
    section(out, progress, "Cells", cells);
    out.put("    </Piece>\n  </UnstructuredGrid>\n");

    if (opt_.encoding == VtuEncoding::AppendedRaw) {
      // One '_', then per array an 8-byte size and the bytes; a newline before the closing tag
      // (meshio strips exactly one trailing line).
      out.put("  <AppendedData encoding=\"raw\">\n   _");
      if (zlib()) {
        for (const Compressed& c : compressed_) {
          for (std::uint64_t v : c.header) out.raw(v);
          out.bytes(c.blocks.data(), c.blocks.size());
        }
      } else {
        for (const auto* group : {&pd, &cd})
          for (const OutArray& a : *group) raw_block(out, progress, a);
        raw_block(out, progress, pts);
        for (const OutArray& a : cells) raw_block(out, progress, a);
      }
      out.put("\n  </AppendedData>\n");
    }
    out.put("</VTKFile>\n");
    out.finish();
    progress.finish();
  }

 private:
  // Up to the <Piece> tag, with the physical groups as field data.
  std::string header() const {
    std::string h;
    h += "<?xml version=\"1.0\"?>\n";
    h += "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"";
    h += kByteOrder;
    h += "\" header_type=\"UInt64\"";
    if (zlib()) h += " compressor=\"vtkZLibDataCompressor\"";
    h += ">\n  <UnstructuredGrid>\n";
    if (!m_.physical_groups.empty()) {
      // meshio's field_data convention for physical groups: name -> (tag, dim).
      h += "    <FieldData>\n";
      for (const PhysicalGroup& g : m_.physical_groups)
        h += "      <DataArray type=\"Int32\" Name=\"" + xml_escape(g.name) +
             "\" NumberOfTuples=\"1\" NumberOfComponents=\"2\" format=\"ascii\">" + std::to_string(g.tag) + " " +
             std::to_string(g.dim) + "</DataArray>\n";
      h += "    </FieldData>\n";
    }
    h += "    <Piece NumberOfPoints=\"" + std::to_string(m_.node_count()) + "\" NumberOfCells=\"" +
         std::to_string(m_.cell_count()) + "\">\n";
    return h;
  }

  void section(OutputBuffer& out, Progress& progress, const char* tag, const std::vector<OutArray>& arrays) {
    if (arrays.empty()) return;
    out.put(std::string("      <") + tag + ">\n");
    for (const OutArray& a : arrays) data_array(out, progress, a);
    out.put(std::string("      </") + tag + ">\n");
  }

  void data_array(OutputBuffer& out, Progress& progress, const OutArray& a) {
    std::string t = "        <DataArray type=\"";
    t += info(a.type).name;
    t += "\" Name=\"" + a.name + "\"";
    if (a.components != 1) t += " NumberOfComponents=\"" + std::to_string(a.components) + "\"";
    switch (opt_.encoding) {
      case VtuEncoding::AppendedRaw:
        t += " format=\"appended\" offset=\"" + std::to_string(appended_offset_) + "\"/>\n";
        appended_offset_ += zlib() ? compressed_[appended_index_++].bytes() : 8 + a.bytes();
        out.put(t);
        return;
      case VtuEncoding::Base64: {
        t += " format=\"binary\">\n";
        out.put(t);
        if (zlib()) {
          // The header and the blocks encoded apart, as VTK does.
          const Compressed c = compress(a, progress);
          Base64Encoder head(out);
          head.add(reinterpret_cast<const unsigned char*>(c.header.data()), c.header.size() * sizeof(std::uint64_t));
          head.finish();
          Base64Encoder body(out);
          body.add(c.blocks.data(), c.blocks.size());
          body.finish();
          out.put("\n        </DataArray>\n");
          return;
        }
        Base64Encoder enc(out);
        const std::uint64_t header = a.bytes();
        enc.add(reinterpret_cast<const unsigned char*>(&header), sizeof header);
        for_each_chunk(a, scratch_, [&](const unsigned char* p, std::size_t count) {
          enc.add(p, count * std::size_t(info(a.type).size));
          progress.advance(count);
        });
        enc.finish();
        out.put("\n        </DataArray>\n");
        return;
      }
      case VtuEncoding::Ascii:
        t += " format=\"ascii\">\n";
        out.put(t);
        write_ascii_values(out, progress, a, scratch_);
        // The last line ended with a newline when it was full.
        out.put(a.values % std::uint64_t(a.components > 1 ? a.components : 12) == 0 ? "        </DataArray>\n"
                                                                                   : "\n        </DataArray>\n");
        return;
    }
  }

  void raw_block(OutputBuffer& out, Progress& progress, const OutArray& a) {
    const std::uint64_t header = a.bytes();
    out.raw(header);
    for_each_chunk(a, scratch_, [&](const unsigned char* p, std::size_t count) {
      out.bytes(p, count * std::size_t(info(a.type).size));
      progress.advance(count);
    });
  }

  // An array compressed (vtu_zlib.h): its header (UInt64 values) and its blocks.
  struct Compressed {
    std::vector<std::uint64_t> header;
    std::vector<unsigned char> blocks;
    std::uint64_t bytes() const { return header.size() * sizeof(std::uint64_t) + blocks.size(); }
  };

  bool zlib() const { return opt_.compression == VtuCompression::Zlib; }

  Compressed compress(const OutArray& a, Progress& progress) {
    if (!compressor_) compressor_ = std::make_unique<BlockCompressor>(opt_.compression_level);
    for_each_chunk(a, scratch_, [&](const unsigned char* p, std::size_t count) {
      compressor_->add(p, count * std::size_t(info(a.type).size));
      progress.advance(count);
    });
    Compressed c;
    compressor_->finish(c.header, c.blocks);
    return c;
  }

  const Mesh& m_;
  std::ostream& os_;
  const VtuWriteOptions& opt_;
  std::uint64_t appended_offset_ = 0;
  std::vector<unsigned char> scratch_;
  std::unique_ptr<BlockCompressor> compressor_;
  std::vector<Compressed> compressed_;  // appended raw data: every array, in file order
  std::size_t appended_index_ = 0;
};

}  // namespace

void write_vtu(const Mesh& mesh, std::ostream& out, const VtuWriteOptions& options) {
  VtuWriter(mesh, out, options).run();
}

void write_vtu(const Mesh& mesh, const std::string& path, const VtuWriteOptions& options) {
  check_vtu_options(options);  // before creating any file
  check_vtu_writable(mesh);
  AtomicOutputFile file(path);
  try {
    write_vtu(mesh, file.stream(), options);
  } catch (const FileError&) {
    throw FileError(path + ": write failed");
  }
  file.commit();
}

}  // namespace dfn::io
