#include "dfnkit/io/exodus.h"
#include "dfnkit/io/temporary_files.h"

#include <exodusII.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <new>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

#include "dfnkit/io/parse_error.h"
#include "dfnkit/kernel/check.h"
#include "dfnkit/kernel/error.h"
#include "exodus_sets.h"
#include "mesh_writable.h"

namespace dfn::io {

namespace {

using dfn::kernel::InputError;

constexpr const char* kOrderMapName = "dfnkit_cell_order";
constexpr int kMaxName = 255;  // netCDF's NC_MAX_NAME less the terminator

// The exodusII library keeps its last error in global state; this reads it for a message.
std::string library_message() {
  const char* msg = nullptr;
  const char* func = nullptr;
  int code = 0;
  ex_get_err(&msg, &func, &code);
  std::string m = msg && *msg ? msg : "no message";
  while (!m.empty() && (m.back() == '\n' || m.back() == ' ')) m.pop_back();
  return m;
}

// Exodus element type names dfnkit writes (first-order; meshio and ParaView know them all).
const char* exodus_type(CellType t) {
  switch (t) {
    case CellType::Point: return "SPHERE";
    case CellType::Line: return "BAR2";
    case CellType::Triangle: return "TRI3";
    case CellType::Quadrangle: return "QUAD4";
    case CellType::Tetrahedron: return "TETRA";
    case CellType::Hexahedron: return "HEX8";
    case CellType::Prism: return "WEDGE";
    case CellType::Pyramid: return "PYRAMID";
  }
  return "UNKNOWN";
}

// An Exodus element type name as others write it: a base name and an optional node count.
bool cell_type_from_exodus(const std::string& name, CellType& out) {
  std::string up;
  for (char c : name)
    if (!std::isspace(static_cast<unsigned char>(c))) up += char(std::toupper(static_cast<unsigned char>(c)));
  std::size_t digits = up.size();
  while (digits > 0 && std::isdigit(static_cast<unsigned char>(up[digits - 1]))) --digits;
  const std::string base = up.substr(0, digits);
  struct Alias {
    const char* base;
    CellType type;
  };
  static const Alias kAliases[] = {
      {"TETRA", CellType::Tetrahedron}, {"TET", CellType::Tetrahedron},   {"HEX", CellType::Hexahedron},
      {"HEXAHEDRON", CellType::Hexahedron}, {"WEDGE", CellType::Prism},   {"PYRAMID", CellType::Pyramid},
      {"PYRA", CellType::Pyramid},      {"TRI", CellType::Triangle},      {"TRIANGLE", CellType::Triangle},
      {"TRISHELL", CellType::Triangle}, {"QUAD", CellType::Quadrangle},   {"SHELL", CellType::Quadrangle},
      {"BAR", CellType::Line},          {"BEAM", CellType::Line},         {"TRUSS", CellType::Line},
      {"EDGE", CellType::Line},         {"SPHERE", CellType::Point},      {"CIRCLE", CellType::Point},
      {"POINT", CellType::Point},
  };
  for (const Alias& a : kAliases)
    if (base == a.base) return out = a.type, true;
  return false;
}

using detail::default_block_name;

// A path for the library to write, beside the target, removed unless released.
class TemporaryPath {
 public:
  explicit TemporaryPath(const std::string& target) {
    std::random_device rd;
    path_ = target + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(rd() % 1000000);
    handle_ = register_temporary(path_);  // removed on SIGINT/SIGTERM too (temporary_files.h)
  }
  ~TemporaryPath() {
    if (!released_) std::remove(path_.c_str());
    unregister_temporary(handle_);
  }
  TemporaryPath(const TemporaryPath&) = delete;
  TemporaryPath& operator=(const TemporaryPath&) = delete;
  const std::string& path() const { return path_; }
  void release() {
    released_ = true;
    unregister_temporary(handle_);
    handle_ = -1;
  }

 private:
  std::string path_;
  int handle_ = -1;
  bool released_ = false;
};

// An open Exodus file; closed on destruction. Library errors become FileError (writing) or
// ParseError (reading), naming the call and the file.
class ExodusFile {
 public:
  ExodusFile(std::string path, bool writing) : path_(std::move(path)), writing_(writing) {}
  ~ExodusFile() {
    if (id_ >= 0) ex_close(id_);
  }
  ExodusFile(const ExodusFile&) = delete;
  ExodusFile& operator=(const ExodusFile&) = delete;

  void set_id(int id) { id_ = id; }
  int id() const { return id_; }

  /// Checks a return code: negative is an error, positive a warning (an error too: dfnkit
  /// never asks for what the library would only warn about).
  void check(int rc, const char* call) const {
    if (rc != 0) fail(call);
  }
  [[noreturn]] void fail(const char* call) const {
    const std::string m = std::string(call) + " failed: " + library_message();
    if (writing_) throw FileError(path_ + ": " + m);
    throw ParseError(path_, 0, m);
  }
  void close() {
    const int id = id_;
    id_ = -1;
    check(ex_close(id), "ex_close");
  }

