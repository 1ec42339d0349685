// VTK XML UnstructuredGrid (.vtu) reader (see vtu.h for what is read).
//
// The file is mapped and scanned once as XML (vtu_xml.h); DataArrays are then decoded from
// where they lie: raw appended data is converted in place (copied once when it is already
// the mesh's layout), base64 decoded in one pass, ASCII parsed with std::from_chars.

#include "dfnkit/io/vtu.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>
#include <system_error>
#include <type_traits>
#include <utility>
#include <vector>

#include "dfnkit/io/parse_error.h"
#include "dfnkit/kernel/check.h"
#include "base64.h"
#include "mapped_file.h"
#include "vtu_common.h"
#include "vtu_xml.h"
#include "vtu_zlib.h"

namespace dfn::io {

namespace {

using namespace detail;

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

// The bytes of a compressed array in raw appended data, read in place.
class RawBytes final : public ByteReader {
 public:
  RawBytes(const unsigned char* p, std::size_t n, const ArrayPlace& place) : p_(p), left_(n), place_(place) {}
  const unsigned char* next(std::size_t n) override {
    if (n > left_)
      place_.src.fail_byte(place_.at, place_.what + ": its compressed data runs past the end of the appended data (truncated file?)");
    const unsigned char* p = p_;
    p_ += n;
    left_ -= n;
    return p;
  }
  std::uint64_t left_bound() const override { return left_; }

 private:
  const unsigned char* p_;
  std::size_t left_;
  const ArrayPlace& place_;
};

// The bytes of a compressed array in base64 text, decoded as they are asked for.
class Base64Bytes final : public ByteReader {
 public:
  Base64Bytes(Base64Decoder& b64, const ArrayPlace& place) : b64_(b64), place_(place) {}
  const unsigned char* next(std::size_t n) override {
    if (n > left_bound())
      place_.src.fail_byte(place_.at, place_.what + ": its compressed data runs past the end of the base64 text (truncated file?)");
    buf_.resize(n);
    b64_.read(n, buf_.data(), place_.what);
    return buf_.data();
  }
  std::uint64_t left_bound() const override { return b64_.chars_left() / 4 * 3 + 3; }

 private:
  Base64Decoder& b64_;
  const ArrayPlace& place_;
  std::vector<unsigned char> buf_;
};

class VtuReader {
 public:
  VtuReader(std::string_view data, const std::string& name) : src_(data, name) {}

  Mesh run() {
    elements_ = scan_xml(src_, appended_);
    const Element* grid = read_root(elements_[0]);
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
  // <VTKFile>: what it holds and how its binary data is laid out; returns its one grid.
  const Element* read_root(const Element& root) {
    if (root.tag != "VTKFile") src_.fail_at(root.begin, "the top element is <" + std::string(root.tag) + ">, not <VTKFile>: not a .vtu file");
    const std::string* type = root.attribute("type");
    if (!type) src_.fail_at(root.begin, "<VTKFile> has no type attribute");
    if (*type != "UnstructuredGrid")
      src_.fail_at(root.begin, "this is a VTK " + *type + " file; dfnkit reads only UnstructuredGrid (.vtu)");
    if (const std::string* comp = root.attribute("compressor"); comp && !comp->empty()) {
      if (*comp != "vtkZLibDataCompressor")
        src_.fail_at(root.begin, "compressed VTU data (compressor=" + quoted(*comp) +
                                     ") is not supported; dfnkit reads vtkZLibDataCompressor (zlib) or no compression "
                                     "(meshio: compression=\"zlib\" or None; ParaView/VTK: compressor type ZLib or None)");
      compressed_ = true;
    }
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
    return grid;
  }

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
    if (compressed_ && a.format != ArrayRef::Ascii) src_.fail_byte(data_start(a), msg + " (in compressed data)");
    if (a.format == ArrayRef::AppendedData && appended_.raw)
      src_.fail_byte(appended_.begin + a.offset + header_size_ + i * size, msg);
    if (a.format == ArrayRef::Ascii) {
      std::size_t k = 0;
      for (const auto& [b, e] : a.el->text)
        for (std::size_t p = b; p < e;) {
          while (p < e && is_xml_space(src_.data()[p])) ++p;
          if (p >= e) break;
          if (k++ == i) src_.fail_at(p, msg);
          while (p < e && !is_xml_space(src_.data()[p])) ++p;
        }
      src_.fail_at(a.el->begin, msg);
    }
    // Base64: about where the value's characters are.
    src_.fail_byte(data_start(a) + (header_size_ + i * size) * 4 / 3, msg);
  }

