// Gmsh .msh 2.2 / 4.1 writer (see msh.h for what is written).
//
// Speed: text is formatted with std::to_chars and binary data copied with memcpy straight
// into the output buffer (output_buffer.h), flushed in big writes; nothing is allocated per
// node or element. The long sections (node coordinates in ASCII, elements, element data)
// are formatted in chunks in parallel and written in order (parallel_format.h), inside a
// task arena of MshWriteOptions::threads: the same bytes for any thread count.

#include "dfnkit/io/msh.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <set>
#include <tuple>
#include <unordered_map>
#include <utility>
#include <vector>

#include "dfnkit/io/atomic_file.h"
#include "dfnkit/kernel/error.h"
#include "msh_common.h"
#include "output_buffer.h"
#include "parallel_format.h"

#include <oneapi/tbb/parallel_sort.h>
#include <oneapi/tbb/task_arena.h>

namespace dfn::io {

namespace {

using namespace detail;

// ---------------------------------------------------------------------------------------
// Writer.

class Writer {
 public:
  Writer(const Mesh& mesh, const MshWriteOptions& options, const std::string& name)
      : m_(mesh), opt_(options), name_(name) {}

  /// Throws InputError when the mesh cannot be written in the requested format.
  void validate() const {
    std::string why;
    if (!m_.is_valid(&why)) reject("the mesh is not valid: " + why);
    for (const PhysicalGroup& g : m_.physical_groups)
      if (g.name.find_first_of("\"\n\r") != std::string::npos)
        reject("physical group " + dim_tag(g.dim, g.tag) +
               " has a name with a double quote or a line break, which .msh cannot store");
    const bool v22 = opt_.version == MshVersion::V22;
    if (v22) {
      for (i64 t : m_.node_tags)
        if (t > kInt32Max) reject("node tag " + std::to_string(t) + " does not fit the int of .msh 2.2; write .msh 4.1");
      for (i64 t : m_.cell_tags)
        if (t > kInt32Max) reject("element tag " + std::to_string(t) + " does not fit the int of .msh 2.2; write .msh 4.1");
    }
    if (!m_.cell_coarse_id.empty()) {
      for (std::size_t c = 0; c < m_.cell_count(); ++c) {
        const i64 v = m_.cell_coarse_id[c];
        if (v < -1 || double(v) > kMaxExactInteger)
          reject("coarse id " + std::to_string(v) + " of element " + std::to_string(m_.cell_tag(c)) +
                 " is not -1 or a whole number up to 2^53");
        if (m_.cell_tag(c) > kInt32Max)
          reject("element tag " + std::to_string(m_.cell_tag(c)) +
                 " does not fit the int that $ElementData (coarse_id) uses");
      }
    }
  }

  void write(OutputBuffer& out) {
    if (opt_.threads < 0) reject("threads is " + std::to_string(opt_.threads) + "; give 0 (all cores) or more");
    tbb::task_arena arena(opt_.threads > 0 ? opt_.threads : tbb::task_arena::automatic);
    arena.execute([&] { write_sections(out); });
  }

 private:
  void write_sections(OutputBuffer& out) {
    total_ = std::max<std::size_t>(m_.node_count() + m_.cell_count() + m_.cell_coarse_id.size(), 1);
    step_ = std::max<std::size_t>(total_ / 100, 1);
    next_ = opt_.progress ? 0 : std::numeric_limits<std::size_t>::max();
    format(out);
    physical_names(out);
    if (opt_.version == MshVersion::V41) {
      build_entities();
      entities(out);
      nodes4(out);
      elements4(out);
    } else {
      nodes2(out);
      elements2(out);
    }
    element_data(out);
    if (opt_.progress) opt_.progress(1.0);
  }

