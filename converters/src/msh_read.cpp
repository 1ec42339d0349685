// Gmsh .msh 2.2 / 4.1 reader (see msh.h for what is read).
//
// Speed: the whole file is mapped (or read in one block) and parsed in place (no iostreams,
// no per-line strings): integers by hand, doubles with std::from_chars, binary data with
// memcpy; arrays are reserved once from the header counts and filled by push_back. Tags map
// to indices through a dense array (with a hash table for tags far above the count), so
// there is no allocation per node or element.
//
// Locations: ASCII errors give the line, counted only when an error is thrown; binary files
// give byte offsets. Every header count is checked against the bytes left before any
// allocation it drives.

#include "dfnkit/io/msh.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <set>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "dfnkit/io/parse_error.h"
#include "dfnkit/kernel/check.h"
#include "mapped_file.h"
#include "msh_common.h"
#include "msh_scanner.h"
#include "tag_index.h"

namespace dfn::io {

namespace {

using namespace detail;

constexpr i64 kUnsetCoarse = std::numeric_limits<i64>::min();

// ---------------------------------------------------------------------------------------
// Element types we do not take, named for messages.

std::string describe_gmsh_type(int type) {
  switch (type) {
    case 8: return "type 8 (3-node second-order line)";
    case 9: return "type 9 (6-node second-order triangle)";
    case 10: return "type 10 (9-node second-order quadrangle)";
    case 11: return "type 11 (10-node second-order tetrahedron)";
    case 12: return "type 12 (27-node second-order hexahedron)";
    case 13: return "type 13 (18-node second-order prism)";
    case 14: return "type 14 (14-node second-order pyramid)";
    case 16: return "type 16 (8-node second-order quadrangle)";
    case 17: return "type 17 (20-node second-order hexahedron)";
    case 18: return "type 18 (15-node second-order prism)";
    case 19: return "type 19 (13-node second-order pyramid)";
    default: break;
  }
  if (type >= 20 && type <= 140) return "type " + std::to_string(type) + " (a higher-order element)";
  return "type " + std::to_string(type);
}

std::string unknown_type_message(int type) {
  const std::string what = describe_gmsh_type(type);
  if (type >= 8 && type <= 140 && type != 15)
    return "element " + what +
           " is not first-order; dfnkit reads first-order elements only (lower the order with "
           "Gmsh, e.g. a .geo file with: Merge \"in.msh\"; SetOrder 1; Save \"out.msh\";)";
  return "unknown element type " + std::to_string(type) +
         " (dfnkit reads Gmsh types 1-7 and 15: lines, triangles, quadrangles, tetrahedra, "
         "hexahedra, prisms, pyramids, points)";
}

// The words of messages about 4.1 $Nodes and $Elements headers, and the fewest bytes one
// item takes (binary, ASCII), which bounds the counts a header may declare.
struct Section4 {
  const char* name;  // of the section
  const char* noun;  // what it holds
  const char* header;
  const char* blocks;
  const char* items;
  const char* min_tag;
  const char* max_tag;
  const char* block_header;
  const char* block_dim;
  const char* block_tag;
  const char* block_kind;
  const char* block_count;
  u64 item_bytes_binary, item_bytes_ascii;
};

constexpr Section4 kNodes4 = {.name = "Nodes", .noun = "nodes", .header = "the $Nodes header",
    .blocks = "number of node blocks", .items = "number of nodes", .min_tag = "minimum node tag",
    .max_tag = "maximum node tag", .block_header = "a $Nodes block header", .block_dim = "node block entity dimension",
    .block_tag = "node block entity tag", .block_kind = "node block parametric flag",
    .block_count = "number of nodes in the block", .item_bytes_binary = 32, .item_bytes_ascii = 8};
constexpr Section4 kElements4 = {.name = "Elements", .noun = "elements", .header = "the $Elements header",
    .blocks = "number of element blocks", .items = "number of elements", .min_tag = "minimum element tag",
    .max_tag = "maximum element tag", .block_header = "an $Elements block header",
    .block_dim = "element block entity dimension", .block_tag = "element block entity tag",
    .block_kind = "element type", .block_count = "number of elements in the block", .item_bytes_binary = 16,
    .item_bytes_ascii = 4};

// ---------------------------------------------------------------------------------------
// Reader.

class Reader : MshScanner {
 public:
  Reader(std::string_view data, const std::string& name, const MshReadOptions& options)
      : MshScanner(data, name, options.progress) {}