  // Where a binary array's data begins: its text, or its place in the appended data.
  std::size_t data_start(const ArrayRef& a) const {
    if (a.format == ArrayRef::Binary) return a.el->text.empty() ? a.el->begin : a.el->text[0].first;
    return appended_.begin + std::size_t(std::min<std::uint64_t>(a.offset, appended_.end - appended_.begin));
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
    if (a.format != ArrayRef::AppendedData || !appended_.raw || compressed_) return nullptr;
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
    const std::vector<unsigned char> bytes = compressed_ ? compressed_bytes(a, count) : base64_bytes(a, count);
    out.resize(old + std::size_t(count));
    convert(a, bytes.data(), std::size_t(count), out.data() + old);
  }

  /// A decoder of a base64 array's text, inline or appended.
  Base64Decoder base64_decoder(const ArrayRef& a) const {
    TextRuns runs;
    if (a.format == ArrayRef::Binary) {
      runs = a.el->text;
    } else {
      if (a.offset > appended_.end - appended_.begin)
        src_.fail_at(a.el->begin, what(a) + ": offset " + std::to_string(a.offset) + " is beyond the end of the appended data (truncated file?)");
      runs.emplace_back(appended_.begin + std::size_t(a.offset), appended_.end);
    }
    return Base64Decoder(src_.data(), src_.name(), std::move(runs));
  }

  /// The inflated bytes of a compressed binary array (inline or appended, raw or base64) of
  /// `count` values; the header is checked against `count` before anything is allocated.
  std::vector<unsigned char> compressed_bytes(const ArrayRef& a, std::uint64_t count) const {
    const std::uint64_t want = count * std::uint64_t(info(a.type).size);
    const std::string w = what(a);
    const ArrayPlace place{src_, data_start(a), w};
    std::vector<unsigned char> out;
    auto inflate_from = [&](ByteReader& in) {
      const CompressedHeader h = read_compressed_header(in, header_size_, swap_, want, place);
      out.resize(std::size_t(want));
      inflate_blocks(in, h, out.data(), place);
    };
    if (a.format == ArrayRef::AppendedData && appended_.raw) {
      if (a.offset > appended_.end - appended_.begin)
        src_.fail_at(a.el->begin, w + ": offset " + std::to_string(a.offset) + " is beyond the end of the appended data (truncated file?)");
      RawBytes in(reinterpret_cast<const unsigned char*>(src_.data().data()) + place.at, appended_.end - place.at, place);
      inflate_from(in);
    } else {
      Base64Decoder b64 = base64_decoder(a);
      Base64Bytes in(b64, place);
      inflate_from(in);
    }
    return out;
  }

  /// The decoded block of a base64 array, inline or appended, of `count` values.
  std::vector<unsigned char> base64_bytes(const ArrayRef& a, std::uint64_t count) const {
    Base64Decoder b64 = base64_decoder(a);
    const std::size_t located = data_start(a);
    unsigned char header[8];
    b64.read(header_size_, header, what(a));
    const std::uint64_t nbytes = block_header(header);
    check_block_size(a, nbytes, count, located, true);
    if (nbytes / 3 > b64.chars_left() / 4 + 1)
      src_.fail_byte(located, what(a) + ": " + std::to_string(nbytes) + " bytes announced but the base64 text is shorter (truncated file?)");
    std::vector<unsigned char> bytes(static_cast<std::size_t>(nbytes));
    b64.read(std::size_t(nbytes), bytes.data(), what(a));
    return bytes;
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
        while (p < e && is_xml_space(s[p])) ++p;
        if (p >= e) break;
        std::size_t q = p;
        while (q < e && !is_xml_space(s[q])) ++q;
        if (k >= count)
          src_.fail_at(p, what(a) + ": more values than the expected " + std::to_string(count));
        out.push_back(ascii_value<T>(a, ti, p, s.data() + p, s.data() + q));
        ++k;
        p = q;
      }
    }
    if (k != count)
      src_.fail_at(a.el->begin, what(a) + ": " + std::to_string(k) + " values, expected " + std::to_string(count));
  }