  // Items [first, last) formatted by format(buffer, begin, end), in parallel chunks written
  // in order; progress ticks after each chunk.
  template <class Format>
  void parallel(OutputBuffer& out, std::size_t first, std::size_t last, Format&& format) {
    pf_.run(out, first, last, format, [&](std::size_t items) { tick(items); });
  }
  [[noreturn]] void reject(const std::string& why) const {
    throw dfn::kernel::InputError(name_ + ": cannot write .msh: " + why);
  }

  void tick(std::size_t items = 1) {
    done_ += items;
    if (done_ >= next_) {
      opt_.progress(std::min(1.0, double(done_) / double(total_)));
      next_ = done_ + step_;
    }
  }

  bool binary() const { return opt_.binary; }

  // A section's count line.
  static void count_line(OutputBuffer& out, u64 n) {
    char* p = out.room(24);
    p = put_int(p, i64(n));
    *p++ = '\n';
    out.done(p);
  }

  // The $End line; binary data before it ends with a line break of its own.
  void end_section(OutputBuffer& out, const char* end_line) {
    if (binary()) out.put("\n");
    out.put(end_line);
  }

  void format(OutputBuffer& out) {
    out.put("$MeshFormat\n");
    out.put(opt_.version == MshVersion::V41 ? "4.1 " : "2.2 ");
    out.put(binary() ? "1 8\n" : "0 8\n");
    if (binary()) {
      out.raw<i32>(1);
      out.put("\n");
    }
    out.put("$EndMeshFormat\n");
  }

  void physical_names(OutputBuffer& out) {
    if (m_.physical_groups.empty()) return;
    out.put("$PhysicalNames\n");
    count_line(out, m_.physical_groups.size());
    for (const PhysicalGroup& g : m_.physical_groups) {
      char* p = out.room(64 + g.name.size());
      p = put_int(p, g.dim);
      *p++ = ' ';
      p = put_int(p, g.tag);
      *p++ = ' ';
      *p++ = '"';
      std::memcpy(p, g.name.data(), g.name.size());
      p += g.name.size();
      *p++ = '"';
      *p++ = '\n';
      out.done(p);
    }
    out.put("$EndPhysicalNames\n");
  }

  // ----- 4.1 entities: one per (dim, tag), split when one tag carries several physicals.
  struct Entity {
    int dim, tag, physical;
    double lo[3], hi[3];

    void add(const Point3& x) {
      lo[0] = std::min(lo[0], x.x), hi[0] = std::max(hi[0], x.x);
      lo[1] = std::min(lo[1], x.y), hi[1] = std::max(hi[1], x.y);
      lo[2] = std::min(lo[2], x.z), hi[2] = std::max(hi[2], x.z);
    }
  };

  void build_entities() {
    const std::size_t m = m_.cell_count();
    std::unordered_map<u64, int> by_tag;  // (dim, tag) -> entity keeping that tag
    std::map<std::tuple<int, int, int>, int> split;  // (dim, tag, physical) -> new entity
    cell_entity_.resize(m);
    int prev_dim = -1, prev_tag = 0, prev_phys = 0, prev = -1;
    for (std::size_t c = 0; c < m; ++c) {
      const int d = cell_dimension(m_.cell_types[c]);
      const int tag = m_.cell_entity[c], phys = m_.cell_physical[c];
      if (d != prev_dim || tag != prev_tag || phys != prev_phys) {
        const auto [it, fresh] = by_tag.try_emplace(entity_key(d, tag), int(ents_.size()));
        if (fresh) {
          ents_.push_back(new_entity(d, tag, phys));
          prev = it->second;
        } else if (ents_[std::size_t(it->second)].physical == phys) {
          prev = it->second;
        } else {
          const auto [sit, sfresh] = split.try_emplace({d, tag, phys}, int(ents_.size()));
          if (sfresh) ents_.push_back(new_entity(d, fresh_tag(d), phys));
          prev = sit->second;
        }
        prev_dim = d;
        prev_tag = tag;
        prev_phys = phys;
      }
      cell_entity_[c] = prev;
      Entity& e = ents_[std::size_t(prev)];
      const i64* nd = m_.cell(c);
      for (int v = 0; v < m_.cell_size(c); ++v) e.add(m_.nodes[std::size_t(nd[v])]);
    }
    choose_node_entity();
  }