  Mesh run() {
    read_format();
    for (;;) {
      skip_ws();
      if (p_ == e_) break;
      const char* at = p_;
      if (*p_ != '$')
        fail(at, "expected a section header such as $Nodes, found " + describe(at));
      const std::string section = header_line();
      if (section == "MeshFormat") fail(at, "second $MeshFormat section");
      else if (section == "PhysicalNames") read_physical_names();
      else if (section == "Nodes") v4_ ? read_nodes4(at) : read_nodes2(at);
      else if (section == "Elements") v4_ ? read_elements4(at) : read_elements2(at);
      else if (section == "Entities" && v4_) read_entities(at);
      else if (section == "ElementData") read_element_data(at);
      else if (section == "PartitionedEntities" && v4_)
        fail(at, "partitioned meshes ($PartitionedEntities) are not supported; save the mesh "
                 "without partitions");
      else if (section.rfind("End", 0) == 0)
        fail(at, "$" + section + " without a matching $" + section.substr(3));
      else skip_section(section, at);
    }
    finish();
    if (has_progress_) progress_(1.0);
    return std::move(mesh_);
  }

 private:
  // ----- sections
  void read_format() {
    if (e_ - p_ >= 3 && std::memcmp(p_, "\xEF\xBB\xBF", 3) == 0) p_ += 3;  // a UTF-8 byte order mark
    skip_ws();
    if (p_ == e_) fail(p_, "the file is empty: not a Gmsh .msh file");
    const char* at = p_;
    const std::string first = *p_ == '$' ? header_line() : std::string();
    if (first == "NOD" || first == "NOE")
      fail(at, "MSH version 1 ($NOD) is not supported: dfnkit reads versions 2.2 and 4.1 "
               "(convert with: gmsh -0 FILE -format msh41 -o OUT.msh)");
    if (first != "MeshFormat")
      fail(at, "not a Gmsh .msh file: expected $MeshFormat, found " + describe(at));
    read_version();
    const char* tat = p_;
    const i64 type = read_int("the file type (0 ASCII, 1 binary)");
    if (type != 0 && type != 1)
      fail(tat, "file type " + std::to_string(type) + " in $MeshFormat is neither 0 (ASCII) nor 1 (binary)");
    const char* sat = p_;
    const i64 size = read_int("the data size");
    if (size != 8)
      fail(sat, "data size " + std::to_string(size) +
                    " in $MeshFormat is not supported (only 8: files of 64-bit machines)");
    if (type == 1) read_endianness();
    expect_end("MeshFormat", "");
  }

  // 2.2 (or 2.0, 2.1, which it extends) or 4.1; sets v4_.
  void read_version() {
    skip_ws();
    const char* vat = p_;
    while (p_ < e_ && !is_space(*p_)) ++p_;
    const std::string version(vat, p_);
    double v = 0;
    const auto [ptr, ec] = std::from_chars(version.data(), version.data() + version.size(), v);
    const bool parsed = ec == std::errc() && ptr == version.data() + version.size();
    if (parsed && (v == 2.0 || v == 2.1 || v == 2.2)) v4_ = false;
    else if (parsed && v == 4.1) v4_ = true;
    else if (version.empty())
      fail_expected(vat, "the format version in $MeshFormat");
    else
      fail(vat, "MSH version " + version.substr(0, 20) +
                    " is not supported: dfnkit reads versions 2.2 and 4.1 (convert with: gmsh "
                    "-0 FILE -format msh41 -o OUT.msh)");
  }

  // A binary file's word 1, written in the writer's byte order; sets swap_.
  void read_endianness() {
    line_end();
    binary_ = true;
    need(4, "$MeshFormat (the endianness word)");
    u32 one;
    std::memcpy(&one, p_, 4);
    if (one == 1) swap_ = false;
    else if (bswap32(one) == 1) swap_ = true;
    else fail(p_, "the binary endianness word in $MeshFormat is " + std::to_string(one) + ", not 1");
    p_ += 4;
  }