  // The number in [first, last), at offset p of the text, as T: read as a double for
  // floating-point arrays (or when T is double), else as an integer.
  template <class T>
  T ascii_value(const ArrayRef& a, const ScalarInfo& ti, std::size_t p, const char* first, const char* last) const {
    auto token = [&] { return quoted(std::string_view(first, std::size_t(last - first))); };
    if (ti.is_float || std::is_same_v<T, double>) {
      double d = 0;
      const auto r = std::from_chars(first, last, d);
      if (r.ec == std::errc::result_out_of_range) src_.fail_at(p, what(a) + ": " + token() + " is out of range");
      if (r.ec != std::errc() || r.ptr != last) src_.fail_at(p, what(a) + ": " + token() + " is not a number");
      if constexpr (std::is_same_v<T, double>) {
        return d;
      } else {
        if (!(d >= -9.2e18 && d <= 9.2e18) || std::trunc(d) != d)
          src_.fail_at(p, what(a) + ": " + token() + " is not an integer");
        return T(d);
      }
    }
    std::int64_t v = 0;
    const auto r = std::from_chars(first, last, v);
    if (r.ec != std::errc() || r.ptr != last) {
      std::uint64_t u = 0;
      const auto ru = std::from_chars(first, last, u);
      if (ru.ec == std::errc() && ru.ptr == last) src_.fail_at(p, what(a) + ": " + token() + " is too large");
      src_.fail_at(p, what(a) + ": " + token() + " is not an integer (" + ti.name + ")");
    }
    return T(v);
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

  // A <Piece>: its points, cells and data are appended to the mesh (nodes numbered after
  // those of earlier pieces); its tags, when it has them, to node_tags and cell_tags.
  void read_piece(const Element& piece, Mesh& mesh, std::vector<std::int64_t>& node_tags, std::vector<std::int64_t>& cell_tags,
                  bool& has_node_tags, bool& has_cell_tags) {
    const std::uint64_t n = count_attribute(piece, "NumberOfPoints", true);
    const std::uint64_t m = count_attribute(piece, "NumberOfCells", true);
    const std::size_t node_base = mesh.nodes.size();
    read_points(piece, n, mesh);
    const Element* cells = child(piece, "Cells");
    if (!cells && m > 0) src_.fail_at(piece.begin, "<Piece> has " + std::to_string(m) + " cells but no <Cells>");
    if (cells) read_cells(*cells, n, m, node_base, mesh);
    const Element* cd = child(piece, "CellData");
    read_cell_data(cd, m, mesh);
    std::vector<std::int64_t> ctags = int_field(cd, "element_tag", m, has_cell_tags);
    cell_tags.insert(cell_tags.end(), ctags.begin(), ctags.end());
    std::vector<std::int64_t> ntags = int_field(child(piece, "PointData"), "node_tag", n, has_node_tags);
    node_tags.insert(node_tags.end(), ntags.begin(), ntags.end());
  }

  void read_points(const Element& piece, std::uint64_t n, Mesh& mesh) {
    const Element* pts = child(piece, "Points");
    if (!pts) {
      if (n > 0) src_.fail_at(piece.begin, "<Piece> has " + std::to_string(n) + " points but no <Points>");
      return;
    }
    const Element* da = child(*pts, "DataArray");
    if (!da) src_.fail_at(pts->begin, "<Points> has no <DataArray>");
    const ArrayRef a = describe(*da);
    if (a.components != 3) src_.fail_at(da->begin, "the Points DataArray has " + std::to_string(a.components) + " components, not 3");
    const std::size_t node_base = mesh.nodes.size();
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
  }

  // <Cells>: offsets go straight into the mesh (shifted to follow earlier pieces), types are
  // checked against them, connectivity is checked, renumbered and put in mesh.h's order.
  void read_cells(const Element& cells, std::uint64_t n, std::uint64_t m, std::size_t node_base, Mesh& mesh) {
    auto need = [&](const char* name) {
      const Element* el = array_named(&cells, name);
      if (!el) src_.fail_at(cells.begin, std::string("<Cells> has no \"") + name + "\" DataArray");
      return scalar_array(*el);
    };
    const ArrayRef off_a = need("offsets"), types_a = need("types"), conn_a = need("connectivity");
    const std::size_t first_offset = mesh.cell_offsets.size();
    append_values(off_a, m, mesh.cell_offsets);
    const std::int64_t* offsets = mesh.cell_offsets.data() + first_offset;
    const std::size_t first_cell = mesh.cell_types.size();
    const std::int64_t nodes = read_cell_types(types_a, off_a, m, offsets, mesh);
    std::vector<std::int64_t> conn = values<std::int64_t>(conn_a, std::uint64_t(nodes));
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

  // Appends the m cell types, each checked against the node count its offsets give; returns
  // the piece's number of connectivity entries.
  std::int64_t read_cell_types(const ArrayRef& types_a, const ArrayRef& off_a, std::uint64_t m,
                               const std::int64_t* offsets, Mesh& mesh) {
    const std::vector<std::int64_t> types = values<std::int64_t>(types_a, m);
    std::int64_t prev = 0;
    mesh.cell_types.reserve(mesh.cell_types.size() + std::size_t(m));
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
    return prev;
  }

  // Physical and entity tags (dfnkit's names, else meshio's gmsh: ones) and coarse ids.
  void read_cell_data(const Element* cd, std::uint64_t m, Mesh& mesh) {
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
  bool compressed_ = false;  // binary arrays are zlib-compressed (vtu_zlib.h)
  std::size_t header_size_ = 4;  // VTK's default header type is UInt32
};

}  // namespace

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
  const MappedFile file(path);
  if (file.failure() == MappedFile::Failure::Open)
    throw FileError(path + ": cannot open for reading: " + std::strerror(file.error()));
  if (file.failure() == MappedFile::Failure::Read) throw FileError(path + ": read failed");
  return read_vtu_buffer(file.view(), path);
}

}  // namespace dfn::io