  // The node block's entity: the first cell of the highest dimension, or, without cells, a
  // volume entity holding every node.
  void choose_node_entity() {
    node_entity_ = -1;
    int best_dim = -1;
    for (std::size_t c = 0; c < m_.cell_count(); ++c) {
      const int d = cell_dimension(m_.cell_types[c]);
      if (d > best_dim) best_dim = d, node_entity_ = cell_entity_[c];
      if (d == 3) break;
    }
    if (node_entity_ < 0 && m_.node_count() > 0) {
      node_entity_ = int(ents_.size());
      ents_.push_back(new_entity(3, 1, 0));  // no cells: no other entity exists
      for (const Point3& x : m_.nodes) ents_.back().add(x);
    }
  }

  // An entity tag of dimension d that no cell uses and no earlier split took: above the
  // largest one in use, or, when that is INT_MAX, the smallest free positive tag.
  int fresh_tag(int d) {
    if (used_[d].empty()) {
      for (std::size_t c = 0; c < m_.cell_count(); ++c)
        if (cell_dimension(m_.cell_types[c]) == d) used_[d].insert(m_.cell_entity[c]);
      next_free_[d] = *used_[d].rbegin() < std::numeric_limits<int>::max() ? std::max(*used_[d].rbegin() + 1, 1) : 1;
    }
    while (used_[d].count(next_free_[d])) {
      if (next_free_[d] == std::numeric_limits<int>::max())
        reject("no free entity tag is left in dimension " + std::to_string(d));
      ++next_free_[d];
    }
    used_[d].insert(next_free_[d]);
    return next_free_[d];
  }

  static Entity new_entity(int dim, int tag, int physical) {
    const double inf = std::numeric_limits<double>::infinity();
    return Entity{dim, tag, physical, {inf, inf, inf}, {-inf, -inf, -inf}};
  }