  void read_physical_names() {
    const u64 n = read_count("number of physical names", 6);
    std::set<std::pair<int, int>> seen;
    for (u64 i = 0; i < n; ++i) {
      skip_ws();
      const char* rec = p_;
      const int dim = read_int32("physical group dimension");
      if (dim < 0 || dim > 3)
        fail(rec, "physical group dimension " + std::to_string(dim) + " is not 0, 1, 2 or 3");
      const int tag = read_int32("physical tag");
      while (p_ < e_ && (*p_ == ' ' || *p_ == '\t')) ++p_;
      if (p_ == e_ || *p_ != '"')
        fail(p_, "the name of physical group " + dim_tag(dim, tag) +
                     " must be in double quotes, found " + describe(p_));
      std::string name = read_quoted("the physical name");
      if (!seen.insert({dim, tag}).second)
        fail(rec, "physical group " + dim_tag(dim, tag) + " is named twice");
      mesh_.physical_groups.push_back({dim, tag, std::move(name)});
    }
    expect_end("PhysicalNames", " (more names than the declared count?)");
  }

  // ----- 4.1 entities: only each entity's first physical tag is kept.
  void read_entities(const char* section_at) {
    if (have_entities_) fail(section_at, "second $Entities section");
    have_entities_ = true;
    entities_after_elements_ = have_elements_;
    static const char* const kCountWhat[4] = {"number of point entities", "number of curve entities",
                                              "number of surface entities", "number of volume entities"};
    u64 count[4];
    if (binary_) {
      need(32, "$Entities");
      for (int d = 0; d < 4; ++d) count[d] = get_count(kCountWhat[d], d == 0 ? 36 : 68);
    } else {
      for (int d = 0; d < 4; ++d) count[d] = read_count(kCountWhat[d], d == 0 ? 8 : 14);
    }
    for (int dim = 0; dim < 4; ++dim)
      for (u64 i = 0; i < count[dim]; ++i) {
        skip_ws_ascii();
        const char* rec = p_;
        const auto [tag, physical] = binary_ ? entity_binary(dim) : entity_ascii(dim);
        if (!entity_physical_.emplace(entity_key(dim, tag), physical).second)
          fail(rec, "entity " + dim_tag(dim, tag) + " is listed twice in $Entities");
      }
    expect_end("Entities", " (more entities than the declared counts?)");
  }

  // One entity record: its tag and first physical tag (0 when it has none). The bounding
  // box and the bounding entities are skipped.
  std::pair<int, int> entity_binary(int dim) {
    const int nbox = dim == 0 ? 3 : 6;
    need(4 + 8 * nbox + 8, "$Entities");
    const int tag = get_i32();
    p_ += 8 * nbox;
    const u64 nphys = get_count("number of physical tags", 4);
    need_items(nphys, 4, "$Entities");
    const int physical = nphys > 0 ? load_i32(p_) : 0;
    p_ += 4 * nphys;
    if (dim > 0) {
      need(8, "$Entities");
      const u64 nb = get_count("number of bounding entities", 4);
      need_items(nb, 4, "$Entities");
      p_ += 4 * nb;
    }
    return {tag, physical};
  }

  std::pair<int, int> entity_ascii(int dim) {
    const int nbox = dim == 0 ? 3 : 6;
    const int tag = read_int32("entity tag");
    for (int k = 0; k < nbox; ++k) read_double("entity bounding box coordinate");
    const u64 nphys = read_count("number of physical tags", 2);
    int physical = 0;
    for (u64 k = 0; k < nphys; ++k) {
      const int t = read_int32("physical tag");
      if (k == 0) physical = t;
    }
    if (dim > 0) {
      const u64 nb = read_count("number of bounding entities", 2);
      for (u64 k = 0; k < nb; ++k) read_int32("bounding entity tag");
    }
    return {tag, physical};
  }

  // ----- 4.1 section and block headers, alike for $Nodes and $Elements.
  struct Counts4 {
    u64 blocks, items, max_tag;
  };
  struct Block4 {
    const char* at;
    int dim, tag, kind;  // kind: the parametric flag of nodes, the type of elements
    u64 count;
  };

