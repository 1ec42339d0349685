// Legacy VTK (.vtk) writer (see vtk_legacy.h for what is written). Values go through the
// output buffer in chunks: text formatted with std::to_chars, binary stored big-endian.

#include "dfnkit/io/vtk_legacy.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <limits>
#include <ostream>
#include <string>
#include <system_error>
#include <type_traits>

#include "dfnkit/io/atomic_file.h"
#include "dfnkit/io/parse_error.h"
#include "dfnkit/kernel/check.h"
#include "dfnkit/kernel/error.h"
#include "mesh_writable.h"
#include "output_buffer.h"
#include "vtu_common.h"
#include "write_progress.h"

namespace dfn::io {

namespace {

using namespace detail;

constexpr const char* kFormat = ".vtk";
constexpr std::size_t kChunk = std::size_t(1) << 14;  // values per request for room
constexpr std::uint64_t kInt32Max = std::uint64_t(std::numeric_limits<std::int32_t>::max());

void check_vtk_writable(const Mesh& m) {
  check_writable(m, kFormat);
  for (std::size_t i = 0; i < m.node_count(); ++i)
    if (!dfn::kernel::is_finite(m.nodes[i]))
      reject_unwritable(kFormat, "node " + std::to_string(i) + " has a non-finite coordinate");
  // Version 4.2 stores CELLS (and so node indices) as 32-bit integers.
  if (m.node_count() > kInt32Max || m.cell_count() + m.cell_nodes.size() > kInt32Max)
    reject_unwritable(kFormat, "its " + std::to_string(m.node_count()) + " nodes and " + std::to_string(m.cell_count()) +
                                   " cells exceed a legacy file's 32-bit CELLS; write a .vtu");
  for (const PhysicalGroup& g : m.physical_groups) {
    if (g.name.empty()) reject_unwritable(kFormat, "a physical group has an empty name, which a legacy field array cannot have");
    if (g.dim < 0 || g.dim > 3)
      reject_unwritable(kFormat, "physical group " + quoted(g.name) + " has dimension " + std::to_string(g.dim));
  }
}

// A name as one legacy token: VTK's encoding (vtkDataWriter::EncodeString).
std::string encode_name(const std::string& s) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string out;
  for (char ch : s) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (c < 33 || c > 126 || c == '"' || c == '%') {
      out += '%';
      out += kHex[c >> 4];
      out += kHex[c & 15];
    } else {
      out += ch;
    }
  }
  return out;
}

template <class T>
void store_big_endian(char* o, T v) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if constexpr (std::endian::native == std::endian::little) std::reverse(b, b + sizeof(T));
  std::memcpy(o, b, sizeof(T));
}

template <class T>
char* format(char* p, T v) {
  // 32 characters hold any int64 and the shortest exact digits of any double.
  std::to_chars_result r;
  if constexpr (sizeof(T) == 1)
    r = std::to_chars(p, p + 32, int(v));
  else
    r = std::to_chars(p, p + 32, v);
  DFN_ASSERT(r.ec == std::errc(), "32 characters hold any value");
  return r.ptr;
}

class VtkLegacyWriter {
 public:
  VtkLegacyWriter(const Mesh& m, std::ostream& os, const VtkLegacyWriteOptions& opt)
      : m_(m), out_(&os, "write failed (vtk output stream)"), binary_(opt.binary),
        progress_(total_values(m), opt.progress) {}

  void run() {
    out_.put("# vtk DataFile Version 4.2\ndfnkit mesh\n");
    out_.put(binary_ ? "BINARY\n" : "ASCII\n");
    out_.put("DATASET UNSTRUCTURED_GRID\n");
    groups();
    out_.put("POINTS " + std::to_string(m_.node_count()) + " double\n");
    values<double>(3 * m_.node_count(), 3, [&](std::size_t i) { return m_.nodes[i / 3][int(i % 3)]; });
    cells();
    out_.put("CELL_TYPES " + std::to_string(m_.cell_count()) + "\n");
    values<std::int32_t>(m_.cell_count(), 12, [&](std::size_t c) { return std::int32_t(vtk_type(m_.cell_types[c])); });
    cell_data();
    if (!m_.node_tags.empty()) {
      out_.put("POINT_DATA " + std::to_string(m_.node_count()) + "\nFIELD FieldData 1\n");
      field_array<std::int64_t>("node_tag", m_.node_count(), [&](std::size_t i) { return m_.node_tags[i]; });
    }
    out_.finish();
    progress_.finish();
  }

 private:
  static std::uint64_t total_values(const Mesh& m) {
    return 3 * std::uint64_t(m.node_count()) + m.cell_nodes.size() + 7 * std::uint64_t(m.cell_count()) +
           m.node_tags.size();
  }

  static const char* type_name(std::int64_t) { return "vtktypeint64"; }
  static const char* type_name(std::int32_t) { return "int"; }
  static const char* type_name(std::uint8_t) { return "unsigned_char"; }

