#include "dfnkit/io/vtu.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <new>
#include <ostream>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "dfnkit/io/atomic_file.h"
#include "dfnkit/io/parse_error.h"
#include "dfnkit/kernel/check.h"
#include "dfnkit/kernel/error.h"

namespace dfn::io {

namespace {

using dfn::kernel::InputError;

static_assert(sizeof(Point3) == 3 * sizeof(double), "Points are written straight from Mesh::nodes");
static_assert(sizeof(int) == 4, "cell_physical and cell_entity are written as Int32");

// A VTK wedge lists its first triangle the other way round from a Gmsh prism (mesh.h's
// order); the permutation is its own inverse.
constexpr std::array<int, 6> kPrismVtk = {0, 2, 1, 3, 5, 4};

// ---------------------------------------------------------------------------------------
// Scalar types of DataArrays.

enum class Scalar : std::uint8_t { Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float32, Float64 };

struct ScalarInfo {
  const char* name;
  int size;
  bool is_float;
};
constexpr ScalarInfo kScalar[] = {
    {"Int8", 1, false},   {"UInt8", 1, false},  {"Int16", 2, false},   {"UInt16", 2, false},
    {"Int32", 4, false},  {"UInt32", 4, false}, {"Int64", 8, false},   {"UInt64", 8, false},
    {"Float32", 4, true}, {"Float64", 8, true},
};
const ScalarInfo& info(Scalar s) { return kScalar[int(s)]; }

bool scalar_from_name(std::string_view name, Scalar& out) {
  for (int i = 0; i < int(std::size(kScalar)); ++i)
    if (name == kScalar[i].name) return out = Scalar(i), true;
  return false;
}

// VTK cell type names, for messages about cells we do not read.
const char* vtk_type_name(std::int64_t t) {
  switch (t) {
    case 0: return "empty cell";
    case 1: return "vertex";
    case 2: return "poly-vertex";
    case 3: return "line";
    case 4: return "poly-line";
    case 5: return "triangle";
    case 6: return "triangle strip";
    case 7: return "polygon";
    case 8: return "pixel";
    case 9: return "quad";
    case 10: return "tetra";
    case 11: return "voxel";
    case 12: return "hexahedron";
    case 13: return "wedge";
    case 14: return "pyramid";
    case 15: return "pentagonal prism";
    case 16: return "hexagonal prism";
    case 21: return "quadratic edge";
    case 22: return "quadratic triangle";
    case 23: return "quadratic quad";
    case 24: return "quadratic tetra";
    case 25: return "quadratic hexahedron";
    case 26: return "quadratic wedge";
    case 27: return "quadratic pyramid";
    case 28: return "biquadratic quad";
    case 29: return "triquadratic hexahedron";
    case 30: return "quadratic linear quad";
    case 31: return "quadratic linear wedge";
    case 32: return "biquadratic quadratic wedge";
    case 33: return "biquadratic quadratic hexahedron";
    case 34: return "biquadratic triangle";
    case 35: return "cubic line";
    case 36: return "quadratic polygon";
    case 42: return "polyhedron";
    case 68: return "Lagrange curve";
    case 69: return "Lagrange triangle";
    case 70: return "Lagrange quadrilateral";
    case 71: return "Lagrange tetrahedron";
    case 72: return "Lagrange hexahedron";
    case 73: return "Lagrange wedge";
    case 74: return "Lagrange pyramid";
    default: return "unknown type";
  }
}

constexpr const char* kByteOrder =
    std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian";

// A value from a file, quoted for a message: at most 40 characters, non-printables as '?'.
std::string quoted(std::string_view s) {
  std::string q = "\"";
  for (std::size_t i = 0; i < s.size() && i < 40; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    q += (c >= 0x20 && c < 0x7f) ? char(c) : '?';
  }
  if (s.size() > 40) q += "...";
  return q + "\"";
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

bool all_space(std::string_view s) {
  return std::all_of(s.begin(), s.end(), [](char c) { return is_space(c); });
}

// ---------------------------------------------------------------------------------------
// Writing.

// Buffered output in large blocks, with the progress callback driven by "units" (values).
class Sink {
 public:
  Sink(std::ostream& out, std::uint64_t total_units, const std::function<void(double)>& progress)
      : out_(out), total_(std::max<std::uint64_t>(total_units, 1)), progress_(progress) {
    buf_.reserve(kBuffer);
    step_ = std::max<std::uint64_t>(total_ / 50, 1);  // every 2 %
    next_ = step_;
  }

  void put(std::string_view s) {
    if (buf_.size() + s.size() > kBuffer) flush();
    if (s.size() >= kBuffer) {
      write(s.data(), s.size());
      return;
    }
    buf_.append(s);
  }
  void put_bytes(const void* p, std::size_t n) { put(std::string_view(static_cast<const char*>(p), n)); }

  void advance(std::uint64_t units) {
    done_ += units;
    if (progress_ && done_ >= next_) {
      progress_(std::min(1.0, double(done_) / double(total_)));
      next_ = (done_ / step_ + 1) * step_;
    }
  }

  void finish() {
    flush();
    out_.flush();
    if (!out_) throw FileError("write failed (vtu output stream)");
    if (progress_) progress_(1.0);
  }

 private:
  static constexpr std::size_t kBuffer = std::size_t(1) << 20;
  void flush() {
    if (!buf_.empty()) write(buf_.data(), buf_.size());
    buf_.clear();
  }
  void write(const char* p, std::size_t n) {
    out_.write(p, std::streamsize(n));
    if (!out_) throw FileError("write failed (vtu output stream)");
  }

  std::ostream& out_;
  std::string buf_;
  std::uint64_t total_, step_, next_, done_ = 0;
  const std::function<void(double)>& progress_;
};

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

class Base64Encoder {
 public:
  explicit Base64Encoder(Sink& sink) : sink_(sink) { out_.reserve(kFlush + 8); }
  void add(const unsigned char* p, std::size_t n) {
    std::size_t i = 0;
    while (carry_n_ > 0 && carry_n_ < 3 && i < n) carry_[carry_n_++] = p[i++];
    if (carry_n_ == 3) {
      triple(carry_[0], carry_[1], carry_[2]);
      carry_n_ = 0;
    } else if (carry_n_ > 0) {
      return;
    }
    for (; i + 3 <= n; i += 3) triple(p[i], p[i + 1], p[i + 2]);
    for (; i < n; ++i) carry_[carry_n_++] = p[i];
  }
  void finish() {
    if (carry_n_ == 1) {
      out_ += kAlphabet[carry_[0] >> 2];
      out_ += kAlphabet[(carry_[0] & 3) << 4];
      out_ += "==";
    } else if (carry_n_ == 2) {
      out_ += kAlphabet[carry_[0] >> 2];
      out_ += kAlphabet[((carry_[0] & 3) << 4) | (carry_[1] >> 4)];
      out_ += kAlphabet[(carry_[1] & 15) << 2];
      out_ += '=';
    }
    carry_n_ = 0;
    sink_.put(out_);
    out_.clear();
  }

 private:
  static constexpr const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  static constexpr std::size_t kFlush = std::size_t(1) << 20;
  void triple(unsigned a, unsigned b, unsigned c) {
    const char q[4] = {kAlphabet[a >> 2], kAlphabet[((a & 3) << 4) | (b >> 4)],
                       kAlphabet[((b & 15) << 2) | (c >> 6)], kAlphabet[c & 63]};
    out_.append(q, 4);
    if (out_.size() >= kFlush) {
      sink_.put(out_);
      out_.clear();
    }
  }
  Sink& sink_;
  std::string out_;
  unsigned char carry_[3] = {0, 0, 0};
  int carry_n_ = 0;
};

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

void write_ascii_values(Sink& sink, const OutArray& a, std::vector<unsigned char>& scratch,
                        std::string& text) {
  const int per_line = a.components > 1 ? a.components : 12;
  std::uint64_t index = 0;
  for_each_chunk(a, scratch, [&](const unsigned char* p, std::size_t count) {
    text.resize(count * 26 + 2);
    char* out = text.data();
    char* end = text.data() + text.size();
    const std::size_t size = std::size_t(info(a.type).size);
    for (std::size_t i = 0; i < count; ++i, ++index) {
      const unsigned char* v = p + i * size;
      switch (a.type) {
        case Scalar::Int8: out = format_value<std::int8_t>(out, end, v); break;
        case Scalar::UInt8: out = format_value<std::uint8_t>(out, end, v); break;
        case Scalar::Int16: out = format_value<std::int16_t>(out, end, v); break;
        case Scalar::UInt16: out = format_value<std::uint16_t>(out, end, v); break;
        case Scalar::Int32: out = format_value<std::int32_t>(out, end, v); break;
        case Scalar::UInt32: out = format_value<std::uint32_t>(out, end, v); break;
        case Scalar::Int64: out = format_value<std::int64_t>(out, end, v); break;
        case Scalar::UInt64: out = format_value<std::uint64_t>(out, end, v); break;
        case Scalar::Float32: out = format_value<float>(out, end, v); break;
        case Scalar::Float64: out = format_value<double>(out, end, v); break;
      }
      *out++ = (index + 1) % std::uint64_t(per_line) == 0 ? '\n' : ' ';
    }
    sink.put(std::string_view(text.data(), std::size_t(out - text.data())));
    sink.advance(count);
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

// The arrays' sizes and the indices they hold must agree, or the writer would read out of
// bounds or write a file that cannot be read back. Cheap (linear, no allocation).
void check_writable(const Mesh& m) {
  const std::size_t n = m.node_count(), c = m.cell_count();
  auto bad = [](const std::string& why) { throw InputError("cannot write the mesh as .vtu: " + why); };
  if (m.cell_offsets.size() != c + 1 || m.cell_offsets[0] != 0) bad("cell_offsets does not have cell count + 1 entries starting at 0");
  if (m.cell_physical.size() != c || m.cell_entity.size() != c) bad("cell_physical or cell_entity is not sized like the cells");
  if (!m.cell_tags.empty() && m.cell_tags.size() != c) bad("cell_tags is not sized like the cells");
  if (!m.cell_coarse_id.empty() && m.cell_coarse_id.size() != c) bad("cell_coarse_id is not sized like the cells");
  if (!m.node_tags.empty() && m.node_tags.size() != n) bad("node_tags is not sized like the nodes");
  if (std::int64_t(m.cell_nodes.size()) != m.cell_offsets[c]) bad("cell_nodes does not end at the last offset");
  for (std::size_t i = 0; i < c; ++i)
    if (m.cell_offsets[i + 1] - m.cell_offsets[i] != cell_node_count(m.cell_types[i]))
      bad("cell " + std::to_string(i) + " does not have the node count of its type");
  for (std::int64_t v : m.cell_nodes)
    if (v < 0 || std::uint64_t(v) >= n) bad("a cell refers to node index " + std::to_string(v) + " (" + std::to_string(n) + " nodes)");
  for (std::size_t i = 0; i < n; ++i)
    if (!dfn::kernel::is_finite(m.nodes[i])) bad("node " + std::to_string(i) + " has a non-finite coordinate");
  for (const PhysicalGroup& g : m.physical_groups)
    if (g.dim < 0 || g.dim > 3) bad("physical group " + quoted(g.name) + " has dimension " + std::to_string(g.dim));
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
  VtuWriter(const Mesh& m, std::ostream& out, const VtuWriteOptions& opt) : m_(m), out_(out), opt_(opt) {}

  void run() {
    check_writable(m_);
    DFN_PRECONDITION(m_.is_valid(), "write_vtu takes a valid mesh (Mesh::is_valid)");
    const std::vector<OutArray> pd = point_data_arrays(m_), cd = cell_data_arrays(m_), cells = cells_arrays(m_);
    const OutArray pts = points_array(m_);
    std::uint64_t total = pts.values;
    for (const auto* group : {&pd, &cd, &cells})
      for (const OutArray& a : *group) total += a.values;
    Sink sink(out_, total, opt_.progress);
    scratch_.resize(kChunk * 8);

    std::string h;
    h += "<?xml version=\"1.0\"?>\n";
    h += "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"";
    h += kByteOrder;
    h += "\" header_type=\"UInt64\">\n  <UnstructuredGrid>\n";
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
    sink.put(h);

    section(sink, "PointData", pd);
    section(sink, "CellData", cd);
    section(sink, "Points", {pts});
    section(sink, "Cells", cells);
    sink.put("    </Piece>\n  </UnstructuredGrid>\n");

    if (opt_.encoding == VtuEncoding::AppendedRaw) {
      // One '_', then per array an 8-byte size and the bytes; a newline before the closing tag
      // (meshio strips exactly one trailing line).
      sink.put("  <AppendedData encoding=\"raw\">\n   _");
      for (const auto* group : {&pd, &cd})
        for (const OutArray& a : *group) raw_block(sink, a);
      raw_block(sink, pts);
      for (const OutArray& a : cells) raw_block(sink, a);
      sink.put("\n  </AppendedData>\n");
    }
    sink.put("</VTKFile>\n");
    sink.finish();
  }

 private:
  void section(Sink& sink, const char* tag, const std::vector<OutArray>& arrays) {
    if (arrays.empty()) return;
    sink.put(std::string("      <") + tag + ">\n");
    for (const OutArray& a : arrays) data_array(sink, a);
    sink.put(std::string("      </") + tag + ">\n");
  }

  void data_array(Sink& sink, const OutArray& a) {
    std::string t = "        <DataArray type=\"";
    t += info(a.type).name;
    t += "\" Name=\"" + a.name + "\"";
    if (a.components != 1) t += " NumberOfComponents=\"" + std::to_string(a.components) + "\"";
    switch (opt_.encoding) {
      case VtuEncoding::AppendedRaw:
        t += " format=\"appended\" offset=\"" + std::to_string(appended_offset_) + "\"/>\n";
        appended_offset_ += 8 + a.bytes();
        sink.put(t);
        return;
      case VtuEncoding::Base64: {
        t += " format=\"binary\">\n";
        sink.put(t);
        Base64Encoder enc(sink);
        const std::uint64_t header = a.bytes();
        enc.add(reinterpret_cast<const unsigned char*>(&header), sizeof header);
        for_each_chunk(a, scratch_, [&](const unsigned char* p, std::size_t count) {
          enc.add(p, count * std::size_t(info(a.type).size));
          sink.advance(count);
        });
        enc.finish();
        sink.put("\n        </DataArray>\n");
        return;
      }
      case VtuEncoding::Ascii:
        t += " format=\"ascii\">\n";
        sink.put(t);
        write_ascii_values(sink, a, scratch_, text_);
        // The last line ended with a newline when it was full.
        sink.put(a.values % std::uint64_t(a.components > 1 ? a.components : 12) == 0 ? "        </DataArray>\n"
                                                                                    : "\n        </DataArray>\n");
        return;
    }
  }

  void raw_block(Sink& sink, const OutArray& a) {
    const std::uint64_t header = a.bytes();
    sink.put_bytes(&header, sizeof header);
    for_each_chunk(a, scratch_, [&](const unsigned char* p, std::size_t count) {
      sink.put_bytes(p, count * std::size_t(info(a.type).size));
      sink.advance(count);
    });
  }

  const Mesh& m_;
  std::ostream& out_;
  const VtuWriteOptions& opt_;
  std::uint64_t appended_offset_ = 0;
  std::vector<unsigned char> scratch_;
  std::string text_;
};

// ---------------------------------------------------------------------------------------
// Reading: a minimal XML scanner. It keeps the element tree with decoded attributes and, for
// each element, where its own character data lies in the buffer (DataArray text can be
// hundreds of megabytes: it is never copied). Raw appended data is not scanned as XML.

struct Element {
  std::string_view tag;
  std::vector<std::pair<std::string_view, std::string>> attributes;
  std::size_t begin = 0;                                   // offset of '<'
  std::vector<std::pair<std::size_t, std::size_t>> text;   // [begin, end) of non-blank character data
  int parent = -1;
  std::vector<int> children;

  const std::string* attribute(std::string_view name) const {
    for (const auto& [k, v] : attributes)
      if (k == name) return &v;
    return nullptr;
  }
};

class Source {
 public:
  Source(std::string_view data, const std::string& name) : data_(data), name_(name) {}
  std::string_view data() const { return data_; }
  const std::string& name() const { return name_; }

  std::int64_t line_of(std::size_t offset) const {
    offset = std::min(offset, data_.size());
    return 1 + std::int64_t(std::count(data_.begin(), data_.begin() + std::ptrdiff_t(offset), '\n'));
  }
  /// An error located by the line that holds byte `offset`.
  [[noreturn]] void fail_at(std::size_t offset, const std::string& msg) const {
    throw ParseError(name_, line_of(offset), msg);
  }
  /// An error located by byte offset (inside binary data, where lines mean nothing).
  [[noreturn]] void fail_byte(std::size_t offset, const std::string& msg) const {
    throw ParseError(name_, 0, msg, std::int64_t(offset));
  }
  [[noreturn]] void fail(const std::string& msg) const { throw ParseError(name_, 0, msg); }

 private:
  std::string_view data_;
  const std::string& name_;
};

struct Appended {
  bool present = false;
  bool raw = false;
  std::size_t begin = 0, end = 0;  // the bytes (raw) or characters (base64) after the '_'
  std::size_t element_begin = 0;
};

class XmlScanner {
 public:
  explicit XmlScanner(const Source& src) : src_(src), s_(src.data()) {}

  std::vector<Element> scan(Appended& appended) {
    std::size_t pos = 0;
    if (s_.substr(0, 3) == "\xEF\xBB\xBF") pos = 3;
    std::vector<int> open;
    bool root_done = false;
    const std::size_t n = s_.size();
    while (pos < n) {
      const std::size_t lt = s_.find('<', pos);
      const std::size_t text_end = lt == std::string_view::npos ? n : lt;
      if (text_end > pos) add_text(open, pos, text_end);
      if (lt == std::string_view::npos) break;
      pos = lt;
      const std::string_view rest = s_.substr(pos);
      if (rest.starts_with("<?")) {
        pos = skip_past(pos, "?>", "processing instruction");
      } else if (rest.starts_with("<!--")) {
        pos = skip_past(pos, "-->", "comment");
      } else if (rest.starts_with("<![CDATA[")) {
        const std::size_t end = s_.find("]]>", pos + 9);
        if (end == std::string_view::npos) src_.fail_at(pos, "unterminated CDATA section (truncated file?)");
        if (end > pos + 9) add_text(open, pos + 9, end);
        pos = end + 3;
      } else if (rest.starts_with("<!")) {
        pos = skip_past(pos, ">", "declaration");
      } else if (rest.starts_with("</")) {
        std::size_t p = pos + 2;
        const std::string_view name = read_name(p);
        while (p < n && is_space(s_[p])) ++p;
        if (p >= n) src_.fail_at(pos, "file ends inside the closing tag </" + std::string(name) + "> (truncated?)");
        if (s_[p] != '>') src_.fail_at(p, "expected '>' to end the closing tag </" + std::string(name) + ">");
        if (open.empty()) src_.fail_at(pos, "closing tag </" + std::string(name) + "> without an opening tag");
        const Element& top = elements_[std::size_t(open.back())];
        if (top.tag != name)
          src_.fail_at(pos, "closing tag </" + std::string(name) + "> does not match <" + std::string(top.tag) +
                                "> opened on line " + std::to_string(src_.line_of(top.begin)));
        open.pop_back();
        if (open.empty()) root_done = true;
        pos = p + 1;
      } else {
        if (root_done) src_.fail_at(pos, "a second top-level element after </" + std::string(elements_[0].tag) + ">");
        bool self_closing = false;
        const int e = start_tag(pos, open.empty() ? -1 : open.back(), self_closing);
        if (self_closing) {
          if (open.empty()) root_done = true;
          continue;
        }
        open.push_back(e);
        if (elements_[std::size_t(e)].tag == "AppendedData") pos = appended_data(e, pos, appended);
      }
    }
    if (!open.empty()) {
      const Element& top = elements_[std::size_t(open.back())];
      src_.fail_at(n, "file ends before </" + std::string(top.tag) + "> (opened on line " +
                          std::to_string(src_.line_of(top.begin)) + "): truncated?");
    }
    if (elements_.empty()) src_.fail("no XML element found: not a .vtu file");
    if (appended.present && !appended.raw) base64_appended(appended);
    return std::move(elements_);
  }

 private:
  void add_text(const std::vector<int>& open, std::size_t b, std::size_t e) {
    if (all_space(s_.substr(b, e - b))) return;
    if (open.empty()) src_.fail_at(b, "text outside the XML document element: not a .vtu file");
    elements_[std::size_t(open.back())].text.emplace_back(b, e);
  }

  std::size_t skip_past(std::size_t pos, std::string_view end, const char* what) {
    const std::size_t e = s_.find(end, pos + 2);
    if (e == std::string_view::npos) src_.fail_at(pos, std::string("unterminated ") + what + " (truncated file?)");
    return e + end.size();
  }

  static bool is_name_char(char c) {
    return !is_space(c) && c != '/' && c != '>' && c != '=' && c != '<' && c != '"' && c != '\'';
  }

  std::string_view read_name(std::size_t& p) const {
    const std::size_t b = p;
    while (p < s_.size() && is_name_char(s_[p])) ++p;
    if (p == b) {
      if (p >= s_.size()) src_.fail_at(b, "file ends inside a tag (truncated?)");
      src_.fail_at(b, "expected a name, found " + quoted(s_.substr(b, 1)));
    }
    return s_.substr(b, p - b);
  }

  int start_tag(std::size_t& pos, int parent, bool& self_closing) {
    const std::size_t begin = pos;
    std::size_t p = pos + 1;
    Element el;
    el.tag = read_name(p);
    el.begin = begin;
    el.parent = parent;
    const std::size_t n = s_.size();
    for (;;) {
      while (p < n && is_space(s_[p])) ++p;
      if (p >= n) src_.fail_at(begin, "file ends inside the tag <" + std::string(el.tag) + "> (truncated?)");
      if (s_[p] == '>') {
        ++p;
        break;
      }
      if (s_[p] == '/') {
        if (p + 1 >= n) src_.fail_at(begin, "file ends inside the tag <" + std::string(el.tag) + "> (truncated?)");
        if (s_[p + 1] != '>') src_.fail_at(p, "expected '/>' in the tag <" + std::string(el.tag) + ">");
        self_closing = true;
        p += 2;
        break;
      }
      const std::string_view key = read_name(p);
      while (p < n && is_space(s_[p])) ++p;
      if (p >= n) src_.fail_at(begin, "file ends inside the tag <" + std::string(el.tag) + "> (truncated?)");
      if (s_[p] != '=')
        src_.fail_at(p, "attribute " + std::string(key) + " of <" + std::string(el.tag) + "> has no '=' and value");
      ++p;
      while (p < n && is_space(s_[p])) ++p;
      if (p >= n) src_.fail_at(begin, "file ends inside the tag <" + std::string(el.tag) + "> (truncated?)");
      if (s_[p] != '"' && s_[p] != '\'')
        src_.fail_at(p, "attribute " + std::string(key) + " of <" + std::string(el.tag) + "> has no quoted value");
      const char q = s_[p];
      const std::size_t vb = p + 1;
      const std::size_t ve = s_.find(q, vb);
      if (ve == std::string_view::npos) src_.fail_at(p, "unterminated attribute value (truncated file?)");
      if (el.attribute(key)) src_.fail_at(p, "attribute " + std::string(key) + " repeated in <" + std::string(el.tag) + ">");
      el.attributes.emplace_back(key, decode_entities(vb, ve));
      p = ve + 1;
    }
    pos = p;
    const int id = int(elements_.size());
    if (parent >= 0) elements_[std::size_t(parent)].children.push_back(id);
    elements_.push_back(std::move(el));
    return id;
  }

  std::string decode_entities(std::size_t b, std::size_t e) const {
    std::string out;
    out.reserve(e - b);
    for (std::size_t i = b; i < e; ++i) {
      const char c = s_[i];
      if (c != '&') {
        // Attribute-value normalisation: literal whitespace becomes a space. Other control
        // characters are not XML (and could not be written back).
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r')
          src_.fail_at(i, "control character " + std::to_string(int(c)) + " in an attribute value (not XML)");
        out += (c == '\t' || c == '\n' || c == '\r') ? ' ' : c;
        continue;
      }
      const std::size_t semi = s_.find(';', i);
      if (semi == std::string_view::npos || semi >= e) src_.fail_at(i, "'&' without ';' in an attribute value");
      const std::string_view ent = s_.substr(i + 1, semi - i - 1);
      if (ent == "lt") out += '<';
      else if (ent == "gt") out += '>';
      else if (ent == "amp") out += '&';
      else if (ent == "quot") out += '"';
      else if (ent == "apos") out += '\'';
      else if (ent.size() >= 2 && ent[0] == '#') {
        std::uint32_t cp = 0;
        const bool hex = ent[1] == 'x' || ent[1] == 'X';
        const char* first = ent.data() + (hex ? 2 : 1);
        const char* last = ent.data() + ent.size();
        const auto r = std::from_chars(first, last, cp, hex ? 16 : 10);
        if (r.ec != std::errc() || r.ptr != last || first == last || cp == 0 || cp > 0x10FFFF)
          src_.fail_at(i, "bad character reference &" + std::string(ent) + ";");
        if (cp < 0x20 && cp != '\t' && cp != '\n' && cp != '\r')
          src_.fail_at(i, "character reference &" + std::string(ent) + "; is a control character, not allowed in XML");
        append_utf8(out, cp);
      } else {
        src_.fail_at(i, "unknown entity &" + std::string(ent.substr(0, 20)) + ";");
      }
      i = semi;
    }
    return out;
  }

  static void append_utf8(std::string& out, std::uint32_t cp) {
    if (cp < 0x80) {
      out += char(cp);
    } else if (cp < 0x800) {
      out += char(0xC0 | (cp >> 6));
      out += char(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += char(0xE0 | (cp >> 12));
      out += char(0x80 | ((cp >> 6) & 0x3F));
      out += char(0x80 | (cp & 0x3F));
    } else {
      out += char(0xF0 | (cp >> 18));
      out += char(0x80 | ((cp >> 12) & 0x3F));
      out += char(0x80 | ((cp >> 6) & 0x3F));
      out += char(0x80 | (cp & 0x3F));
    }
  }

  // Returns where scanning resumes. Raw data may hold any byte, '<' included, so it is
  // delimited from the end of the file: the last "</AppendedData>".
  std::size_t appended_data(int e, std::size_t pos, Appended& app) {
    const Element& el = elements_[std::size_t(e)];
    if (app.present) src_.fail_at(el.begin, "more than one <AppendedData>");
    app.present = true;
    app.element_begin = el.begin;
    const std::string* enc = el.attribute("encoding");
    if (!enc) src_.fail_at(el.begin, "<AppendedData> has no encoding attribute (raw or base64)");
    if (*enc == "base64") return pos;  // ordinary character data; located after the scan
    if (*enc != "raw") src_.fail_at(el.begin, "<AppendedData> encoding " + quoted(*enc) + " is neither raw nor base64");
    app.raw = true;
    std::size_t p = pos;
    while (p < s_.size() && is_space(s_[p])) ++p;
    if (p >= s_.size()) src_.fail_at(el.begin, "file ends inside <AppendedData> (truncated?)");
    if (s_[p] != '_') src_.fail_at(p, "appended data must start with '_'");
    app.begin = p + 1;
    const std::size_t close = s_.rfind("</AppendedData>");
    if (close == std::string_view::npos || close < app.begin)
      src_.fail_at(el.begin, "file ends inside <AppendedData>, no </AppendedData> (truncated?)");
    app.end = close;
    return close;
  }

  void base64_appended(Appended& app) {
    for (const Element& el : elements_) {
      if (el.tag != "AppendedData") continue;
      if (el.text.size() != 1) src_.fail_at(el.begin, "<AppendedData encoding=\"base64\"> must hold one run of text starting with '_'");
      std::size_t b = el.text[0].first;
      const std::size_t e = el.text[0].second;
      while (b < e && is_space(s_[b])) ++b;
      if (b >= e || s_[b] != '_') src_.fail_at(b, "appended data must start with '_'");
      app.begin = b + 1;
      app.end = e;
      return;
    }
  }

  const Source& src_;
  std::string_view s_;
  std::vector<Element> elements_;
};

// Base64 in one or more runs of the buffer; whitespace is skipped and a padded quantum may be
// followed by more data (VTK encodes the block header and the data apart, or together).
class Base64Reader {
 public:
  Base64Reader(const Source& src, std::vector<std::pair<std::size_t, std::size_t>> runs)
      : src_(src), s_(src.data()), runs_(std::move(runs)) {
    if (!runs_.empty()) pos_ = runs_[0].first;
  }

  /// Characters left (an upper bound of 3/4 as many bytes).
  std::size_t chars_left() const {
    std::size_t c = 0;
    for (std::size_t r = run_; r < runs_.size(); ++r) c += runs_[r].second - (r == run_ ? pos_ : runs_[r].first);
    return c;
  }
  std::size_t position() const { return pos_; }

  /// Decodes exactly n bytes into dst, or throws.
  void read(std::size_t n, unsigned char* dst, const std::string& what) {
    while (n > 0) {
      if (avail_ == 0) quantum(what);
      const std::size_t k = std::min<std::size_t>(n, std::size_t(avail_));
      std::memcpy(dst, pending_ + (pend_n_ - avail_), k);
      dst += k;
      avail_ -= int(k);
      n -= k;
    }
  }

 private:
  static int value(char c) {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  }

  bool next_char(char& c, std::size_t& at) {
    while (run_ < runs_.size()) {
      if (pos_ >= runs_[run_].second) {
        if (++run_ < runs_.size()) pos_ = runs_[run_].first;
        continue;
      }
      c = s_[pos_];
      at = pos_++;
      if (!is_space(c)) return true;
    }
    return false;
  }

  void quantum(const std::string& what) {
    int v[4];
    int pad = 0;
    std::size_t first = pos_;
    for (int i = 0; i < 4; ++i) {
      char c;
      std::size_t at;
      if (!next_char(c, at)) src_.fail_byte(first, what + ": base64 data ends early (truncated?)");
      if (i == 0) first = at;
      if (c == '=' && i >= 2) {
        v[i] = 0;
        ++pad;
        continue;
      }
      if (pad > 0 || (v[i] = value(c)) < 0) src_.fail_byte(at, what + ": " + quoted(std::string_view(&c, 1)) + " is not base64");
    }
    const std::uint32_t w = (std::uint32_t(v[0]) << 18) | (std::uint32_t(v[1]) << 12) | (std::uint32_t(v[2]) << 6) | std::uint32_t(v[3]);
    pending_[0] = (unsigned char)(w >> 16);
    pending_[1] = (unsigned char)(w >> 8);
    pending_[2] = (unsigned char)w;
    pend_n_ = avail_ = 3 - pad;
  }

  const Source& src_;
  std::string_view s_;
  std::vector<std::pair<std::size_t, std::size_t>> runs_;
  std::size_t run_ = 0, pos_ = 0;
  unsigned char pending_[3] = {0, 0, 0};
  int pend_n_ = 0, avail_ = 0;
};

template <class T>
T load(const unsigned char* p, bool swap) {
  T v;
  if (!swap) {
    std::memcpy(&v, p, sizeof(T));
  } else {
    unsigned char b[sizeof(T)];
    for (std::size_t i = 0; i < sizeof(T); ++i) b[i] = p[sizeof(T) - 1 - i];
    std::memcpy(&v, b, sizeof(T));
  }
  return v;
}

// A DataArray element, validated.
struct ArrayRef {
  const Element* el = nullptr;
  std::string name;
  Scalar type = Scalar::Float64;
  int components = 1;
  enum Format { Ascii, Binary, AppendedData } format = Ascii;
  std::uint64_t offset = 0;  // into the appended data
};

constexpr std::uint64_t kMaxCount = std::uint64_t(1) << 40;  // far beyond any real mesh

class VtuReader {
 public:
  VtuReader(std::string_view data, const std::string& name) : src_(data, name) {}

  Mesh run() {
    XmlScanner scanner(src_);
    elements_ = scanner.scan(appended_);
    const Element& root = elements_[0];
    if (root.tag != "VTKFile") src_.fail_at(root.begin, "the top element is <" + std::string(root.tag) + ">, not <VTKFile>: not a .vtu file");
    const std::string* type = root.attribute("type");
    if (!type) src_.fail_at(root.begin, "<VTKFile> has no type attribute");
    if (*type != "UnstructuredGrid")
      src_.fail_at(root.begin, "this is a VTK " + *type + " file; dfnkit reads only UnstructuredGrid (.vtu)");
    if (const std::string* comp = root.attribute("compressor"); comp && !comp->empty())
      src_.fail_at(root.begin, "compressed VTU data (compressor=\"" + *comp +
                                   "\") is not supported; write the file without compression (meshio: "
                                   "compression=None; ParaView/VTK: compressor type None)");
    if (const std::string* bo = root.attribute("byte_order")) {
      if (*bo == "LittleEndian") swap_ = std::endian::native != std::endian::little;
      else if (*bo == "BigEndian") swap_ = std::endian::native != std::endian::big;
      else src_.fail_at(root.begin, "byte_order " + quoted(*bo) + " is neither LittleEndian nor BigEndian");
    }
    if (const std::string* ht = root.attribute("header_type")) {
      if (*ht == "UInt32") header_size_ = 4;
      else if (*ht == "UInt64") header_size_ = 8;
      else src_.fail_at(root.begin, "header_type " + quoted(*ht) + " is neither UInt32 nor UInt64");
    }
    const Element* grid = nullptr;
    for (int c : root.children) {
      const Element& el = elements_[std::size_t(c)];
      if (el.tag == "UnstructuredGrid") {
        if (grid) src_.fail_at(el.begin, "more than one <UnstructuredGrid>");
        grid = &el;
      }
    }
    if (!grid) src_.fail_at(root.begin, "<VTKFile> has no <UnstructuredGrid>");

    Mesh mesh;
    mesh.cell_offsets.assign(1, 0);
    int pieces = 0;
    bool all_node_tags = true, all_cell_tags = true;
    std::vector<std::int64_t> node_tags, cell_tags;
    for (int c : grid->children) {
      const Element& el = elements_[std::size_t(c)];
      if (el.tag == "Piece") {
        bool has_node_tags = false, has_cell_tags = false;
        read_piece(el, mesh, node_tags, cell_tags, has_node_tags, has_cell_tags);
        all_node_tags = all_node_tags && has_node_tags;
        all_cell_tags = all_cell_tags && has_cell_tags;
        ++pieces;
      } else if (el.tag == "FieldData") {
        read_field_data(el, mesh);
      }
    }
    if (pieces == 0) src_.fail_at(grid->begin, "<UnstructuredGrid> has no <Piece>");
    if (all_node_tags) mesh.node_tags = std::move(node_tags);
    if (all_cell_tags) mesh.cell_tags = std::move(cell_tags);
    // -1 everywhere means "no coarse ids", which mesh.h spells as an empty array.
    if (std::all_of(mesh.cell_coarse_id.begin(), mesh.cell_coarse_id.end(), [](std::int64_t v) { return v == -1; }))
      mesh.cell_coarse_id.clear();
    std::string why;
    if (!mesh.is_valid(&why)) src_.fail(why);
    return mesh;
  }

 private:
  // ----- attributes
  std::uint64_t count_attribute(const Element& el, std::string_view name, bool required, std::uint64_t def = 0) const {
    const std::string* v = el.attribute(name);
    if (!v) {
      if (required) src_.fail_at(el.begin, "<" + std::string(el.tag) + "> has no " + std::string(name) + " attribute");
      return def;
    }
    std::uint64_t x = 0;
    const char* b = v->data();
    const char* e = b + v->size();
    while (b < e && *b == ' ') ++b;
    while (e > b && e[-1] == ' ') --e;
    const auto r = std::from_chars(b, e, x);
    if (r.ec != std::errc() || r.ptr != e || b == e)
      src_.fail_at(el.begin, "<" + std::string(el.tag) + "> " + std::string(name) + "=" + quoted(*v) + " is not a non-negative integer");
    if (x > kMaxCount)
      src_.fail_at(el.begin, "<" + std::string(el.tag) + "> " + std::string(name) + "=" + *v + " is absurdly large");
    return x;
  }

  ArrayRef describe(const Element& el) const {
    if (el.tag != "DataArray") src_.fail_at(el.begin, "expected <DataArray>, found <" + std::string(el.tag) + ">");
    ArrayRef a;
    a.el = &el;
    if (const std::string* n = el.attribute("Name")) a.name = *n;
    const std::string* t = el.attribute("type");
    if (!t) src_.fail_at(el.begin, "DataArray " + quoted(a.name) + " has no type attribute");
    if (!scalar_from_name(*t, a.type))
      src_.fail_at(el.begin, "DataArray " + quoted(a.name) + " has type " + quoted(*t) + ", not a numeric VTK type (Int8..UInt64, Float32, Float64)");
    const std::uint64_t nc = count_attribute(el, "NumberOfComponents", false, 1);
    if (nc < 1 || nc > 1024) src_.fail_at(el.begin, "DataArray " + quoted(a.name) + " has NumberOfComponents=" + std::to_string(nc));
    a.components = int(nc);
    const std::string* f = el.attribute("format");
    if (!f || *f == "ascii") {
      a.format = ArrayRef::Ascii;
    } else if (*f == "binary") {
      a.format = ArrayRef::Binary;
    } else if (*f == "appended") {
      a.format = ArrayRef::AppendedData;
      if (!appended_.present) src_.fail_at(el.begin, "DataArray " + quoted(a.name) + " is appended but the file has no <AppendedData>");
      a.offset = count_attribute(el, "offset", true);
    } else {
      src_.fail_at(el.begin, "DataArray " + quoted(a.name) + " has format " + quoted(*f) + ", not ascii, binary or appended");
    }
    return a;
  }

  std::string what(const ArrayRef& a) const { return "DataArray " + quoted(a.name); }

  // ----- values
  // Where value i of the array lies, for messages: a line for ASCII, a byte offset for binary.
  [[noreturn]] void fail_value(const ArrayRef& a, std::size_t i, const std::string& msg) const {
    const std::size_t size = std::size_t(info(a.type).size);
    if (a.format == ArrayRef::AppendedData && appended_.raw)
      src_.fail_byte(appended_.begin + a.offset + header_size_ + i * size, msg);
    if (a.format == ArrayRef::Ascii) {
      std::size_t k = 0;
      for (const auto& [b, e] : a.el->text)
        for (std::size_t p = b; p < e;) {
          while (p < e && is_space(src_.data()[p])) ++p;
          if (p >= e) break;
          if (k++ == i) src_.fail_at(p, msg);
          while (p < e && !is_space(src_.data()[p])) ++p;
        }
      src_.fail_at(a.el->begin, msg);
    }
    // Base64: about where the value's characters are.
    const std::size_t start = a.format == ArrayRef::Binary ? (a.el->text.empty() ? a.el->begin : a.el->text[0].first)
                                                           : appended_.begin + a.offset;
    src_.fail_byte(start + (header_size_ + i * size) * 4 / 3, msg);
  }

  template <class T>
  T convert_integral(const ArrayRef& a, std::size_t i, double d) const {
    if constexpr (std::is_same_v<T, double>) {
      return d;
    } else {
      if (!(d >= -9.2e18 && d <= 9.2e18) || std::trunc(d) != d)
        fail_value(a, i, what(a) + ": value " + std::to_string(d) + " is not an integer");
      return T(d);
    }
  }

  // Decodes `count` values of the array's type from raw bytes into T.
  template <class T>
  void convert(const ArrayRef& a, const unsigned char* p, std::size_t count, T* out) const {
    const bool swap = swap_;
    auto loop = [&](auto tag) {
      using S = decltype(tag);
      if constexpr (std::is_same_v<S, T>) {
        if (!swap) {
          std::memcpy(out, p, count * sizeof(T));
          return;
        }
      }
      for (std::size_t i = 0; i < count; ++i) {
        const S v = load<S>(p + i * sizeof(S), swap);
        if constexpr (std::is_floating_point_v<S>) {
          out[i] = convert_integral<T>(a, i, double(v));
        } else if constexpr (std::is_same_v<S, std::uint64_t>) {
          if constexpr (!std::is_same_v<T, double>)
            if (v > std::uint64_t(std::numeric_limits<std::int64_t>::max()))
              fail_value(a, i, what(a) + ": value " + std::to_string(v) + " is too large");
          out[i] = T(v);
        } else {
          out[i] = T(v);
        }
      }
    };
    switch (a.type) {
      case Scalar::Int8: loop(std::int8_t()); break;
      case Scalar::UInt8: loop(std::uint8_t()); break;
      case Scalar::Int16: loop(std::int16_t()); break;
      case Scalar::UInt16: loop(std::uint16_t()); break;
      case Scalar::Int32: loop(std::int32_t()); break;
      case Scalar::UInt32: loop(std::uint32_t()); break;
      case Scalar::Int64: loop(std::int64_t()); break;
      case Scalar::UInt64: loop(std::uint64_t()); break;
      case Scalar::Float32: loop(float()); break;
      case Scalar::Float64: loop(double()); break;
    }
  }

  std::uint64_t block_header(const unsigned char* p) const {
    return header_size_ == 4 ? std::uint64_t(load<std::uint32_t>(p, swap_)) : load<std::uint64_t>(p, swap_);
  }

  void check_block_size(const ArrayRef& a, std::uint64_t nbytes, std::uint64_t count, std::size_t at, bool byte_located) const {
    const std::uint64_t want = count * std::uint64_t(info(a.type).size);
    if (nbytes != want) {
      const std::string msg = what(a) + ": its data block holds " + std::to_string(nbytes) + " bytes, expected " +
                              std::to_string(want) + " (" + std::to_string(count) + " values of " + info(a.type).name + ")";
      if (byte_located) src_.fail_byte(at, msg);
      src_.fail_at(at, msg);
    }
  }

  /// For a raw appended array of `count` values: validates its block and returns its bytes;
  /// nullptr for arrays stored otherwise.
  const unsigned char* raw_bytes(const ArrayRef& a, std::uint64_t count) const {
    if (a.format != ArrayRef::AppendedData || !appended_.raw) return nullptr;
    const std::size_t at = appended_.begin + std::size_t(std::min<std::uint64_t>(a.offset, kMaxCount));
    if (a.offset > appended_.end - appended_.begin || appended_.end - at < header_size_)
      src_.fail_at(a.el->begin, what(a) + ": offset " + std::to_string(a.offset) + " is beyond the end of the appended data (truncated file?)");
    const auto* base = reinterpret_cast<const unsigned char*>(src_.data().data());
    const std::uint64_t nbytes = block_header(base + at);
    check_block_size(a, nbytes, count, at, true);
    if (nbytes > appended_.end - at - header_size_)
      src_.fail_byte(at, what(a) + ": its " + std::to_string(nbytes) + " bytes run past the end of the appended data (truncated file?)");
    return base + at + header_size_;
  }

  /// Appends exactly `count` scalar values (tuples times components) to `out`, converted to
  /// T. Sizes are checked against the data present before anything is allocated.
  template <class T>
  void append_values(const ArrayRef& a, std::uint64_t count, std::vector<T>& out) const {
    if (count > kMaxCount) src_.fail_at(a.el->begin, what(a) + ": " + std::to_string(count) + " values is absurdly many");
    const std::size_t old = out.size();
    if (a.format == ArrayRef::Ascii) {
      std::size_t chars = 0;
      for (const auto& [b, e] : a.el->text) chars += e - b;
      if (count > chars / 2 + 1)
        src_.fail_at(a.el->begin, what(a) + ": expected " + std::to_string(count) + " values but its text is only " +
                                      std::to_string(chars) + " characters long");
      out.reserve(old + std::size_t(count));
      ascii_values(a, count, out);
      return;
    }
    if (const unsigned char* raw = raw_bytes(a, count)) {
      out.resize(old + std::size_t(count));
      convert(a, raw, std::size_t(count), out.data() + old);
      return;
    }
    // Base64, inline or appended.
    std::vector<std::pair<std::size_t, std::size_t>> runs;
    std::size_t located;
    if (a.format == ArrayRef::Binary) {
      runs = a.el->text;
      located = runs.empty() ? a.el->begin : runs[0].first;
    } else {
      if (a.offset > appended_.end - appended_.begin)
        src_.fail_at(a.el->begin, what(a) + ": offset " + std::to_string(a.offset) + " is beyond the end of the appended data (truncated file?)");
      runs.emplace_back(appended_.begin + std::size_t(a.offset), appended_.end);
      located = runs[0].first;
    }
    Base64Reader b64(src_, std::move(runs));
    unsigned char header[8];
    b64.read(header_size_, header, what(a));
    const std::uint64_t nbytes = block_header(header);
    check_block_size(a, nbytes, count, located, true);
    if (nbytes / 3 > b64.chars_left() / 4 + 1)
      src_.fail_byte(located, what(a) + ": " + std::to_string(nbytes) + " bytes announced but the base64 text is shorter (truncated file?)");
    std::vector<unsigned char> bytes(static_cast<std::size_t>(nbytes));
    b64.read(std::size_t(nbytes), bytes.data(), what(a));
    out.resize(old + std::size_t(count));
    convert(a, bytes.data(), std::size_t(count), out.data() + old);
  }

  /// Exactly `count` values as T.
  template <class T>
  std::vector<T> values(const ArrayRef& a, std::uint64_t count) const {
    std::vector<T> out;
    append_values(a, count, out);
    return out;
  }

  template <class T>
  void ascii_values(const ArrayRef& a, std::uint64_t count, std::vector<T>& out) const {
    const std::string_view s = src_.data();
    const ScalarInfo& ti = info(a.type);
    std::uint64_t k = 0;
    for (const auto& [b, e] : a.el->text) {
      std::size_t p = b;
      for (;;) {
        while (p < e && is_space(s[p])) ++p;
        if (p >= e) break;
        std::size_t q = p;
        while (q < e && !is_space(s[q])) ++q;
        if (k >= count)
          src_.fail_at(p, what(a) + ": more values than the expected " + std::to_string(count));
        const char* first = s.data() + p;
        const char* last = s.data() + q;
        if (ti.is_float || std::is_same_v<T, double>) {
          double d = 0;
          const auto r = std::from_chars(first, last, d);
          if (r.ec == std::errc::result_out_of_range)
            src_.fail_at(p, what(a) + ": " + quoted(std::string_view(first, std::size_t(last - first))) + " is out of range");
          if (r.ec != std::errc() || r.ptr != last)
            src_.fail_at(p, what(a) + ": " + quoted(std::string_view(first, std::size_t(last - first))) + " is not a number");
          if constexpr (std::is_same_v<T, double>) {
            out.push_back(d);
          } else {
            if (!(d >= -9.2e18 && d <= 9.2e18) || std::trunc(d) != d)
              src_.fail_at(p, what(a) + ": " + quoted(std::string_view(first, std::size_t(last - first))) + " is not an integer");
            out.push_back(T(d));
          }
        } else {
          std::int64_t v = 0;
          const auto r = std::from_chars(first, last, v);
          if (r.ec != std::errc() || r.ptr != last) {
            std::uint64_t u = 0;
            const auto ru = std::from_chars(first, last, u);
            if (ru.ec == std::errc() && ru.ptr == last)
              src_.fail_at(p, what(a) + ": " + quoted(std::string_view(first, std::size_t(last - first))) + " is too large");
            src_.fail_at(p, what(a) + ": " + quoted(std::string_view(first, std::size_t(last - first))) + " is not an integer (" + ti.name + ")");
          }
          out.push_back(T(v));
        }
        ++k;
        p = q;
      }
    }
    if (k != count)
      src_.fail_at(a.el->begin, what(a) + ": " + std::to_string(k) + " values, expected " + std::to_string(count));
  }

  // ----- structure
  const Element* child(const Element& el, std::string_view tag) const {
    for (int c : el.children)
      if (elements_[std::size_t(c)].tag == tag) return &elements_[std::size_t(c)];
    return nullptr;
  }
  const Element* array_named(const Element* el, std::string_view name) const {
    if (!el) return nullptr;
    for (int c : el->children) {
      const Element& d = elements_[std::size_t(c)];
      if (d.tag != "DataArray") continue;
      const std::string* n = d.attribute("Name");
      if (n && *n == name) return &d;
    }
    return nullptr;
  }

  ArrayRef scalar_array(const Element& el) const {
    ArrayRef a = describe(el);
    if (a.components != 1) src_.fail_at(el.begin, what(a) + " must have one component, has " + std::to_string(a.components));
    return a;
  }

  std::vector<std::int64_t> int_field(const Element* container, std::string_view name, std::uint64_t count, bool& found) const {
    const Element* el = array_named(container, name);
    found = el != nullptr;
    if (!el) return {};
    return values<std::int64_t>(scalar_array(*el), count);
  }

  std::vector<int> int32_field(const Element* container, std::string_view name, std::uint64_t count, bool& found) const {
    const Element* el = array_named(container, name);
    found = el != nullptr;
    if (!el) return {};
    const ArrayRef a = scalar_array(*el);
    const std::vector<std::int64_t> v = values<std::int64_t>(a, count);
    std::vector<int> out(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (v[i] < std::numeric_limits<int>::min() || v[i] > std::numeric_limits<int>::max())
        fail_value(a, i, what(a) + ": value " + std::to_string(v[i]) + " does not fit a 32-bit tag");
      out[i] = int(v[i]);
    }
    return out;
  }

  void read_piece(const Element& piece, Mesh& mesh, std::vector<std::int64_t>& node_tags, std::vector<std::int64_t>& cell_tags,
                  bool& has_node_tags, bool& has_cell_tags) {
    const std::uint64_t n = count_attribute(piece, "NumberOfPoints", true);
    const std::uint64_t m = count_attribute(piece, "NumberOfCells", true);
    const std::size_t node_base = mesh.nodes.size();

    // Points.
    if (const Element* pts = child(piece, "Points")) {
      const Element* da = nullptr;
      for (int c : pts->children)
        if (elements_[std::size_t(c)].tag == "DataArray") {
          da = &elements_[std::size_t(c)];
          break;
        }
      if (!da) src_.fail_at(pts->begin, "<Points> has no <DataArray>");
      const ArrayRef a = describe(*da);
      if (a.components != 3) src_.fail_at(da->begin, "the Points DataArray has " + std::to_string(a.components) + " components, not 3");
      const unsigned char* raw = raw_bytes(a, 3 * n);
      if (raw && a.type == Scalar::Float64 && !swap_) {
        // The common case (what dfnkit and VTK write): the bytes are the nodes.
        mesh.nodes.resize(node_base + std::size_t(n));
        std::memcpy(static_cast<void*>(mesh.nodes.data() + node_base), raw, std::size_t(n) * sizeof(Point3));
      } else {
        const std::vector<double> xyz = values<double>(a, 3 * n);
        mesh.nodes.reserve(node_base + std::size_t(n));
        for (std::size_t i = 0; i < std::size_t(n); ++i) mesh.nodes.push_back({xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]});
      }
      for (std::size_t i = node_base; i < mesh.nodes.size(); ++i)
        if (!dfn::kernel::is_finite(mesh.nodes[i])) {
          const Point3& q = mesh.nodes[i];
          const int axis = std::isfinite(q.x) ? (std::isfinite(q.y) ? 2 : 1) : 0;
          fail_value(a, 3 * (i - node_base) + std::size_t(axis), "point " + std::to_string(i - node_base) +
                                                                 " has a non-finite coordinate (" + std::to_string(q[axis]) + ")");
        }
    } else if (n > 0) {
      src_.fail_at(piece.begin, "<Piece> has " + std::to_string(n) + " points but no <Points>");
    }

    // Cells.
    const Element* cells = child(piece, "Cells");
    if (!cells && m > 0) src_.fail_at(piece.begin, "<Piece> has " + std::to_string(m) + " cells but no <Cells>");
    if (cells) {
      auto need = [&](const char* name) {
        const Element* el = array_named(cells, name);
        if (!el) src_.fail_at(cells->begin, std::string("<Cells> has no \"") + name + "\" DataArray");
        return scalar_array(*el);
      };
      const ArrayRef off_a = need("offsets"), types_a = need("types"), conn_a = need("connectivity");
      // Offsets go straight into the mesh (shifted below), types are small.
      const std::size_t first_offset = mesh.cell_offsets.size();
      append_values(off_a, m, mesh.cell_offsets);
      const std::int64_t* offsets = mesh.cell_offsets.data() + first_offset;
      const std::vector<std::int64_t> types = values<std::int64_t>(types_a, m);
      std::int64_t prev = 0;
      const std::size_t first_cell = mesh.cell_types.size();
      mesh.cell_types.reserve(first_cell + std::size_t(m));
      for (std::size_t c = 0; c < std::size_t(m); ++c) {
        CellType t;
        if (!from_vtk_type(int(std::clamp<std::int64_t>(types[c], -1, 1000)), t))
          fail_value(types_a, c, "cell " + std::to_string(c) + " has VTK type " + std::to_string(types[c]) + " (" +
                                     vtk_type_name(types[c]) +
                                     "); dfnkit reads only first-order vertex, line, triangle, quad, tetra, "
                                     "hexahedron, wedge and pyramid cells");
        if (offsets[c] - prev != cell_node_count(t))
          fail_value(off_a, c, "cell " + std::to_string(c) + " (" + vtk_type_name(types[c]) + ") has " +
                                   std::to_string(offsets[c] - prev) + " nodes by its offsets, expected " +
                                   std::to_string(cell_node_count(t)));
        prev = offsets[c];
        mesh.cell_types.push_back(t);
      }
      std::vector<std::int64_t> conn = values<std::int64_t>(conn_a, std::uint64_t(prev));
      for (std::size_t i = 0; i < conn.size(); ++i) {
        if (conn[i] < 0 || std::uint64_t(conn[i]) >= n)
          fail_value(conn_a, i, "connectivity refers to point " + std::to_string(conn[i]) + " but the piece has " +
                                    std::to_string(n) + " points");
        conn[i] += std::int64_t(node_base);
      }
      for (std::size_t c = 0; c < std::size_t(m); ++c)
        if (mesh.cell_types[first_cell + c] == CellType::Prism) {
          const std::size_t b = std::size_t(offsets[c] - 6);
          std::array<std::int64_t, 6> v;
          for (int k = 0; k < 6; ++k) v[std::size_t(k)] = conn[b + std::size_t(kPrismVtk[std::size_t(k)])];
          std::copy(v.begin(), v.end(), conn.begin() + std::ptrdiff_t(b));
        }
      const std::int64_t conn_base = std::int64_t(mesh.cell_nodes.size());
      if (mesh.cell_nodes.empty())
        mesh.cell_nodes = std::move(conn);
      else
        mesh.cell_nodes.insert(mesh.cell_nodes.end(), conn.begin(), conn.end());
      if (conn_base != 0)
        for (std::size_t c = first_offset; c < mesh.cell_offsets.size(); ++c) mesh.cell_offsets[c] += conn_base;
    }

    // Cell and point data.
    const Element* cd = child(piece, "CellData");
    bool found = false;
    std::vector<int> phys = int32_field(cd, "physical", m, found);
    if (!found) phys = int32_field(cd, "gmsh:physical", m, found);
    if (!found) phys.assign(std::size_t(m), 0);
    mesh.cell_physical.insert(mesh.cell_physical.end(), phys.begin(), phys.end());
    std::vector<int> ent = int32_field(cd, "entity", m, found);
    if (!found) ent = int32_field(cd, "gmsh:geometrical", m, found);
    if (!found) ent.assign(std::size_t(m), 0);
    mesh.cell_entity.insert(mesh.cell_entity.end(), ent.begin(), ent.end());
    std::vector<std::int64_t> coarse = int_field(cd, "coarse_id", m, found);
    if (!found) coarse.assign(std::size_t(m), -1);
    for (std::size_t i = 0; i < coarse.size(); ++i)
      if (coarse[i] < -1) fail_value(scalar_array(*array_named(cd, "coarse_id")), i, "coarse_id " + std::to_string(coarse[i]) + " is below -1");
    mesh.cell_coarse_id.insert(mesh.cell_coarse_id.end(), coarse.begin(), coarse.end());
    std::vector<std::int64_t> ctags = int_field(cd, "element_tag", m, has_cell_tags);
    cell_tags.insert(cell_tags.end(), ctags.begin(), ctags.end());
    std::vector<std::int64_t> ntags = int_field(child(piece, "PointData"), "node_tag", n, has_node_tags);
    node_tags.insert(node_tags.end(), ntags.begin(), ntags.end());
  }

  // Physical groups in meshio's convention: an integer array of two values (tag, dim) named
  // after the group. Other field data (time values, strings) is not ours and is skipped.
  void read_field_data(const Element& fd, Mesh& mesh) {
    for (int c : fd.children) {
      const Element& el = elements_[std::size_t(c)];
      if (el.tag != "DataArray") continue;
      const std::string* t = el.attribute("type");
      Scalar s;
      if (!t || !scalar_from_name(*t, s) || info(s).is_float) continue;
      const ArrayRef a = describe(el);
      const std::uint64_t tuples = count_attribute(el, "NumberOfTuples", false, 0);
      if (tuples * std::uint64_t(a.components) != 2) continue;
      const std::vector<std::int64_t> v = values<std::int64_t>(a, 2);
      if (v[1] < 0 || v[1] > 3 || v[0] < std::numeric_limits<int>::min() || v[0] > std::numeric_limits<int>::max())
        src_.fail_at(el.begin, "field data " + quoted(a.name) + " = (" + std::to_string(v[0]) + ", " + std::to_string(v[1]) +
                                   ") is not a physical group (tag, dimension 0..3)");
      for (const PhysicalGroup& g : mesh.physical_groups)
        if (g.dim == int(v[1]) && g.tag == int(v[0]))
          src_.fail_at(el.begin, "physical group (dimension " + std::to_string(v[1]) + ", tag " + std::to_string(v[0]) +
                                     ") is given twice: " + quoted(g.name) + " and " + quoted(a.name));
      mesh.physical_groups.push_back({int(v[1]), int(v[0]), a.name});
    }
  }

  Source src_;
  std::vector<Element> elements_;
  Appended appended_;
  bool swap_ = false;
  std::size_t header_size_ = 4;  // VTK's default header type is UInt32
};

}  // namespace

void write_vtu(const Mesh& mesh, std::ostream& out, const VtuWriteOptions& options) {
  VtuWriter(mesh, out, options).run();
}

void write_vtu(const Mesh& mesh, const std::string& path, const VtuWriteOptions& options) {
  check_writable(mesh);  // before creating any file
  AtomicOutputFile file(path);
  try {
    write_vtu(mesh, file.stream(), options);
  } catch (const FileError&) {
    throw FileError(path + ": write failed");
  }
  file.commit();
}

Mesh read_vtu_buffer(std::string_view data, const std::string& name) {
  try {
    return VtuReader(data, name).run();
  } catch (const std::bad_alloc&) {
    throw ParseError(name, 0, "not enough memory for the sizes this file announces");
  } catch (const std::length_error&) {
    throw ParseError(name, 0, "the sizes this file announces are too large");
  }
}

Mesh read_vtu(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path + ": cannot open for reading: " + std::strerror(errno));
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw FileError(path + ": cannot read (not a regular file?)");
  in.seekg(0, std::ios::beg);
  std::string data(std::size_t(size), '\0');
  if (size > 0 && !in.read(data.data(), size)) throw FileError(path + ": read failed");
  return read_vtu_buffer(data, path);
}

}  // namespace dfn::io