  Counts4 read_counts4(const Section4& s) {
    Counts4 c;
    if (binary_) {
      need(32, s.header);
      c.blocks = get_count(s.blocks, 20);
      c.items = get_count(s.items, s.item_bytes_binary);
      get_u64();  // the minimum tag
      c.max_tag = get_u64();
    } else {
      c.blocks = read_count(s.blocks, 8);
      c.items = read_count(s.items, s.item_bytes_ascii);
      read_count(s.min_tag, 0);
      c.max_tag = read_count(s.max_tag, 0);
    }
    return c;
  }

  // A 4.1 $Nodes or $Elements section: its counts (`begin` sizes the arrays for them), then
  // its blocks (`block` reads one), which must hold (`held`) what the counts declare.
  template <class Begin, class ReadBlock, class Held>
  void read_section4(const Section4& s, Begin begin, ReadBlock block, Held held) {
    skip_ws_ascii();
    const char* header = p_;
    const Counts4 h = read_counts4(s);
    begin(h);
    for (u64 b = 0; b < h.blocks; ++b) block(h.items);
    if (held() != h.items)
      fail(header, std::string("the $") + s.name + " header declares " + std::to_string(h.items) + " " + s.noun +
                       " but its blocks hold " + std::to_string(held()));
    expect_end(s.name, (std::string(" (more ") + s.noun + " or blocks than the $" + s.name + " header declares?)").c_str());
  }

  Block4 read_block4(const Section4& s) {
    skip_ws_ascii();
    Block4 b;
    b.at = p_;
    if (binary_) {
      need(20, s.block_header);
      b.dim = get_i32();
      b.tag = get_i32();
      b.kind = get_i32();
      b.count = get_count(s.block_count, s.item_bytes_binary);
    } else {
      b.dim = read_int32(s.block_dim);
      b.tag = read_int32(s.block_tag);
      b.kind = read_int32(s.block_kind);
      b.count = read_count(s.block_count, s.item_bytes_ascii);
    }
    if (b.dim < 0 || b.dim > 3)
      fail(b.at, std::string(s.block_dim) + " " + std::to_string(b.dim) + " is not 0, 1, 2 or 3");
    return b;
  }

  // ----- nodes
  // Appends node tag `tag` (the next node); its coordinates follow with add_xyz.
  void add_node_tag(i64 tag, const char* at) {
    if (!node_index_.insert(tag, i64(node_tags_.size()))) fail(at, "duplicate node tag " + std::to_string(tag));
    node_tags_.push_back(tag);
  }

  void check_coordinate(double v, i64 tag, const char* at) const {
    if (!std::isfinite(v)) {
      const std::string shown = binary_ ? std::to_string(v) : describe(at);
      fail(at, "node " + std::to_string(tag) + " has a non-finite coordinate " + shown);
    }
  }

  // Three binary doubles at p_, for node `tag`.
  void add_xyz_binary(i64 tag) {
    Point3 q{load_f64(p_), load_f64(p_ + 8), load_f64(p_ + 16)};
    if (!dfn::kernel::is_finite(q)) {
      const int k = !std::isfinite(q.x) ? 0 : !std::isfinite(q.y) ? 1 : 2;
      check_coordinate(q[k], tag, p_ + 8 * k);
    }
    mesh_.nodes.push_back(q);
    p_ += 24;
  }

  void add_xyz_ascii(i64 tag) {
    Point3 q;
    double* c[3] = {&q.x, &q.y, &q.z};
    for (double* v : c) {
      skip_ws();
      const char* at = p_;
      *v = read_double("node coordinate");
      check_coordinate(*v, tag, at);
    }
    mesh_.nodes.push_back(q);
  }

  void begin_nodes(const char* section_at, u64 n, u64 max_hint) {
    if (have_nodes_) fail(section_at, "second $Nodes section");
    have_nodes_ = true;
    reserve_huge(mesh_.nodes, n);
    node_tags_.reserve(n);
    node_index_.reset(n, max_hint);
  }