  // n values of type T, get(i) the i-th; per_line of them a line in ASCII. Binary data ends
  // with a newline before the next keyword, as VTK writes it.
  template <class T, class Get>
  void values(std::size_t n, int per_line, Get&& get) {
    for (std::size_t first = 0; first < n; first += kChunk) {  // bounded: n values
      const std::size_t count = std::min(kChunk, n - first);
      char* o = out_.room(count * (binary_ ? sizeof(T) : 33));
      for (std::size_t i = first; i < first + count; ++i) {
        const T v = T(get(i));
        if (binary_) {
          store_big_endian(o, v);
          o += sizeof(T);
        } else {
          o = format(o, v);
          *o++ = (i + 1) % std::size_t(per_line) == 0 || i + 1 == n ? '\n' : ' ';
        }
      }
      out_.done(o);
      progress_.advance(count);
    }
    if (binary_) out_.put("\n");
  }

  // A 64-bit array goes out as int when every value fits: readers of 4.2 that do not know
  // vtktypeint64 (meshio 5.0) read it then, and the file is smaller.
  template <class T, class Get>
  void field_array(const char* name, std::size_t n, Get&& get) {
    if constexpr (std::is_same_v<T, std::int64_t>) {
      bool fits = true;
      for (std::size_t i = 0; i < n && fits; ++i) {
        const std::int64_t v = get(i);
        fits = v >= std::numeric_limits<std::int32_t>::min() && v <= std::numeric_limits<std::int32_t>::max();
      }
      if (fits) return field_array<std::int32_t>(name, n, get);
    }
    out_.put(std::string(name) + " 1 " + std::to_string(n) + " " + type_name(T()) + "\n");
    values<T>(n, 12, get);
  }

  // Physical groups: dataset field data, (tag, dim) per group.
  void groups() {
    if (m_.physical_groups.empty()) return;
    out_.put("FIELD FieldData " + std::to_string(m_.physical_groups.size()) + "\n");
    for (const PhysicalGroup& g : m_.physical_groups) {
      out_.put(encode_name(g.name) + " 2 1 int\n");
      const std::int32_t v[2] = {g.tag, g.dim};
      values<std::int32_t>(2, 2, [&](std::size_t i) { return v[i]; });
    }
  }

  // CELLS: per cell its node count, then its nodes (VTK's order for prisms).
  void cells() {
    const std::size_t cells = m_.cell_count();
    out_.put("CELLS " + std::to_string(cells) + " " + std::to_string(cells + m_.cell_nodes.size()) + "\n");
    for (std::size_t first = 0; first < cells; first += kChunk) {  // bounded: the cells
      const std::size_t count = std::min(kChunk, cells - first);
      std::size_t room = 0;
      for (std::size_t c = first; c < first + count; ++c) room += std::size_t(m_.cell_size(c)) + 1;
      char* o = out_.room(room * (binary_ ? 4 : 12));
      for (std::size_t c = first; c < first + count; ++c) {
        const int k = m_.cell_size(c);
        const std::int64_t* nodes = m_.cell(c);
        const bool prism = m_.cell_types[c] == CellType::Prism;
        for (int j = -1; j < k; ++j) {
          const std::int32_t v = j < 0 ? k : std::int32_t(nodes[prism ? kPrismVtk[std::size_t(j)] : j]);
          if (binary_) {
            store_big_endian(o, v);
            o += 4;
          } else {
            o = format(o, v);
            *o++ = j + 1 == k ? '\n' : ' ';
          }
        }
      }
      out_.done(o);
      progress_.advance(room);
    }
    if (binary_) out_.put("\n");
  }

  void cell_data() {
    const std::size_t c = m_.cell_count();
    const int arrays = m_.cell_tags.empty() ? 4 : 5;
    out_.put("CELL_DATA " + std::to_string(c) + "\nFIELD FieldData " + std::to_string(arrays) + "\n");
    const bool coarse = !m_.cell_coarse_id.empty();
    field_array<std::int64_t>("coarse_id", c, [&](std::size_t i) { return coarse ? m_.cell_coarse_id[i] : std::int64_t(-1); });
    field_array<std::int32_t>("physical", c, [&](std::size_t i) { return m_.cell_physical[i]; });
    field_array<std::uint8_t>("dim", c, [&](std::size_t i) { return cell_dimension(m_.cell_types[i]); });
    field_array<std::int32_t>("entity", c, [&](std::size_t i) { return m_.cell_entity[i]; });
    if (!m_.cell_tags.empty()) field_array<std::int64_t>("element_tag", c, [&](std::size_t i) { return m_.cell_tags[i]; });
  }

  const Mesh& m_;
  OutputBuffer out_;
  bool binary_;
  Progress progress_;
};

}  // namespace

void write_vtk_legacy(const Mesh& mesh, std::ostream& out, const VtkLegacyWriteOptions& options) {
  check_vtk_writable(mesh);
  DFN_PRECONDITION(mesh.is_valid(), "write_vtk_legacy takes a valid mesh (Mesh::is_valid)");
  VtkLegacyWriter(mesh, out, options).run();
}

void write_vtk_legacy(const Mesh& mesh, const std::string& path, const VtkLegacyWriteOptions& options) {
  check_vtk_writable(mesh);  // before creating any file
  AtomicOutputFile file(path);
  try {
    write_vtk_legacy(mesh, file.stream(), options);
  } catch (const FileError&) {
    throw FileError(path + ": write failed");
  }
  file.commit();
}

}  // namespace dfn::io