  void entities(OutputBuffer& out) {
    std::vector<int> order(ents_.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = int(i);
    // (dim, tag) is unique per entity, so any sort gives this order.
    tbb::parallel_sort(order.begin(), order.end(), [&](int a, int b) {
      const Entity &x = ents_[std::size_t(a)], &y = ents_[std::size_t(b)];
      return x.dim != y.dim ? x.dim < y.dim : x.tag < y.tag;
    });
    u64 count[4] = {0, 0, 0, 0};
    for (const Entity& e : ents_) ++count[e.dim];
    out.put("$Entities\n");
    if (binary()) {
      for (u64 n : count) out.raw<u64>(n);
    } else {
      char* p = out.room(100);
      for (int d = 0; d < 4; ++d) {
        p = put_int(p, i64(count[d]));
        *p++ = d < 3 ? ' ' : '\n';
      }
      out.done(p);
    }
    for (int i : order) entity(out, ents_[std::size_t(i)]);
    end_section(out, "$EndEntities\n");
  }

  // One entity: tag, bounding box, its physical tag (if any), no bounding entities.
  void entity(OutputBuffer& out, const Entity& e) {
    double box[6];
    for (int k = 0; k < 3; ++k) {
      // An entity always has a cell with nodes, so its box is finite; guard anyway.
      box[k] = std::isfinite(e.lo[k]) ? e.lo[k] : 0.0;
      box[k + 3] = std::isfinite(e.hi[k]) ? e.hi[k] : 0.0;
    }
    const int nbox = e.dim == 0 ? 3 : 6;
    if (binary()) {
      out.raw<i32>(e.tag);
      for (int k = 0; k < nbox; ++k) out.raw<double>(box[k]);
      out.raw<u64>(e.physical != 0 ? 1 : 0);
      if (e.physical != 0) out.raw<i32>(e.physical);
      if (e.dim > 0) out.raw<u64>(0);
      return;
    }
    char* p = out.room(300);
    p = put_int(p, e.tag);
    for (int k = 0; k < nbox; ++k) {
      *p++ = ' ';
      p = put_double(p, box[k]);
    }
    if (e.physical != 0) {
      std::memcpy(p, " 1 ", 3);
      p = put_int(p + 3, e.physical);
    } else {
      std::memcpy(p, " 0", 2);
      p += 2;
    }
    if (e.dim > 0) {
      std::memcpy(p, " 0", 2);
      p += 2;
    }
    *p++ = '\n';
    out.done(p);
  }

  std::pair<i64, i64> tag_range(std::size_t n, const std::vector<i64>& tags) const {
    if (n == 0) return {0, 0};
    if (tags.empty()) return {1, i64(n)};
    const auto [lo, hi] = std::minmax_element(tags.begin(), tags.end());
    return {*lo, *hi};
  }

  // The counts that open a 4.1 $Nodes or $Elements section, or a block header: four
  // numbers, the last a size_t.
  void counts4(OutputBuffer& out, u64 blocks, u64 n, i64 lo, i64 hi) {
    if (binary()) {
      out.raw<u64>(blocks);
      out.raw<u64>(n);
      out.raw<u64>(u64(lo));
      out.raw<u64>(u64(hi));
      return;
    }
    char* p = out.room(100);
    p = put_int(p, i64(blocks));
    *p++ = ' ';
    p = put_int(p, i64(n));
    *p++ = ' ';
    p = put_int(p, lo);
    *p++ = ' ';
    p = put_int(p, hi);
    *p++ = '\n';
    out.done(p);
  }

  // A block header: entity dimension and tag, a third int (parametric flag or element
  // type), and the block's size.
  void block_header4(OutputBuffer& out, const Entity& e, int third, u64 count) {
    if (binary()) {
      out.raw<i32>(e.dim);
      out.raw<i32>(e.tag);
      out.raw<i32>(third);
      out.raw<u64>(count);
      return;
    }
    char* p = out.room(100);
    p = put_int(p, e.dim);
    *p++ = ' ';
    p = put_int(p, e.tag);
    *p++ = ' ';
    p = put_int(p, third);
    *p++ = ' ';
    p = put_int(p, i64(count));
    *p++ = '\n';
    out.done(p);
  }

  void nodes4(OutputBuffer& out) {
    const std::size_t n = m_.node_count();
    const auto [lo, hi] = tag_range(n, m_.node_tags);
    out.put("$Nodes\n");
    counts4(out, n > 0 ? 1 : 0, n, lo, hi);
    if (n > 0) {  // one block, not parametric
      block_header4(out, ents_[std::size_t(node_entity_)], 0, n);
      if (binary()) node_block4_binary(out);
      else node_block4_ascii(out);
    }
    end_section(out, "$EndNodes\n");
  }

  void node_block4_binary(OutputBuffer& out) {
    const std::size_t n = m_.node_count();
    for (std::size_t i = 0; i < n; ++i) out.raw<u64>(u64(m_.node_tag(i)));
    // Coordinates: the array is already three native doubles per node.
    const std::size_t chunk = std::size_t(1) << 10;
    for (std::size_t i = 0; i < n; i += chunk) {
      const std::size_t k = std::min(chunk, n - i);
      out.bytes(m_.nodes.data() + i, k * sizeof(Point3));
      tick(k);
    }
  }

  void node_block4_ascii(OutputBuffer& out) {
    const std::size_t n = m_.node_count();
    for (std::size_t i = 0; i < n; ++i) {
      char* p = out.room(24);
      p = put_int(p, m_.node_tag(i));
      *p++ = '\n';
      out.done(p);
    }
    parallel(out, 0, n, [&](OutputBuffer& b, std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) b.done(put_xyz(b.room(100), m_.nodes[i]));
    });
  }

  static char* put_xyz(char* p, const Point3& x) {
    p = put_double(p, x.x);
    *p++ = ' ';
    p = put_double(p, x.y);
    *p++ = ' ';
    p = put_double(p, x.z);
    *p++ = '\n';
    return p;
  }