  void read_nodes2(const char* section_at) {
    const u64 n = read_count("number of nodes", binary_ ? 28 : 8);
    begin_nodes(section_at, n, 0);
    if (binary_) {
      line_end();
      need_items(n, 28, "$Nodes");
      for (u64 i = 0; i < n; ++i) {
        const char* at = p_;
        const i32 tag = get_i32();
        if (tag <= 0) fail(at, "node tag " + std::to_string(tag) + " is not positive");
        add_node_tag(tag, at);
        add_xyz_binary(tag);
        tick();
      }
    } else {
      for (u64 i = 0; i < n; ++i) {
        skip_ws();
        const char* at = p_;
        const i64 tag = read_tag("node tag");
        add_node_tag(tag, at);
        add_xyz_ascii(tag);
        tick();
      }
    }
    expect_end("Nodes", " (more nodes than the declared count?)");
  }

  void read_nodes4(const char* section_at) {
    read_section4(
        kNodes4, [&](const Counts4& h) { begin_nodes(section_at, h.items, h.max_tag); },
        [&](u64 n) { read_node_block4(n); }, [&] { return u64(node_tags_.size()); });
  }

  // A block: its tags, then their coordinates (and, Gmsh adds for parametric nodes, u for
  // curves, u v for surfaces, ..., which are skipped).
  void read_node_block4(u64 n) {
    const Block4 blk = read_block4(kNodes4);
    if (blk.kind != 0 && blk.kind != 1)
      fail(blk.at, "node block parametric flag " + std::to_string(blk.kind) + " is not 0 or 1");
    const u64 first = node_tags_.size();
    if (blk.count > n - first)
      fail(blk.at, "the node blocks hold more nodes than the " + std::to_string(n) +
                       " the $Nodes header declares");
    const int extra = blk.kind ? blk.dim : 0;
    if (binary_) {
      need_items(blk.count, 8, "$Nodes");
      for (u64 j = 0; j < blk.count; ++j) {
        const char* at = p_;
        add_node_tag(get_tag("node tag"), at);
      }
      need_items(blk.count, 8 * u64(3 + extra), "$Nodes");
      for (u64 j = 0; j < blk.count; ++j) {
        add_xyz_binary(node_tags_[first + j]);
        p_ += 8 * extra;
        tick();
      }
    } else {
      for (u64 j = 0; j < blk.count; ++j) {
        skip_ws();
        const char* at = p_;
        add_node_tag(read_tag("node tag"), at);
      }
      for (u64 j = 0; j < blk.count; ++j) {
        add_xyz_ascii(node_tags_[first + j]);
        for (int k = 0; k < extra; ++k) read_double("parametric node coordinate");
        tick();
      }
    }
  }

  // ----- elements
  void begin_elements(const char* section_at, u64 n, u64 max_hint) {
    if (have_elements_) fail(section_at, "second $Elements section");
    if (!have_nodes_) fail(section_at, "$Elements comes before $Nodes");
    have_elements_ = true;
    reserve_huge(mesh_.cell_types, n);
    mesh_.cell_offsets.assign(1, 0);
    reserve_huge(mesh_.cell_offsets, n + 1);
    cell_tags_.reserve(n);
    reserve_huge(mesh_.cell_physical, n);
    reserve_huge(mesh_.cell_entity, n);
    elem_index_.reset(n, max_hint);
  }

  void add_element_tag(i64 tag, const char* at) {
    if (!elem_index_.insert(tag, i64(cell_tags_.size())))
      fail(at, "duplicate element tag " + std::to_string(tag));
    cell_tags_.push_back(tag);
  }

  // Room for `more` node indices, growing geometrically (blocks may be many and small).
  void reserve_cell_nodes(u64 more) {
    std::vector<i64>& v = mesh_.cell_nodes;
    if (v.capacity() - v.size() < more) reserve_huge(v, std::max<std::size_t>(v.size() + more, 2 * v.capacity()));
  }

  void end_cell() { mesh_.cell_offsets.push_back(i64(mesh_.cell_nodes.size())); }

  i64 node_of(i64 node_tag, i64 element_tag, const char* at) const {
    const i64 k = node_index_.find(node_tag);
    if (k < 0)
      fail(at, "element " + std::to_string(element_tag) + " refers to node " + std::to_string(node_tag) +
                   ", which $Nodes does not define");
    return k;
  }