 private:
  std::string path_;
  bool writing_;
  int id_ = -1;
};

// ---------------------------------------------------------------------------------------
// Writing.

// The common checks, then Exodus' limit on names.
void check_exodus_writable(const Mesh& m) {
  constexpr const char* kFormat = "Exodus II";
  detail::check_writable(m, kFormat);
  for (const PhysicalGroup& g : m.physical_groups)
    if (g.name.size() > std::size_t(kMaxName))
      detail::reject_unwritable(kFormat, "physical group name \"" + g.name.substr(0, 40) + "...\" is longer than Exodus' " +
                                             std::to_string(kMaxName) + " characters");
}

struct Block {
  CellType type;
  int physical;
  std::int64_t id = 0;
  std::string name;
  std::vector<std::size_t> cells;  // indices into the mesh, in mesh order
};

std::vector<Block> make_blocks(const Mesh& m) {
  std::vector<Block> blocks;
  std::map<std::pair<int, int>, std::size_t> index;  // (type, physical) -> block
  std::pair<int, int> last_key{-1, 0};
  std::size_t last = 0;
  for (std::size_t c = 0; c < m.cell_count(); ++c) {
    const std::pair<int, int> key{int(m.cell_types[c]), m.cell_physical[c]};
    if (key != last_key || blocks.empty()) {
      auto [it, inserted] = index.try_emplace(key, blocks.size());
      if (inserted) blocks.push_back({m.cell_types[c], m.cell_physical[c], 0, {}, {}});
      last = it->second;
      last_key = key;
    }
    blocks[last].cells.push_back(c);
  }
  // Ids: the physical tag when it is positive and names this block only; else fresh ids
  // above every tag (so they collide with none).
  std::map<int, int> uses;
  int max_tag = 0;
  for (const Block& b : blocks) {
    ++uses[b.physical];
    max_tag = std::max(max_tag, b.physical);
  }
  std::int64_t next = std::int64_t(max_tag) + 1;
  for (Block& b : blocks) {
    b.id = (b.physical > 0 && uses[b.physical] == 1) ? b.physical : next++;
    const int dim = cell_dimension(b.type);
    for (const PhysicalGroup& g : m.physical_groups)
      if (g.dim == dim && g.tag == b.physical && !g.name.empty()) {
        b.name = g.name;
        break;
      }
    if (b.name.empty()) b.name = default_block_name(dim, b.physical);
  }
  return blocks;
}

// Defines side sets or node sets, all in one definition pass (ex_put_set_param would
// reopen the definitions once per set, and classic netCDF then moves all data written so far).
void define_sets(const ExodusFile& f, ex_entity_type type, const std::vector<detail::ExodusSet>& sets) {
  if (sets.empty()) return;
  std::vector<ex_set> defs;
  defs.reserve(sets.size());
  for (const detail::ExodusSet& s : sets)
    defs.push_back({s.id, type, std::int64_t(s.entries.size()), 0, nullptr, nullptr, nullptr});
  f.check(ex_put_sets(f.id(), defs.size(), defs.data()), "ex_put_sets");
}

// The sets' entries and names (the groups' names: ss_names, ns_names).
void write_set_data(const ExodusFile& f, ex_entity_type type, const std::vector<detail::ExodusSet>& sets) {
  if (sets.empty()) return;
  const int id = f.id();
  for (const detail::ExodusSet& s : sets)
    f.check(ex_put_set(id, type, s.id, s.entries.data(), s.sides.empty() ? nullptr : s.sides.data()), "ex_put_set");
  std::vector<const char*> names;
  for (const detail::ExodusSet& s : sets) names.push_back(s.name.c_str());
  f.check(ex_put_names(id, type, const_cast<char**>(names.data())), "ex_put_names (sets)");
}

// The element variables coarse_id, physical and dim, and entity when any is nonzero, at one
// time step (t = 0): their definitions, then their values.
int variable_count(const Mesh& m) {
  return std::any_of(m.cell_entity.begin(), m.cell_entity.end(), [](int e) { return e != 0; }) ? 4 : 3;
}

void define_variables(const ExodusFile& f, const Mesh& m, const std::vector<Block>& blocks) {
  if (blocks.empty()) return;
  const int id = f.id(), nvars = variable_count(m);
  const char* vars[4] = {"coarse_id", "physical", "dim", "entity"};
  std::vector<int> truth(blocks.size() * std::size_t(nvars), 1);
  f.check(ex_put_all_var_param(id, 0, 0, nvars, truth.data(), 0, nullptr, 0, nullptr), "ex_put_all_var_param");
  f.check(ex_put_variable_names(id, EX_ELEM_BLOCK, nvars, const_cast<char**>(vars)), "ex_put_variable_names");
}

void write_variable_values(const ExodusFile& f, const Mesh& m, const std::vector<Block>& blocks) {
  if (blocks.empty()) return;
  const int id = f.id(), nvars = variable_count(m);
  const double time = 0.0;
  f.check(ex_put_time(id, 1, &time), "ex_put_time");
  std::vector<double> v;
  for (const Block& b : blocks) {
    for (int var = 1; var <= nvars; ++var) {
      v.clear();
      for (std::size_t cell : b.cells) {
        switch (var) {
          case 1: v.push_back(m.cell_coarse_id.empty() ? -1.0 : double(m.cell_coarse_id[cell])); break;
          case 2: v.push_back(double(b.physical)); break;
          case 3: v.push_back(double(cell_dimension(b.type))); break;
          default: v.push_back(double(m.cell_entity[cell])); break;
        }
      }
      f.check(ex_put_var(id, 1, EX_ELEM_BLOCK, var, b.id, std::int64_t(v.size()), v.data()), "ex_put_var");
    }
  }
}

void write_exodus_to(const Mesh& m, const std::string& target, const std::string& tmp) {
  const std::vector<Block> blocks = make_blocks(m);
  const std::size_t n = m.node_count(), c = m.cell_count();

  // 64-bit integers on disk only when something needs them (netCDF-4 then).
  constexpr std::int64_t kI32 = std::numeric_limits<std::int32_t>::max();
  bool need64 = n > std::size_t(kI32) || c > std::size_t(kI32);
  for (std::int64_t t : m.node_tags) need64 = need64 || t > kI32;
  for (std::int64_t t : m.cell_tags) need64 = need64 || t > kI32;
  for (const Block& b : blocks) need64 = need64 || b.id > kI32;

  ex_opts(0);  // no messages on stderr, never abort: errors come back as return codes
  int cpu_ws = 8, io_ws = 8;
  int mode = EX_CLOBBER | EX_ALL_INT64_API;
  if (need64) mode |= EX_ALL_INT64_DB | EX_NETCDF4;
  ExodusFile f(target, true);
  const int id = ex_create(tmp.c_str(), mode, &cpu_ws, &io_ws);
  if (id < 0) f.fail("ex_create");
  f.set_id(id);

  // Exodus numbers elements block after block.
  std::vector<std::int64_t> element_number(c);
  {
    std::int64_t k = 0;
    for (const Block& b : blocks)
      for (std::size_t cell : b.cells) element_number[cell] = ++k;
  }
  const detail::ExodusSets sets = detail::make_exodus_sets(m, element_number);

  std::size_t longest = 32;
  for (const Block& b : blocks) longest = std::max(longest, b.name.size());
  for (const auto* list : {&sets.side_sets, &sets.node_sets})
    for (const detail::ExodusSet& s : *list) longest = std::max(longest, s.name.size());
  longest = std::max(longest, std::strlen(kOrderMapName));
  f.check(ex_set_max_name_length(id, int(longest)), "ex_set_max_name_length");
  f.check(ex_put_init(id, "dfnkit mesh", 3, std::int64_t(n), std::int64_t(c), std::int64_t(blocks.size()),
                      std::int64_t(sets.node_sets.size()), std::int64_t(sets.side_sets.size())),
          "ex_put_init");

  // Everything that (re)opens netCDF's definitions comes first, while the file holds no bulk
  // data, in as few calls as the library allows: a classic file moves all the data defined so
  // far whenever its header grows (one call per block or per set made a 1.5 M tetrahedra
  // file take 30 s).
  std::vector<std::int64_t> order;  // Exodus numbers elements block after block; so do the maps
  order.reserve(c);
  for (const Block& b : blocks)
    for (std::size_t cell : b.cells) order.push_back(std::int64_t(cell));
  bool reordered = false;
  for (std::size_t k = 0; k < c && !reordered; ++k) reordered = order[k] != std::int64_t(k);
  if (!blocks.empty()) {
    const char* prop[1] = {"PHYSICAL"};
    f.check(ex_put_prop_names(id, EX_ELEM_BLOCK, 1, const_cast<char**>(prop)), "ex_put_prop_names");
  }
  if (reordered) f.check(ex_put_map_param(id, 0, 1), "ex_put_map_param");
  define_sets(f, EX_SIDE_SET, sets.side_sets);
  define_sets(f, EX_NODE_SET, sets.node_sets);
  if (!blocks.empty()) {
    std::vector<std::int64_t> ids, counts, npes, attrs(blocks.size(), 0);
    std::vector<char*> types;
    for (const Block& b : blocks) {
      ids.push_back(b.id);
      counts.push_back(std::int64_t(b.cells.size()));
      npes.push_back(cell_node_count(b.type));
      types.push_back(const_cast<char*>(exodus_type(b.type)));
    }
    f.check(ex_put_concat_elem_block(id, ids.data(), types.data(), counts.data(), npes.data(), attrs.data(), 0),
            "ex_put_concat_elem_block");
  }
  define_variables(f, m, blocks);
  // The id maps define their variables as they write them: the last definitions.
  if (!m.node_tags.empty()) f.check(ex_put_id_map(id, EX_NODE_MAP, m.node_tags.data()), "ex_put_id_map (nodes)");
  if (!m.cell_tags.empty()) {
    std::vector<std::int64_t> ids(c);
    for (std::size_t k = 0; k < c; ++k) ids[k] = m.cell_tags[std::size_t(order[k])];
    f.check(ex_put_id_map(id, EX_ELEM_MAP, ids.data()), "ex_put_id_map (elements)");
  }

  {
    std::vector<double> x(n), y(n), z(n);
    for (std::size_t i = 0; i < n; ++i) {
      x[i] = m.nodes[i].x;
      y[i] = m.nodes[i].y;
      z[i] = m.nodes[i].z;
    }
    f.check(ex_put_coord(id, x.data(), y.data(), z.data()), "ex_put_coord");
    const char* names[3] = {"x", "y", "z"};
    f.check(ex_put_coord_names(id, const_cast<char**>(names)), "ex_put_coord_names");
  }
  {
    std::vector<std::int64_t> conn;
    for (const Block& b : blocks) {
      const std::size_t npe = std::size_t(cell_node_count(b.type));
      conn.clear();
      conn.reserve(b.cells.size() * npe);
      for (std::size_t cell : b.cells) {
        const std::int64_t* p = m.cell(cell);
        for (std::size_t k = 0; k < npe; ++k) conn.push_back(p[k] + 1);
      }
      f.check(ex_put_conn(id, EX_ELEM_BLOCK, b.id, conn.data(), nullptr, nullptr), "ex_put_conn");
    }
  }
  if (!blocks.empty()) {
    std::vector<const char*> names;
    for (const Block& b : blocks) names.push_back(b.name.c_str());
    f.check(ex_put_names(id, EX_ELEM_BLOCK, const_cast<char**>(names.data())), "ex_put_names");
    for (const Block& b : blocks) f.check(ex_put_prop(id, EX_ELEM_BLOCK, b.id, "PHYSICAL", b.physical), "ex_put_prop");
  }
  write_set_data(f, EX_SIDE_SET, sets.side_sets);
  write_set_data(f, EX_NODE_SET, sets.node_sets);
  if (reordered) {
    for (std::int64_t& o : order) ++o;
    f.check(ex_put_num_map(id, EX_ELEM_MAP, 1, order.data()), "ex_put_num_map");
    f.check(ex_put_name(id, EX_ELEM_MAP, 1, kOrderMapName), "ex_put_name (element map)");
  }
  write_variable_values(f, m, blocks);
  f.close();
}

// ---------------------------------------------------------------------------------------
// Reading.

std::string trimmed(const char* s) {
  std::string r(s);
  while (!r.empty() && (r.back() == ' ' || r.back() == '\0')) r.pop_back();
  return r;
}

bool same_name(const std::string& a, const char* b) {
  const std::string t = trimmed(a.c_str());
  if (t.size() != std::strlen(b)) return false;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(t[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
  return true;
}

// What the header of a netCDF classic file (CDF-1, CDF-2, CDF-5) says, checked before the
// library sees it. Truncated classic files read short as zeros, so a cut file would load
// silently; the header says where every variable's data lies, hence the smallest file size
// that holds it all. And libnetcdf trusts the header's counts: a corrupt rank or count makes
// it allocate gigabytes (found by fuzz/exodus_fuzz), so a classic header that does not parse
// is refused here. netCDF-4/HDF5 files detect truncation themselves and are not looked at.
struct ClassicHeader {
  enum class Kind {
    NotClassic,  // no CDF signature: left to the library
    Valid,       // parsed; `extent` = the file size its data needs
    Incomplete,  // ran out of bytes: the header is longer than what was read
    Malformed,   // inconsistent; `why` says how
  };
  Kind kind = Kind::NotClassic;
  std::uint64_t extent = 0;
  std::string why;
  // libexodus reads some variables whole (ex_get_ids, ex_get_truth_table) and some attributes
  // whole (a block's elem_type, a property's name) into the caller's buffer, sized by what the
  // file's dimensions say they should hold; a corrupt file can make them larger (found by
  // exodus_fuzz under valgrind). The reader sizes those buffers from these.
  std::map<std::string, std::uint64_t> variable_values;  // values of each non-record variable
  std::uint64_t longest_attribute = 0;                    // values of the longest attribute
};

// Parses a classic header from the first `head.size()` bytes of a `file_size`-byte file.
ClassicHeader classic_netcdf_header(const std::string& head, std::uint64_t file_size) {
  ClassicHeader h;
  std::size_t p = 0;
  bool ok = true;
  const std::size_t n = head.size();
  auto bad = [&](std::string why) {
    if (ok) h.why = std::move(why);
    ok = false;
  };
  auto u32 = [&]() -> std::uint64_t {
    if (p + 4 > n) {
      if (ok && h.why.empty()) h.why = "the header ends early";
      return ok = false, 0;
    }
    const auto* b = reinterpret_cast<const unsigned char*>(head.data() + p);
    p += 4;
    return (std::uint64_t(b[0]) << 24) | (std::uint64_t(b[1]) << 16) | (std::uint64_t(b[2]) << 8) | b[3];
  };
  auto u64 = [&]() -> std::uint64_t {
    const std::uint64_t hi = u32();
    return (hi << 32) | u32();
  };
  if (n < 4 || head.compare(0, 3, "CDF") != 0) return h;
  const int version = head[3];
  if (version != 1 && version != 2 && version != 5) return h;
  // Counts are bounded by the file's size (each listed item takes at least 4 bytes of it).
  auto count = [&]() { return version == 5 ? u64() : u32(); };     // NON_NEG
  auto offset = [&]() { return version == 1 ? u32() : u64(); };   // begin
  auto bounded = [&](std::uint64_t k, const char* what) {
    if (ok && k > file_size) bad(std::string(what) + " " + std::to_string(k) + " exceeds the file's size");
    return ok;
  };
  auto skip_name = [&]() -> std::string {
    const std::uint64_t len = count();
    if (!bounded(len, "a name length")) return {};
    const std::size_t at = p;
    p += std::size_t((len + 3) / 4 * 4);
    if (p > n) {
      if (ok && h.why.empty()) h.why = "the header ends early";
      ok = false;
      return {};
    }
    return head.substr(at, std::size_t(len));
  };
  auto type_size = [](std::uint64_t t) -> std::uint64_t {
    switch (t) {
      case 1: case 2: case 7: return 1;     // byte, char, ubyte
      case 3: case 8: return 2;             // short, ushort
      case 4: case 5: case 9: return 4;     // int, float, uint
      case 6: case 10: case 11: return 8;   // double, int64, uint64
      default: return 0;
    }
  };
  // Global attributes ex_open reads into one number on its stack: more values overflow it
  // (found by exodus_fuzz: "int64_status" with 215 values smashed ex_open_int's stack).
  static const char* const kScalarGlobals[] = {"api_version",  "version", "floating_point_word_size", "file_size",
                                               "maximum_name_length", "int64_status"};
  auto skip_attributes = [&](bool global) {
    const std::uint64_t tag = u32();
    const std::uint64_t k = count();
    if (ok && tag != 0 && tag != 0x0C) return bad("an attribute list has tag " + std::to_string(tag));
    if (!bounded(k, "an attribute count")) return;
    for (std::uint64_t i = 0; i < k && ok; ++i) {
      const std::string name = skip_name();
      const std::uint64_t t = u32();
      const std::uint64_t size = type_size(t);
      const std::uint64_t len = count();
      if (ok && size == 0) return bad("an attribute has type " + std::to_string(t));
      if (!bounded(len, "an attribute length")) return;
      if (global && len != 1)
        for (const char* scalar : kScalarGlobals)
          if (name == scalar)
            return bad("the global attribute " + name + " has " + std::to_string(len) + " values, not 1");
      h.longest_attribute = std::max(h.longest_attribute, len);
      p += std::size_t((len * size + 3) / 4 * 4);
      if (p > n) {
        if (ok && h.why.empty()) h.why = "the header ends early";
        ok = false;
      }
    }
  };
  p = 4;
  const std::uint64_t numrecs = count();
  const bool streaming = numrecs == (version == 5 ? ~std::uint64_t(0) : 0xFFFFFFFFu);
  std::vector<std::uint64_t> dims;
  {
    const std::uint64_t tag = u32();
    const std::uint64_t k = count();
    if (ok && tag != 0 && tag != 0x0A) bad("the dimension list has tag " + std::to_string(tag));
    bounded(k, "the dimension count");
    for (std::uint64_t i = 0; i < k && ok; ++i) {
      skip_name();
      dims.push_back(count());
    }
  }
  skip_attributes(true);
  struct Var {
    std::uint64_t begin, size;  // size of one record (record variables) or of all the data
    bool record;
  };
  std::vector<Var> vars;
  {
    const std::uint64_t tag = u32();
    const std::uint64_t k = count();
    if (ok && tag != 0 && tag != 0x0B) bad("the variable list has tag " + std::to_string(tag));
    bounded(k, "the variable count");
    for (std::uint64_t i = 0; i < k && ok; ++i) {
      const std::string name = skip_name();
      const std::uint64_t rank = count();
      if (ok && rank > 1024) bad("a variable has " + std::to_string(rank) + " dimensions (netCDF allows 1024)");
      std::uint64_t elems = 1;
      bool record = false;
      for (std::uint64_t r = 0; r < rank && ok; ++r) {
        const std::uint64_t d = count();
        if (ok && d >= dims.size()) bad("a variable refers to dimension " + std::to_string(d) + " of " + std::to_string(dims.size()));
        if (!ok) break;
        if (dims[std::size_t(d)] == 0 && r == 0) record = true;
        else elems *= dims[std::size_t(d)];
        // More elements than the file has bytes cannot fit: without this the product overflows.
        if (elems > (std::uint64_t(1) << 50)) bad("a variable is larger than 2^50 elements");
      }
      skip_attributes(false);
      const std::uint64_t t = u32();
      const std::uint64_t size = type_size(t);
      count();  // vsize: clamped for big variables, so recomputed from the dimensions
      const std::uint64_t begin = offset();
      if (ok && size == 0) bad("a variable has type " + std::to_string(t));
      if (ok) vars.push_back({begin, elems * size, record});
      if (ok && !record) h.variable_values[name] = std::max(h.variable_values[name], elems);
    }
  }
  if (!ok) {
    h.kind = h.why == "the header ends early" && n < file_size ? ClassicHeader::Kind::Incomplete : ClassicHeader::Kind::Malformed;
    return h;
  }
  h.kind = ClassicHeader::Kind::Valid;
  if (streaming) return h;  // the record count is not known: no extent to check
  std::uint64_t recsize = 0, records = 0;
  for (const Var& v : vars)
    if (v.record) {
      recsize += (v.size + 3) / 4 * 4;
      ++records;
    }
  if (records == 1)
    for (const Var& v : vars)
      if (v.record) recsize = v.size;  // a lone record variable is not padded
  for (const Var& v : vars) {
    const std::uint64_t end = v.record ? (numrecs == 0 ? v.begin : v.begin + (numrecs - 1) * recsize + v.size)
                                       : v.begin + v.size;
    h.extent = std::max(h.extent, end);
  }
  return h;
}

class ExodusReader {
 public:
  explicit ExodusReader(const std::string& path) : path_(path), f_(path, false) {}

  Mesh run() {
    {
      std::ifstream probe(path_, std::ios::binary);
      if (!probe) throw FileError(path_ + ": cannot open for reading: " + std::strerror(errno));
      probe.seekg(0, std::ios::end);
      file_size_ = std::max<std::int64_t>(std::int64_t(probe.tellg()), 0);
      probe.seekg(0, std::ios::beg);
      // The header is at the start; Exodus headers are a few kilobytes: read 1 MiB, and up to
      // 256 MiB for a longer header (beyond that the library alone judges it).
      ClassicHeader header;
      for (std::int64_t want = std::int64_t(1) << 20;; want = std::int64_t(1) << 28) {
        std::string head(std::size_t(std::min<std::int64_t>(file_size_, want)), '\0');
        probe.clear();
        probe.seekg(0, std::ios::beg);
        probe.read(head.data(), std::streamsize(head.size()));
        head.resize(std::size_t(probe.gcount()));
        header = classic_netcdf_header(head, std::uint64_t(file_size_));
        if (header.kind != ClassicHeader::Kind::Incomplete || want == std::int64_t(1) << 28) break;
      }
      if (header.kind == ClassicHeader::Kind::Malformed && header.why == "the header ends early")
        fail("the file is truncated: it ends inside its netCDF header (" + std::to_string(file_size_) + " bytes)");
      if (header.kind == ClassicHeader::Kind::Malformed)
        fail("not a valid netCDF file: its classic header is corrupt (" + header.why + ")");
      if (header.kind == ClassicHeader::Kind::Valid && header.extent > std::uint64_t(file_size_))
        fail("the file is truncated: its netCDF header places data up to byte " + std::to_string(header.extent) +
             " but the file has " + std::to_string(file_size_) + " bytes");
      header_ = std::move(header);
    }
    ex_opts(0);
    int cpu_ws = 8, io_ws = 0;
    float version = 0;
    const int id = ex_open(path_.c_str(), EX_READ | EX_ALL_INT64_API, &cpu_ws, &io_ws, &version);
    if (id < 0) fail("not an Exodus II file (ex_open failed: " + library_message() + ")");
    f_.set_id(id);
    const std::int64_t used = ex_inquire_int(id, EX_INQ_DB_MAX_USED_NAME_LENGTH);
    name_length_ = int(std::clamp<std::int64_t>(used, 32, kMaxName));
    f_.check(ex_set_max_name_length(id, name_length_), "ex_set_max_name_length");

    ex_init_params p{};
    f_.check(ex_get_init_ext(id, &p), "ex_get_init_ext");
    if (p.num_dim < 1 || p.num_dim > 3) fail("num_dim is " + std::to_string(p.num_dim) + ", not 1, 2 or 3");
    if (p.num_nodes < 0 || p.num_elem < 0 || p.num_elem_blk < 0) fail("negative counts in the file header");
    // netCDF stores every value (compression of HDF5-based files is at most a few times):
    // counts far beyond the file's size are corrupt, refuse them before allocating.
    const std::int64_t budget = 64 * std::max<std::int64_t>(file_size_, 1024);
    if (p.num_nodes > budget || p.num_elem > budget || p.num_elem_blk > budget)
      fail("the header announces " + std::to_string(p.num_nodes) + " nodes and " + std::to_string(p.num_elem) +
           " elements, far more than a " + std::to_string(file_size_) + "-byte file holds");

    Mesh mesh;
    const std::size_t n = std::size_t(p.num_nodes);
    {
      std::vector<double> x(n, 0.0), y(n, 0.0), z(n, 0.0);
      // The partial readers ask netCDF for exactly n values: ex_get_coord, ex_get_conn and
      // ex_get_id_map read whole variables, whose shape a corrupt file may make larger.
      if (n > 0)
        f_.check(ex_get_partial_coord(id, 1, std::int64_t(n), x.data(), p.num_dim > 1 ? y.data() : nullptr,
                                      p.num_dim > 2 ? z.data() : nullptr),
                 "ex_get_partial_coord");
      mesh.nodes.resize(n);
      for (std::size_t i = 0; i < n; ++i) {
        mesh.nodes[i] = {x[i], y[i], z[i]};
        if (!dfn::kernel::is_finite(mesh.nodes[i])) fail("node " + std::to_string(i + 1) + " has a non-finite coordinate");
      }
    }
    if (n > 0) {
      std::vector<std::int64_t> tags(n);
      f_.check(ex_get_partial_id_map(id, EX_NODE_MAP, 1, std::int64_t(n), tags.data()), "ex_get_partial_id_map (nodes)");
      if (!is_identity(tags)) mesh.node_tags = std::move(tags);
    }

    read_blocks(p, mesh);
    SetCells sets = read_sets(p, mesh);
    read_order(mesh);
    append_sets(mesh, sets);
    if (std::all_of(mesh.cell_coarse_id.begin(), mesh.cell_coarse_id.end(), [](std::int64_t v) { return v == -1; }))
      mesh.cell_coarse_id.clear();
    std::string why;
    if (!mesh.is_valid(&why)) fail(why);
    f_.close();
    return mesh;
  }

 private:
  [[noreturn]] void fail(const std::string& msg) const { throw ParseError(path_, 0, msg); }

  // A buffer size for a whole-variable read: what the dimensions say (`nominal`), or more when
  // the classic header gives the variable more values (a corrupt file; see ClassicHeader).
  std::size_t room(const char* variable, std::size_t nominal) const {
    const auto it = header_.variable_values.find(variable);
    return it == header_.variable_values.end() ? nominal : std::max<std::size_t>(nominal, std::size_t(it->second));
  }
  // Likewise for an attribute the library copies whole (elem_type, a property's name).
  std::size_t attribute_room(std::size_t nominal) const {
    return std::max<std::size_t>(nominal, std::size_t(header_.longest_attribute) + 1);
  }

  static bool is_identity(const std::vector<std::int64_t>& v) {
    for (std::size_t i = 0; i < v.size(); ++i)
      if (v[i] != std::int64_t(i) + 1) return false;
    return true;
  }

  std::string block_label(std::int64_t bid, const std::string& name) const {
    return "element block " + std::to_string(bid) + (name.empty() ? "" : " (\"" + name + "\")");
  }

  // Variables of one block at the first time step, or nothing when the block lacks them.
  bool block_values(int var, std::size_t block_index, std::int64_t bid, std::size_t count, std::vector<double>& out) {
    if (var < 0 || time_steps_ < 1) return false;
    if (!truth_.empty() && truth_[block_index * std::size_t(num_vars_) + std::size_t(var)] == 0) return false;
    out.assign(count, 0.0);
    f_.check(ex_get_var(f_.id(), 1, EX_ELEM_BLOCK, var + 1, bid, std::int64_t(count), out.data()), "ex_get_var");
    return true;
  }

  void read_blocks(const ex_init_params& p, Mesh& mesh) {
    const int id = f_.id();
    const std::size_t nb = std::size_t(p.num_elem_blk);
    std::vector<std::int64_t> ids(room("eb_prop1", nb));
    if (nb > 0) f_.check(ex_get_ids(id, EX_ELEM_BLOCK, ids.data()), "ex_get_ids (element blocks)");
    ids.resize(nb);

    // Property PHYSICAL, when the file has it (dfnkit's files do).
    bool has_physical = false;
    {
      const int nprops = ex_get_num_props(id, EX_ELEM_BLOCK);
      if (nprops > 0 && nprops < 10000) {
        std::vector<std::vector<char>> buf(std::size_t(nprops), std::vector<char>(attribute_room(std::size_t(name_length_) + 1), '\0'));
        std::vector<char*> ptr;
        for (auto& b : buf) ptr.push_back(b.data());
        // Files from other writers may have unnamed property arrays (meshio's eb_prop1 has no
        // "name" attribute): then there is no PHYSICAL property, not a broken file.
        if (ex_get_prop_names(id, EX_ELEM_BLOCK, ptr.data()) == 0)
          for (auto& b : buf) has_physical = has_physical || trimmed(b.data()) == "PHYSICAL";
      }
    }
    // Element variables coarse_id and entity.
    int coarse_var = -1, entity_var = -1;
    if (nb > 0) {
      f_.check(ex_get_variable_param(id, EX_ELEM_BLOCK, &num_vars_), "ex_get_variable_param");
      if (num_vars_ < 0 || num_vars_ > 100000) fail("absurd number of element variables: " + std::to_string(num_vars_));
      if (num_vars_ > 0) {
        std::vector<std::vector<char>> buf(std::size_t(num_vars_), std::vector<char>(std::size_t(name_length_) + 1, '\0'));
        std::vector<char*> ptr;
        for (auto& b : buf) ptr.push_back(b.data());
        f_.check(ex_get_variable_names(id, EX_ELEM_BLOCK, num_vars_, ptr.data()), "ex_get_variable_names");
        for (int v = 0; v < num_vars_; ++v) {
          const std::string name(buf[std::size_t(v)].data());
          if (coarse_var < 0 && same_name(name, "coarse_id")) coarse_var = v;
          if (entity_var < 0 && same_name(name, "entity")) entity_var = v;
        }
        truth_.assign(room("elem_var_tab", nb * std::size_t(num_vars_)), 1);
        f_.check(ex_get_truth_table(id, EX_ELEM_BLOCK, int(nb), num_vars_, truth_.data()), "ex_get_truth_table");
        truth_.resize(nb * std::size_t(num_vars_));
      }
      time_steps_ = int(ex_inquire_int(id, EX_INQ_TIME));
    }

    std::vector<char> type_buf(attribute_room(std::size_t(MAX_STR_LENGTH) + 1)), name_buf(std::size_t(name_length_) + 1);
    std::int64_t total = 0;
    std::vector<double> values;
    for (std::size_t b = 0; b < nb; ++b) {
      const std::int64_t bid = ids[b];
      std::fill(type_buf.begin(), type_buf.end(), '\0');
      std::fill(name_buf.begin(), name_buf.end(), '\0');
      std::int64_t count = 0, npe = 0, nedges = 0, nfaces = 0, nattr = 0;
      f_.check(ex_get_block(id, EX_ELEM_BLOCK, bid, type_buf.data(), &count, &npe, &nedges, &nfaces, &nattr), "ex_get_block");
      f_.check(ex_get_name(id, EX_ELEM_BLOCK, bid, name_buf.data()), "ex_get_name (element block)");
      const std::string name = trimmed(name_buf.data());
      const std::string type_name = trimmed(type_buf.data());
      if (count == 0) continue;  // a NULL block: nothing to read
      if (count < 0 || npe < 0 || count > p.num_elem - total)
        fail(block_label(bid, name) + " has " + std::to_string(count) + " elements, more than the file's " + std::to_string(p.num_elem));
      CellType type;
      if (!cell_type_from_exodus(type_name, type))
        fail(block_label(bid, name) + " has element type \"" + type_name +
             "\"; dfnkit reads TETRA, HEX, WEDGE, PYRAMID, TRI, QUAD/SHELL, BAR/BEAM/TRUSS and SPHERE blocks");
      if (npe != cell_node_count(type))
        fail(block_label(bid, name) + " has element type \"" + type_name + "\" with " + std::to_string(npe) +
             " nodes per element; dfnkit reads only first-order " + to_string(type) + " elements (" +
             std::to_string(cell_node_count(type)) + " nodes)");
      std::int64_t physical64 = bid;
      if (has_physical) f_.check(ex_get_prop(id, EX_ELEM_BLOCK, bid, "PHYSICAL", &physical64), "ex_get_prop (PHYSICAL)");
      if (physical64 < std::numeric_limits<int>::min() || physical64 > std::numeric_limits<int>::max())
        fail(block_label(bid, name) + ": physical tag " + std::to_string(physical64) + " does not fit a 32-bit tag");
      const int physical = int(physical64);

      std::vector<std::int64_t> conn(std::size_t(count * npe));
      f_.check(ex_get_partial_conn(id, EX_ELEM_BLOCK, bid, 1, count, conn.data(), nullptr, nullptr), "ex_get_partial_conn");
      for (std::int64_t& v : conn) {
        if (v < 1 || v > p.num_nodes)
          fail(block_label(bid, name) + " refers to node " + std::to_string(v) + "; the file has " + std::to_string(p.num_nodes) + " nodes");
        --v;
      }
      const std::size_t first = mesh.cell_types.size();
      mesh.cell_types.insert(mesh.cell_types.end(), std::size_t(count), type);
      for (std::int64_t k = 0; k < count; ++k) mesh.cell_offsets.push_back(mesh.cell_offsets.back() + npe);
      mesh.cell_nodes.insert(mesh.cell_nodes.end(), conn.begin(), conn.end());
      mesh.cell_physical.insert(mesh.cell_physical.end(), std::size_t(count), physical);
      mesh.cell_entity.insert(mesh.cell_entity.end(), std::size_t(count), 0);
      mesh.cell_coarse_id.insert(mesh.cell_coarse_id.end(), std::size_t(count), -1);
      if (block_values(coarse_var, b, bid, std::size_t(count), values))
        for (std::size_t k = 0; k < values.size(); ++k) {
          const double v = values[k];
          if (!(v >= -1 && v <= 9.0e15) || std::trunc(v) != v)
            fail(block_label(bid, name) + ": element variable coarse_id of element " + std::to_string(k + 1) +
                 " is " + std::to_string(v) + ", not a coarse element index (or -1)");
          mesh.cell_coarse_id[first + k] = std::int64_t(v);
        }
      if (block_values(entity_var, b, bid, std::size_t(count), values))
        for (std::size_t k = 0; k < values.size(); ++k) {
          const double v = values[k];
          if (!(v >= std::numeric_limits<int>::min() && v <= std::numeric_limits<int>::max()) || std::trunc(v) != v)
            fail(block_label(bid, name) + ": element variable entity of element " + std::to_string(k + 1) + " is " +
                 std::to_string(v) + ", not an entity tag");
          mesh.cell_entity[first + k] = int(v);
        }
      total += count;

      const int dim = cell_dimension(type);
      if (!name.empty() && name != default_block_name(dim, physical) && physical != 0) {
        bool known = false;
        for (const PhysicalGroup& g : mesh.physical_groups) known = known || (g.dim == dim && g.tag == physical);
        if (!known) mesh.physical_groups.push_back({dim, physical, name});
      }
    }
    if (total != p.num_elem)
      fail("the element blocks hold " + std::to_string(total) + " elements but the header says " + std::to_string(p.num_elem));
    if (total > 0) {
      std::vector<std::int64_t> tags(static_cast<std::size_t>(total));
      f_.check(ex_get_partial_id_map(id, EX_ELEM_MAP, 1, total, tags.data()), "ex_get_partial_id_map (elements)");
      if (!is_identity(tags)) mesh.cell_tags = std::move(tags);
    }
  }

  // Cells from the side sets and node sets that no group of the blocks holds already (files
  // from other writers; dfnkit's own sets repeat its groups). Read while the cells are in file
  // order, where element k is cell k - 1.
  struct SetCells {
    std::vector<PhysicalGroup> groups;  // tags given when appended
    std::vector<std::size_t> group;     // per cell
    std::vector<CellType> types;
    std::vector<std::int64_t> nodes;    // 4 per cell, 0-based
  };

  // A group named `name` among the blocks' groups of dimension min_dim..2, or among the sets'.
  static bool has_group(const Mesh& mesh, const SetCells& sets, const std::string& name, int min_dim) {
    for (const PhysicalGroup& g : mesh.physical_groups)
      if (g.name == name && g.dim >= min_dim && g.dim <= 2) return true;
    for (const PhysicalGroup& g : sets.groups)
      if (g.name == name) return true;
    return false;
  }

  SetCells read_sets(const ex_init_params& p, const Mesh& mesh) {
    SetCells out;
    const std::int64_t budget = 64 * std::max<std::int64_t>(file_size_, 1024);
    for (const ex_entity_type type : {EX_SIDE_SET, EX_NODE_SET}) {
      const bool sides = type == EX_SIDE_SET;
      const std::int64_t count = sides ? p.num_side_sets : p.num_node_sets;
      if (count <= 0) continue;
      if (count > budget) fail("the header announces " + std::to_string(count) + (sides ? " side" : " node") + " sets");
      std::vector<std::int64_t> ids(room(sides ? "ss_prop1" : "ns_prop1", std::size_t(count)));
      f_.check(ex_get_ids(f_.id(), type, ids.data()), "ex_get_ids (sets)");
      ids.resize(std::size_t(count));
      std::vector<char> name_buf(std::size_t(name_length_) + 1);
      for (std::size_t i = 0; i < ids.size(); ++i) {
        const std::int64_t sid = ids[i];
        std::fill(name_buf.begin(), name_buf.end(), '\0');
        f_.check(ex_get_name(f_.id(), type, sid, name_buf.data()), "ex_get_name (set)");
        std::string name = trimmed(name_buf.data());
        if (name.empty()) name = (sides ? "side_set_" : "node_set_") + std::to_string(sid);
        if (has_group(mesh, out, name, sides ? 2 : 0)) continue;
        read_set(type, sid, i + 1, name, p, mesh, budget, out);
      }
    }
    return out;
  }

  // Set `sid`, the index-th of its type in the file (netCDF variables elem_ss<index>, ...).
  void read_set(ex_entity_type type, std::int64_t sid, std::size_t index, const std::string& name, const ex_init_params& p,
                const Mesh& mesh, std::int64_t budget, SetCells& out) {
    const bool sides = type == EX_SIDE_SET;
    const std::string label = std::string(sides ? "side set " : "node set ") + std::to_string(sid) + " (\"" + name + "\")";
    std::int64_t n = 0, ndf = 0;
    f_.check(ex_get_set_param(f_.id(), type, sid, &n, &ndf), "ex_get_set_param");
    if (n < 0 || n > budget) fail(label + " announces " + std::to_string(n) + " entries");
    if (n == 0) return;
    const std::string k = std::to_string(index);
    const std::size_t size = sides ? std::max(room(("elem_ss" + k).c_str(), std::size_t(n)), room(("side_ss" + k).c_str(), std::size_t(n)))
                                   : room(("node_ns" + k).c_str(), std::size_t(n));
    std::vector<std::int64_t> entries(size), extra(sides ? size : 0);
    f_.check(ex_get_set(f_.id(), type, sid, entries.data(), sides ? extra.data() : nullptr), "ex_get_set");
    const std::size_t group = out.groups.size();
    out.groups.push_back({sides ? 2 : 0, 0, name});
    entries.resize(std::size_t(n));
    for (std::size_t k = 0; k < entries.size(); ++k) {
      std::int64_t nodes[4] = {-1, -1, -1, -1};
      CellType t = CellType::Point;
      if (sides) {
        const std::int64_t e = entries[k], s = extra[k];
        if (e < 1 || e > std::int64_t(mesh.cell_count()))
          fail(label + " refers to element " + std::to_string(e) + "; the file has " + std::to_string(mesh.cell_count()));
        const std::size_t c = std::size_t(e - 1);
        const std::span<const std::uint8_t> corners = detail::exodus_side_corners(mesh.cell_types[c], int(s));
        if (corners.empty())
          fail(label + ": element " + std::to_string(e) + " (" + to_string(mesh.cell_types[c]) + ") has no side " + std::to_string(s));
        for (std::size_t i = 0; i < corners.size(); ++i) nodes[i] = mesh.cell(c)[corners[i]];
        t = corners.size() == 3 ? CellType::Triangle : CellType::Quadrangle;
      } else {
        if (entries[k] < 1 || entries[k] > p.num_nodes)
          fail(label + " refers to node " + std::to_string(entries[k]) + "; the file has " + std::to_string(p.num_nodes));
        nodes[0] = entries[k] - 1;
      }
      out.group.push_back(group);
      out.types.push_back(t);
      out.nodes.insert(out.nodes.end(), nodes, nodes + 4);
    }
  }

  // The sets' cells after the blocks' cells, each set a group with a fresh tag of its dimension.
  static void append_sets(Mesh& mesh, SetCells& sets) {
    if (sets.types.empty()) return;
    int max_tag[4] = {0, 0, 0, 0};
    for (const PhysicalGroup& g : mesh.physical_groups)
      if (g.dim >= 0 && g.dim <= 3) max_tag[g.dim] = std::max(max_tag[g.dim], g.tag);
    for (std::size_t c = 0; c < mesh.cell_count(); ++c) {
      const int d = cell_dimension(mesh.cell_types[c]);
      max_tag[d] = std::max(max_tag[d], mesh.cell_physical[c]);
    }
    for (PhysicalGroup& g : sets.groups) {
      g.tag = ++max_tag[g.dim];
      // A set named "block_<dim>_<tag>" of its own tag would not come back as a group.
      if (g.name == default_block_name(g.dim, g.tag)) g.tag = ++max_tag[g.dim];
    }
    std::int64_t next_tag = 0;
    for (std::int64_t t : mesh.cell_tags) next_tag = std::max(next_tag, t);
    for (std::size_t k = 0; k < sets.types.size(); ++k) {
      const PhysicalGroup& g = sets.groups[sets.group[k]];
      mesh.add_cell(sets.types[k], sets.nodes.data() + 4 * k, g.tag, 0, mesh.cell_tags.empty() ? -1 : ++next_tag, -1);
    }
    // (Every set group has cells: empty sets make none.)
    mesh.physical_groups.insert(mesh.physical_groups.end(), sets.groups.begin(), sets.groups.end());
  }

  // dfnkit's element order map restores the cell order the blocks changed.
  void read_order(Mesh& mesh) {
    const int id = f_.id();
    int node_maps = 0, elem_maps = 0;
    f_.check(ex_get_map_param(id, &node_maps, &elem_maps), "ex_get_map_param");
    if (elem_maps <= 0 || elem_maps > 10000) return;
    std::vector<std::int64_t> map_ids(room("em_prop1", std::size_t(elem_maps)));
    f_.check(ex_get_ids(id, EX_ELEM_MAP, map_ids.data()), "ex_get_ids (element maps)");
    map_ids.resize(std::size_t(elem_maps));
    std::vector<char> name(std::size_t(name_length_) + 1);
    for (std::int64_t mid : map_ids) {
      std::fill(name.begin(), name.end(), '\0');
      f_.check(ex_get_name(id, EX_ELEM_MAP, mid, name.data()), "ex_get_name (element map)");
      if (trimmed(name.data()) != kOrderMapName) continue;
      const std::size_t c = mesh.cell_count();
      std::vector<std::int64_t> order(c);
      if (c > 0) f_.check(ex_get_partial_num_map(id, EX_ELEM_MAP, mid, 1, std::int64_t(c), order.data()), "ex_get_partial_num_map");
      std::vector<char> seen(c, 0);
      for (std::int64_t& o : order) {
        if (o < 1 || o > std::int64_t(c) || seen[std::size_t(o - 1)])
          fail(std::string("element map ") + kOrderMapName + " is not a permutation of 1.." + std::to_string(c));
        seen[std::size_t(--o)] = 1;
      }
      permute(mesh, order);
      return;
    }
  }

  // Cell k (in file order) moves to position order[k].
  static void permute(Mesh& m, const std::vector<std::int64_t>& order) {
    const std::size_t c = m.cell_count();
    Mesh out;
    out.nodes = std::move(m.nodes);
    out.node_tags = std::move(m.node_tags);
    out.physical_groups = std::move(m.physical_groups);
    out.cell_types.resize(c);
    out.cell_physical.resize(c);
    out.cell_entity.resize(c);
    out.cell_coarse_id.resize(m.cell_coarse_id.size());
    out.cell_tags.resize(m.cell_tags.size());
    std::vector<std::int64_t> size(c);
    for (std::size_t k = 0; k < c; ++k) {
      const std::size_t to = std::size_t(order[k]);
      out.cell_types[to] = m.cell_types[k];
      out.cell_physical[to] = m.cell_physical[k];
      out.cell_entity[to] = m.cell_entity[k];
      if (!m.cell_coarse_id.empty()) out.cell_coarse_id[to] = m.cell_coarse_id[k];
      if (!m.cell_tags.empty()) out.cell_tags[to] = m.cell_tags[k];
      size[to] = m.cell_offsets[k + 1] - m.cell_offsets[k];
    }
    out.cell_offsets.assign(c + 1, 0);
    for (std::size_t k = 0; k < c; ++k) out.cell_offsets[k + 1] = out.cell_offsets[k] + size[k];
    out.cell_nodes.resize(m.cell_nodes.size());
    for (std::size_t k = 0; k < c; ++k) {
      const std::size_t to = std::size_t(order[k]);
      std::copy(m.cell_nodes.begin() + m.cell_offsets[k], m.cell_nodes.begin() + m.cell_offsets[k + 1],
                out.cell_nodes.begin() + out.cell_offsets[to]);
    }
    m = std::move(out);
  }

  std::string path_;
  ExodusFile f_;
  ClassicHeader header_;
  std::int64_t file_size_ = 0;
  int name_length_ = 32;
  int num_vars_ = 0;
  int time_steps_ = 0;
  std::vector<int> truth_;
};

}  // namespace

void write_exodus(const Mesh& mesh, const std::string& path) {
  check_exodus_writable(mesh);
  DFN_PRECONDITION(mesh.is_valid(), "write_exodus takes a valid mesh (Mesh::is_valid)");
  TemporaryPath tmp(path);
  write_exodus_to(mesh, path, tmp.path());
  if (std::rename(tmp.path().c_str(), path.c_str()) != 0)
    throw FileError(path + ": cannot replace: " + std::strerror(errno));
  tmp.release();
}

Mesh read_exodus(const std::string& path) {
  try {
    return ExodusReader(path).run();
  } catch (const std::bad_alloc&) {
    throw ParseError(path, 0, "not enough memory for the sizes this file announces");
  } catch (const std::length_error&) {
    throw ParseError(path, 0, "the sizes this file announces are too large");
  }
}

}  // namespace dfn::io