  void elements4(OutputBuffer& out) {
    const std::size_t m = m_.cell_count();
    const auto [lo, hi] = tag_range(m, m_.cell_tags);
    // Blocks: runs of cells with the same type and entity, so cell order is kept.
    u64 nblocks = 0;
    for (std::size_t c = 0; c < m; ++c)
      if (c == 0 || m_.cell_types[c] != m_.cell_types[c - 1] || cell_entity_[c] != cell_entity_[c - 1]) ++nblocks;
    out.put("$Elements\n");
    counts4(out, nblocks, m, lo, hi);
    std::size_t c = 0;
    while (c < m) {
      std::size_t end = c + 1;
      while (end < m && m_.cell_types[end] == m_.cell_types[c] && cell_entity_[end] == cell_entity_[c]) ++end;
      block_header4(out, ents_[std::size_t(cell_entity_[c])], gmsh_type(m_.cell_types[c]), end - c);
      parallel(out, c, end, [&](OutputBuffer& b, std::size_t begin, std::size_t stop) {
        if (binary()) element_block4_binary(b, begin, stop);
        else element_block4_ascii(b, begin, stop);
      });
      c = end;
    }
    end_section(out, "$EndElements\n");
  }

  // Cells [c, end), all of one type: each its tag and its node tags, size_t each.
  void element_block4_binary(OutputBuffer& out, std::size_t c, std::size_t end) {
    const int k = cell_node_count(m_.cell_types[c]);
    for (std::size_t j = c; j < end; ++j) {
      char* p = out.room(8 * 9);
      const u64 t = u64(m_.cell_tag(j));
      std::memcpy(p, &t, 8);
      p += 8;
      const i64* nd = m_.cell(j);
      for (int v = 0; v < k; ++v, p += 8) {
        const u64 nt = u64(m_.node_tag(std::size_t(nd[v])));
        std::memcpy(p, &nt, 8);
      }
      out.done(p);
    }
  }

  void element_block4_ascii(OutputBuffer& out, std::size_t c, std::size_t end) {
    const int k = cell_node_count(m_.cell_types[c]);
    for (std::size_t j = c; j < end; ++j) {
      char* p = out.room(24 * 9 + 16);
      p = put_int(p, m_.cell_tag(j));
      const i64* nd = m_.cell(j);
      for (int v = 0; v < k; ++v) {
        *p++ = ' ';
        p = put_int(p, m_.node_tag(std::size_t(nd[v])));
      }
      *p++ = '\n';
      out.done(p);
    }
  }

  // A binary 2.2 record: an int tag, then n bytes.
  static void tagged_binary(OutputBuffer& out, i32 tag, const void* payload, std::size_t n) {
    char* p = out.room(4 + n);
    std::memcpy(p, &tag, 4);
    std::memcpy(p + 4, payload, n);
    out.done(p + 4 + n);
  }

  void nodes2(OutputBuffer& out) {
    const std::size_t n = m_.node_count();
    out.put("$Nodes\n");
    count_line(out, n);
    parallel(out, 0, n, [&](OutputBuffer& b, std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) {
        if (binary()) {
          tagged_binary(b, i32(m_.node_tag(i)), &m_.nodes[i], sizeof(Point3));
        } else {
          char* p = b.room(120);
          p = put_int(p, m_.node_tag(i));
          *p++ = ' ';
          b.done(put_xyz(p, m_.nodes[i]));
        }
      }
    });
    end_section(out, "$EndNodes\n");
  }