  // An ASCII element's k node tags, as indices.
  void add_cell_nodes_ascii(int k, i64 tag) {
    for (int v = 0; v < k; ++v) {
      skip_ws();
      const char* nat = p_;
      mesh_.cell_nodes.push_back(node_of(read_int("node tag of an element"), tag, nat));
    }
    end_cell();
  }

  void read_elements2(const char* section_at) {
    const u64 n = read_count("number of elements", binary_ ? 16 : 4);
    begin_elements(section_at, n, 0);
    if (binary_) {
      line_end();
      while (mesh_.cell_types.size() < n) read_element_block2(n);
    } else {
      for (u64 c = 0; c < n; ++c) read_element2_ascii();
    }
    expect_end("Elements", " (more elements than the declared count?)");
  }

  // Binary 2.2: blocks of elements of one type and one number of tags.
  void read_element_block2(u64 n) {
    const char* bh = p_;
    need(12, "a $Elements block header");
    const int type = get_i32();
    const i32 follow = get_i32();
    const i32 ntags = get_i32();
    CellType ct;
    if (!from_gmsh_type(type, ct)) fail(bh, unknown_type_message(type));
    if (follow < 0 || u64(follow) > n - mesh_.cell_types.size())
      fail(bh, "element block of " + std::to_string(follow) + " elements does not fit the " +
                   std::to_string(n) + " the $Elements header declares");
    if (ntags < 0) fail(bh, "number of element tags " + std::to_string(ntags) + " is negative");
    const int k = cell_node_count(ct);
    need_items(u64(follow), 4 * (1 + u64(ntags) + u64(k)), "$Elements");
    reserve_cell_nodes(u64(follow) * u64(k));
    for (i32 j = 0; j < follow; ++j) {
      const char* at = p_;
      const i32 tag = get_i32();
      if (tag <= 0) fail(at, "element tag " + std::to_string(tag) + " is not positive");
      add_element_tag(tag, at);
      mesh_.cell_types.push_back(ct);
      mesh_.cell_physical.push_back(ntags >= 1 ? load_i32(p_) : 0);
      mesh_.cell_entity.push_back(ntags >= 2 ? load_i32(p_ + 4) : 0);
      p_ += 4 * std::size_t(ntags);
      for (int v = 0; v < k; ++v) mesh_.cell_nodes.push_back(node_of(get_i32(), tag, at));
      end_cell();
      tick();
    }
  }

  // ASCII 2.2: one element a line, with its own type and tags (physical, elementary, ...).
  void read_element2_ascii() {
    skip_ws();
    const char* at = p_;
    const i64 tag = read_tag("element tag");
    add_element_tag(tag, at);
    const int type = read_int32("element type");
    CellType ct;
    if (!from_gmsh_type(type, ct)) fail(at, "element " + std::to_string(tag) + ": " + unknown_type_message(type));
    skip_ws();
    const char* tat = p_;
    const i64 ntags = read_int("number of element tags");
    if (ntags < 0) fail(tat, "number of element tags " + std::to_string(ntags) + " is negative");
    int physical = 0, entity = 0;
    for (i64 t = 0; t < ntags; ++t) {
      const int v = read_int32("element tag value");
      if (t == 0) physical = v;
      if (t == 1) entity = v;
    }
    mesh_.cell_types.push_back(ct);
    mesh_.cell_physical.push_back(physical);
    mesh_.cell_entity.push_back(entity);
    const int k = cell_node_count(ct);
    reserve_cell_nodes(u64(k));
    add_cell_nodes_ascii(k, tag);
    tick();
  }

  void read_elements4(const char* section_at) {
    read_section4(
        kElements4, [&](const Counts4& h) { begin_elements(section_at, h.items, h.max_tag); },
        [&](u64 n) { read_element_block4(n); }, [&] { return u64(mesh_.cell_types.size()); });
  }

  // A block: elements of one type and one entity, whose physical tag the entity gives.
  void read_element_block4(u64 n) {
    const Block4 blk = read_block4(kElements4);
    CellType ct;
    if (!from_gmsh_type(blk.kind, ct)) fail(blk.at, unknown_type_message(blk.kind));
    const u64 first = mesh_.cell_types.size();
    if (blk.count > n - first)
      fail(blk.at, "the element blocks hold more elements than the " + std::to_string(n) +
                       " the $Elements header declares");
    const int k = cell_node_count(ct);
    if (!binary_) check_count(blk.at, blk.count, 2 * (1 + u64(k)), "number of elements in the block");
    // The entity's physical tag, when $Entities came first (else finish() fills it in).
    int physical = 0;
    const auto it = entity_physical_.find(entity_key(blk.dim, blk.tag));
    if (it != entity_physical_.end()) physical = it->second;
    blocks_.push_back({blk.dim, blk.tag, first, blk.count});
    mesh_.cell_types.insert(mesh_.cell_types.end(), blk.count, ct);
    mesh_.cell_entity.insert(mesh_.cell_entity.end(), blk.count, blk.tag);
    mesh_.cell_physical.insert(mesh_.cell_physical.end(), blk.count, physical);
    if (binary_) need_items(blk.count, 8 * (1 + u64(k)), "$Elements");
    reserve_cell_nodes(blk.count * u64(k));
    if (binary_) read_element_block4_binary(blk.count, k);
    else read_element_block4_ascii(blk.count, k);
  }

  void read_element_block4_binary(u64 count, int k) {
    for (u64 j = 0; j < count; ++j) {
      const char* at = p_;
      const i64 tag = get_tag("element tag");
      add_element_tag(tag, at);
      for (int v = 0; v < k; ++v) {
        const u64 nt = get_u64();
        const i64 idx = nt <= u64(std::numeric_limits<i64>::max()) ? node_index_.find(i64(nt)) : -1;
        if (idx < 0)
          fail(at, "element " + std::to_string(tag) + " refers to node " + std::to_string(nt) +
                       ", which $Nodes does not define");
        mesh_.cell_nodes.push_back(idx);
      }
      end_cell();
      tick();
    }
  }

  void read_element_block4_ascii(u64 count, int k) {
    for (u64 j = 0; j < count; ++j) {
      skip_ws();
      const char* at = p_;
      const i64 tag = read_tag("element tag");
      add_element_tag(tag, at);
      add_cell_nodes_ascii(k, tag);
      tick();
    }
  }

  // ----- element data: only "coarse_id" is read; other $ElementData sections are skipped.
  void read_element_data(const char* section_at) {
    const u64 nstrings = read_count("number of string tags", 2);
    std::string name;
    for (u64 i = 0; i < nstrings; ++i) {
      std::string s = read_quoted("string tag");
      if (i == 0) name = std::move(s);
    }
    if (name != "coarse_id") {
      skip_section("ElementData", section_at);
      return;
    }
    const char* count_at = nullptr;
    const u64 n = read_coarse_tags(count_at);
    if (binary_) line_end();
    check_count(count_at, n, binary_ ? 12 : 4, "number of \"coarse_id\" entries");
    if (coarse_.empty() && have_elements_) coarse_.assign(mesh_.cell_types.size(), kUnsetCoarse);
    read_coarse_entries(n);
    expect_end("ElementData", " (more entries than the declared count?)");
  }

  // The real and integer tags of "coarse_id": returns the number of entries, and where it is.
  u64 read_coarse_tags(const char*& count_at) {
    const u64 nreals = read_count("number of real tags", 2);
    for (u64 i = 0; i < nreals; ++i) read_double("real tag");
    skip_ws();
    const char* iat = p_;
    const u64 nints = read_count("number of integer tags", 2);
    if (nints < 3)
      fail(iat, "$ElementData \"coarse_id\" needs 3 integer tags (time step, number of components, "
                "number of entries), found " + std::to_string(nints));
    i64 ints[3] = {0, 0, 0};
    const char* comp_at = nullptr;
    for (u64 i = 0; i < nints; ++i) {
      skip_ws();
      if (i == 1) comp_at = p_;
      if (i == 2) count_at = p_;
      const i64 v = read_int("integer tag");
      if (i < 3) ints[i] = v;
    }
    if (ints[1] != 1)
      fail(comp_at, "\"coarse_id\" element data must have 1 component, not " + std::to_string(ints[1]));
    if (ints[2] < 0) fail(count_at, "number of \"coarse_id\" entries " + std::to_string(ints[2]) + " is negative");
    return u64(ints[2]);
  }