  void elements2(OutputBuffer& out) {
    const std::size_t m = m_.cell_count();
    out.put("$Elements\n");
    count_line(out, m);
    std::size_t c = 0;
    while (c < m) {
      const CellType ct = m_.cell_types[c];
      const int type = gmsh_type(ct), k = cell_node_count(ct);
      std::size_t end = c + 1;
      if (binary()) {
        while (end < m && m_.cell_types[end] == ct && end - c < std::size_t(kInt32Max)) ++end;
        const i32 header[3] = {type, i32(end - c), 2};
        out.bytes(header, sizeof header);
      }
      parallel(out, c, end, [&](OutputBuffer& b, std::size_t begin, std::size_t stop) {
        for (std::size_t j = begin; j < stop; ++j) {
          if (binary()) element2_binary(b, j, k);
          else element2_ascii(b, j, type, k);
        }
      });
      c = end;
    }
    end_section(out, "$EndElements\n");
  }

  // A 2.2 element with its two tags (physical, entity): binary in a block of its type,
  // ASCII with its type.
  void element2_binary(OutputBuffer& out, std::size_t j, int k) {
    const i64* nd = m_.cell(j);
    char* p = out.room(4 * 11);
    i32 rec[11] = {i32(m_.cell_tag(j)), m_.cell_physical[j], m_.cell_entity[j]};
    for (int v = 0; v < k; ++v) rec[3 + v] = i32(m_.node_tag(std::size_t(nd[v])));
    std::memcpy(p, rec, 4 * std::size_t(3 + k));
    out.done(p + 4 * (3 + k));
  }

  void element2_ascii(OutputBuffer& out, std::size_t j, int type, int k) {
    const i64* nd = m_.cell(j);
    char* p = out.room(24 * 12);
    p = put_int(p, m_.cell_tag(j));
    *p++ = ' ';
    p = put_int(p, type);
    std::memcpy(p, " 2 ", 3);
    p = put_int(p + 3, m_.cell_physical[j]);
    *p++ = ' ';
    p = put_int(p, m_.cell_entity[j]);
    for (int v = 0; v < k; ++v) {
      *p++ = ' ';
      p = put_int(p, m_.node_tag(std::size_t(nd[v])));
    }
    *p++ = '\n';
    out.done(p);
  }

  void element_data(OutputBuffer& out) {
    if (m_.cell_coarse_id.empty()) return;
    const std::size_t m = m_.cell_count();
    out.put("$ElementData\n1\n\"coarse_id\"\n1\n0\n3\n0\n1\n");
    count_line(out, m);
    parallel(out, 0, m, [&](OutputBuffer& b, std::size_t begin, std::size_t end) {
      for (std::size_t c = begin; c < end; ++c) {
        if (binary()) {
          const double v = double(m_.cell_coarse_id[c]);  // element data values are doubles
          tagged_binary(b, i32(m_.cell_tag(c)), &v, sizeof v);
        } else {
          char* p = b.room(48);
          p = put_int(p, m_.cell_tag(c));
          *p++ = ' ';
          p = put_int(p, m_.cell_coarse_id[c]);
          *p++ = '\n';
          b.done(p);
        }
      }
    });
    end_section(out, "$EndElementData\n");
  }

  const Mesh& m_;
  const MshWriteOptions& opt_;
  const std::string name_;
  std::vector<Entity> ents_;
  std::vector<int> cell_entity_;  // index into ents_
  std::set<int> used_[4];         // entity tags in use, per dimension (only when splitting)
  int next_free_[4] = {1, 1, 1, 1};
  int node_entity_ = -1;
  std::size_t total_ = 1, step_ = 1, done_ = 0, next_ = 0;
  ParallelFormat pf_;
};

}  // namespace

std::string write_msh_buffer(const Mesh& mesh, const MshWriteOptions& options) {
  Writer w(mesh, options, "<buffer>");
  w.validate();
  OutputBuffer out(nullptr);
  w.write(out);
  return out.take();
}

void write_msh(const Mesh& mesh, const std::string& path, const MshWriteOptions& options) {
  Writer w(mesh, options, path);
  w.validate();  // before the file exists: a mesh we cannot write leaves nothing behind
  AtomicOutputFile file(path);
  OutputBuffer out(&file.stream());
  w.write(out);
  out.finish();
  file.commit();
}

}  // namespace dfn::io