  // The entries (element tag, value): whole numbers >= 0, or -1 for none; kept aside until
  // $Elements when it comes later. (One loop: a call per entry costs a tenth more.)
  void read_coarse_entries(u64 n) {
    for (u64 i = 0; i < n; ++i) {
      const char* at;
      i64 tag;
      double v;
      if (binary_) {
        need(12, "$ElementData");
        at = p_;
        tag = get_i32();
        v = get_f64();
      } else {
        skip_ws();
        at = p_;
        tag = read_int("element tag of a \"coarse_id\" entry");
        v = read_double("\"coarse_id\" value");
      }
      if (!std::isfinite(v) || v != std::floor(v) || v < -1 || v > kMaxExactInteger)
        fail(at, "\"coarse_id\" of element " + std::to_string(tag) + " is " + format_value(v) +
                     ", not a whole number >= 0 (or -1 for none)");
      if (have_elements_) set_coarse(tag, i64(v), at);
      else pending_coarse_.push_back({tag, i64(v), at});
      tick();
    }
  }

  static std::string format_value(double v) {
    char buf[40];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
  }

  void set_coarse(i64 tag, i64 value, const char* at) {
    const i64 c = elem_index_.find(tag);
    if (c < 0)
      fail(at, "\"coarse_id\" is given for element " + std::to_string(tag) + ", which $Elements does not define");
    if (coarse_[std::size_t(c)] != kUnsetCoarse)
      fail(at, "\"coarse_id\" is given twice for element " + std::to_string(tag));
    coarse_[std::size_t(c)] = value;
  }

  // ----- the end
  void finish() {
    if (!have_nodes_) fail(e_, "no $Nodes section: not a mesh, or a truncated file");
    if (!have_elements_) fail(e_, "no $Elements section: truncated file?");
    if (v4_ && entities_after_elements_)
      for (const Block& blk : blocks_) {
        const auto it = entity_physical_.find(entity_key(blk.dim, blk.tag));
        if (it != entity_physical_.end() && it->second != 0)
          std::fill_n(mesh_.cell_physical.begin() + std::ptrdiff_t(blk.first), blk.count, it->second);
      }
    if (!pending_coarse_.empty()) {
      if (coarse_.empty()) coarse_.assign(mesh_.cell_types.size(), kUnsetCoarse);
      for (const Pending& q : pending_coarse_) set_coarse(q.tag, q.value, q.at);
    }
    if (!coarse_.empty()) {
      for (i64& v : coarse_)
        if (v == kUnsetCoarse) v = -1;
      mesh_.cell_coarse_id = std::move(coarse_);
    }
    mesh_.node_tags = node_tags_.take();
    mesh_.cell_tags = cell_tags_.take();
#if defined(DFNKIT_CHECKS)
    std::string why;
    if (!mesh_.is_valid(&why)) DFN_ASSERT(false, ("read_msh built an invalid mesh: " + why).c_str());
#endif
  }


  struct Block {
    int dim, tag;
    u64 first, count;
  };
  struct Pending {
    i64 tag, value;
    const char* at;
  };

  bool v4_ = false;
  bool have_nodes_ = false, have_elements_ = false, have_entities_ = false;
  bool entities_after_elements_ = false;

  Mesh mesh_;
  TagList node_tags_, cell_tags_;
  TagIndex node_index_, elem_index_;
  std::unordered_map<u64, int> entity_physical_;
  std::vector<Block> blocks_;
  std::vector<i64> coarse_;
  std::vector<Pending> pending_coarse_;
};

}  // namespace

Mesh read_msh_buffer(std::string_view data, const std::string& name_for_messages,
                     const MshReadOptions& options) {
  return Reader(data, name_for_messages, options).run();
}

Mesh read_msh(const std::string& path, const MshReadOptions& options) {
  const MappedFile file(path);
  if (file.failure() == MappedFile::Failure::Open)
    throw FileError(path + ": cannot open for reading: " + std::strerror(file.error()));
  if (file.failure() == MappedFile::Failure::Read)
    throw FileError(path + ": read failed: " + std::strerror(file.error()));
  return read_msh_buffer(file.view(), path, options);
}

}  // namespace dfn::io
