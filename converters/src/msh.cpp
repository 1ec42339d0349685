// Gmsh .msh 2.2 / 4.1 reader and writer (see msh.h for what is read and written).
//
// Speed: the whole file is mapped (or read in one block) and parsed in place (no iostreams,
// no per-line strings): integers by hand, doubles with std::from_chars, binary data with
// memcpy; arrays are reserved once from the header counts and filled by push_back. Output
// is formatted with std::to_chars into a large buffer flushed in big writes. Tags map to
// indices through a dense array (with a hash table for tags far above the count), so there
// is no allocation per node or element.
//
// Locations: ASCII errors give the line, counted only when an error is thrown; binary files
// give byte offsets. Every header count is checked against the bytes left before any
// allocation it drives.

#include "dfnkit/io/msh.h"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <ostream>
#include <set>
#include <tuple>
#include <unordered_map>
#include <utility>
#include <vector>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "dfnkit/io/atomic_file.h"
#include "dfnkit/io/parse_error.h"
#include "dfnkit/kernel/check.h"

namespace dfn::io {

namespace {

using i64 = std::int64_t;
using u64 = std::uint64_t;
using i32 = std::int32_t;
using u32 = std::uint32_t;

static_assert(sizeof(Point3) == 3 * sizeof(double), "Point3 must be three packed doubles");
static_assert(std::numeric_limits<double>::is_iec559, "IEEE doubles are assumed");

constexpr i64 kInt32Max = std::numeric_limits<i32>::max();
constexpr double kMaxExactInteger = 9007199254740992.0;  // 2^53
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

// ---------------------------------------------------------------------------------------
// Large arrays about to be filled: ask Linux for transparent huge pages, which cuts the page
// faults of their first touch (the main system-time cost of reading a large mesh) about
// 500-fold. A hint; nothing changes where it is not supported.

template <class T>
void advise_huge_pages(const std::vector<T>& v) {
#if defined(MADV_HUGEPAGE)
  const std::size_t bytes = v.capacity() * sizeof(T);
  constexpr std::uintptr_t kHuge = std::uintptr_t(2) << 20;
  if (bytes < 4 * kHuge) return;
  const std::uintptr_t start = reinterpret_cast<std::uintptr_t>(v.data());
  const std::uintptr_t b = (start + kHuge - 1) & ~(kHuge - 1), e = (start + bytes) & ~(kHuge - 1);
  if (e > b) ::madvise(reinterpret_cast<void*>(b), e - b, MADV_HUGEPAGE);
#else
  (void)v;
#endif
}

template <class T>
void reserve_huge(std::vector<T>& v, std::size_t n) {
  v.reserve(n);
  advise_huge_pages(v);
}

// ---------------------------------------------------------------------------------------
// Byte order.

inline u32 bswap32(u32 v) { return __builtin_bswap32(v); }
inline u64 bswap64(u64 v) { return __builtin_bswap64(v); }

// ---------------------------------------------------------------------------------------
// Tag -> 0-based index. Tags below a bound proportional to the count live in a dense array;
// larger ones in an open-addressing hash table. No allocation per insert (amortized).

class TagIndex {
 public:
  /// count: expected number of tags; max_hint: the largest tag the file's header claims
  /// (0 when unknown). Both only size the dense part; any tag works.
  void reset(u64 count, u64 max_hint) {
    u64 cap = 2 * count + 1024;
    if (max_hint > 0 && max_hint < cap) cap = max_hint + 1;
    if (count >= std::numeric_limits<u32>::max()) cap = 0;  // indices would not fit: hash only
    dense_.clear();
    reserve_huge(dense_, std::size_t(cap));
    dense_.resize(std::size_t(cap), 0);
    keys_.clear();
    vals_.clear();
    used_ = 0;
  }

  /// False when `tag` is already present. Precondition: tag >= 1, index >= 0.
  bool insert(i64 tag, i64 index) {
    if (u64(tag) < dense_.size()) {
      u32& slot = dense_[std::size_t(tag)];
      if (slot != 0) return false;
      slot = u32(index + 1);
      return true;
    }
    if (2 * (used_ + 1) > keys_.size()) grow();
    std::size_t h = slot_of(tag);
    while (keys_[h] != 0) {
      if (keys_[h] == tag) return false;
      h = (h + 1) & (keys_.size() - 1);
    }
    keys_[h] = tag;
    vals_[h] = index;
    ++used_;
    return true;
  }

  /// The index of `tag`, or -1.
  i64 find(i64 tag) const {
    if (u64(tag) < dense_.size()) return i64(dense_[std::size_t(tag)]) - 1;
    if (keys_.empty() || tag <= 0) return -1;
    std::size_t h = slot_of(tag);
    while (keys_[h] != 0) {
      if (keys_[h] == tag) return vals_[h];
      h = (h + 1) & (keys_.size() - 1);
    }
    return -1;
  }

 private:
  std::size_t slot_of(i64 tag) const {
    return std::size_t((u64(tag) * 0x9E3779B97F4A7C15ull) >> (64 - shift_));
  }
  void grow() {
    std::vector<i64> old_keys = std::move(keys_), old_vals = std::move(vals_);
    const std::size_t cap = old_keys.empty() ? 64 : 2 * old_keys.size();
    shift_ = std::countr_zero(cap);
    keys_.assign(cap, 0);
    vals_.assign(cap, -1);
    for (std::size_t i = 0; i < old_keys.size(); ++i) {
      if (old_keys[i] == 0) continue;
      std::size_t h = slot_of(old_keys[i]);
      while (keys_[h] != 0) h = (h + 1) & (cap - 1);
      keys_[h] = old_keys[i];
      vals_[h] = old_vals[i];
    }
  }

  std::vector<u32> dense_;        // index + 1 of tag t at [t]; 0 = absent
  std::vector<i64> keys_, vals_;  // key 0 = empty slot (tags are >= 1)
  std::size_t used_ = 0;
  int shift_ = 6;
};

// Tags in file order, stored only once they stop being 1, 2, 3, ... (the common case needs
// no array at all, and Mesh wants "empty" for exactly that case).
class TagList {
 public:
  void reserve(u64 n) { reserve_ = n; }
  void push_back(i64 tag) {
    if (identity_ && tag == i64(size_) + 1) {
      ++size_;
      return;
    }
    if (identity_) {  // materialize 1..size_ first
      identity_ = false;
      reserve_huge(tags_, std::max<u64>(reserve_, size_ + 1));
      for (u64 i = 0; i < size_; ++i) tags_.push_back(i64(i) + 1);
    }
    tags_.push_back(tag);
    ++size_;
  }
  u64 size() const { return size_; }
  i64 operator[](u64 i) const { return identity_ ? i64(i) + 1 : tags_[std::size_t(i)]; }
  /// The Mesh form: empty when the tags are 1..N.
  std::vector<i64> take() { return std::move(tags_); }

 private:
  std::vector<i64> tags_;
  u64 size_ = 0, reserve_ = 0;
  bool identity_ = true;
};

u64 entity_key(int dim, int tag) { return (u64(u32(dim)) << 32) | u64(u32(tag)); }

inline bool is_space(char c) {
  return c == ' ' || c == '\n' || c == '\r' || c == '\t' || c == '\v' || c == '\f';
}

std::string dim_tag(int dim, i64 tag) {
  return "(" + std::to_string(dim) + ", " + std::to_string(tag) + ")";
}

// ---------------------------------------------------------------------------------------
// Reader.

class Reader {
 public:
  Reader(std::string_view data, const std::string& name, const MshReadOptions& options)
      : b_(data.data()), e_(data.data() + data.size()), p_(b_), name_(name),
        progress_(options.progress) {
    has_progress_ = bool(progress_);
    step_ = std::max<std::size_t>(data.size() / 100, 1);
    next_report_ = has_progress_ ? b_ : e_;
  }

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
  // ----- errors and locations
  [[noreturn]] void fail(const char* at, const std::string& message) const {
    if (binary_) throw ParseError(name_, 0, message, i64(at - b_));
    throw ParseError(name_, 1 + i64(std::count(b_, at, '\n')), message);
  }

  // The token at `at`, quoted and shortened, for messages.
  std::string describe(const char* at) const {
    if (at >= e_) return "the end of the file";
    const char* q = at;
    while (q < e_ && !is_space(*q) && q - at < 40) ++q;
    if (q == at) return "a blank";
    std::string s(at, q);
    for (char& c : s)
      if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';
    return "'" + s + (q < e_ && !is_space(*q) ? "...'" : "'");
  }

  [[noreturn]] void fail_expected(const char* at, const char* what) const {
    std::string m = std::string("expected ") + what + ", found " + describe(at);
    if (at < e_ && *at == '$')
      m += " (the section ends before its declared count: wrong count or truncated file?)";
    else if (at >= e_)
      m += " (truncated file?)";
    fail(at, m);
  }

  void tick() {
    if (p_ >= next_report_ && has_progress_) {
      progress_(double(p_ - b_) / double(std::max<std::ptrdiff_t>(e_ - b_, 1)));
      next_report_ = p_ + step_;
    }
  }

  // ----- ASCII primitives
  void skip_ws() {
    while (p_ < e_ && is_space(*p_)) ++p_;
  }

  // The rest of the current line (a section header), trimmed; p_ moves past its '\n'.
  std::string header_line() {
    const char* start = p_ + 1;
    const char* nl = static_cast<const char*>(std::memchr(p_, '\n', std::size_t(e_ - p_)));
    const char* end = nl ? nl : e_;
    p_ = nl ? nl + 1 : e_;
    const char* t = end;
    while (t > start && is_space(t[-1])) --t;
    return std::string(start, t);
  }

  // Spaces, tabs and a '\r' up to and including the '\n' ending a line that binary data
  // follows (Gmsh reads such lines whole, so the data starts right after the '\n').
  void line_end() {
    while (p_ < e_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\r')) ++p_;
    if (p_ == e_) fail(p_, "the file ends where binary data should start (truncated file?)");
    if (*p_ != '\n') fail(p_, "expected the end of the line before binary data, found " + describe(p_));
    ++p_;
  }

  i64 read_int(const char* what) {
    skip_ws();
    const char* s = p_;
    const char* q = p_;
    bool neg = false;
    if (q < e_ && (*q == '-' || *q == '+')) neg = *q++ == '-';
    const char* digits = q;
    u64 v = 0;
    while (q < e_ && unsigned(*q - '0') < 10 && q - digits < 18) v = v * 10 + unsigned(*q++ - '0');
    while (q < e_ && unsigned(*q - '0') < 10) {  // long numbers: check for overflow
      if (v > (u64(std::numeric_limits<i64>::max()) - unsigned(*q - '0')) / 10)
        fail(s, std::string(what) + " " + describe(s) + " is out of range");
      v = v * 10 + unsigned(*q++ - '0');
    }
    if (q == digits || (q < e_ && !is_space(*q))) fail_expected(s, what);
    p_ = q;
    return neg ? -i64(v) : i64(v);
  }

  int read_int32(const char* what) {
    skip_ws();
    const char* s = p_;
    const i64 v = read_int(what);
    if (v < std::numeric_limits<i32>::min() || v > kInt32Max)
      fail(s, std::string(what) + " " + std::to_string(v) + " does not fit in an int");
    return int(v);
  }

  // A positive tag.
  i64 read_tag(const char* what) {
    skip_ws();
    const char* s = p_;
    const i64 v = read_int(what);
    if (v <= 0) fail(s, std::string(what) + " " + std::to_string(v) + " is not positive");
    return v;
  }

  double read_double(const char* what) {
    skip_ws();
    const char* s = p_;
    const char* q = s;
    if (q < e_ && *q == '+') ++q;  // from_chars takes no '+'
    double v = 0;
    auto [ptr, ec] = std::from_chars(q, e_, v);
    if (ec == std::errc::result_out_of_range) {
      // Overflow is an error; underflow reads as strtod gives it (zero or subnormal).
      char buf[80];
      const std::size_t n = std::min<std::size_t>(std::size_t(ptr - s), sizeof buf - 1);
      std::memcpy(buf, s, n);
      buf[n] = 0;
      v = std::strtod(buf, nullptr);
      if (std::isinf(v)) fail(s, std::string(what) + " " + describe(s) + " is out of the range of doubles");
    } else if (ec != std::errc()) {
      fail_expected(s, what);
    }
    if (ptr < e_ && !is_space(*ptr)) fail_expected(s, what);
    p_ = ptr;
    return v;
  }

  // A count of items of at least `min_bytes` bytes each, checked against what is left.
  u64 read_count(const char* what, u64 min_bytes) {
    skip_ws();
    const char* s = p_;
    const i64 v = read_int(what);
    if (v < 0) fail(s, std::string(what) + " " + std::to_string(v) + " is negative");
    check_count(s, u64(v), min_bytes, what);
    return u64(v);
  }

  void check_count(const char* at, u64 n, u64 min_bytes, const char* what) const {
    // Small counts allocate little; their truncation shows up as a missing item instead.
    const u64 left = u64(e_ - p_);
    if (n > 1024 && min_bytes > 0 && n > left / min_bytes)
      fail(at, std::string(what) + " " + std::to_string(n) +
                   " is more than the rest of the file can hold (" + std::to_string(left) +
                   " bytes left): wrong count or truncated file");
  }

  // A double-quoted string on the current line (or, leniently, a bare word).
  std::string read_quoted(const char* what) {
    skip_ws();
    if (p_ == e_) fail_expected(p_, what);
    if (*p_ != '"') {
      const char* s = p_;
      while (p_ < e_ && !is_space(*p_)) ++p_;
      return std::string(s, p_);
    }
    const char* s = p_ + 1;
    const char* q = s;
    while (q < e_ && *q != '"' && *q != '\n') ++q;
    if (q == e_ || *q != '"') fail(p_, std::string(what) + " has no closing double quote");
    p_ = q + 1;
    return std::string(s, q);
  }

  bool at_token(std::string_view tok) const {
    if (std::size_t(e_ - p_) < tok.size() || std::memcmp(p_, tok.data(), tok.size()) != 0) return false;
    const char* q = p_ + tok.size();
    return q == e_ || is_space(*q);
  }

  void expect_end(const std::string& section, const char* hint) {
    skip_ws();
    const std::string tok = "$End" + section;
    if (p_ == e_) fail(p_, "the file ends inside $" + section + " (no " + tok + "): truncated file?");
    if (!at_token(tok)) fail(p_, "expected " + tok + ", found " + describe(p_) + hint);
    p_ += tok.size();
  }

  void skip_section(const std::string& section, const char* at) {
    const std::string tok = "$End" + section;
    const std::string_view rest(p_, std::size_t(e_ - p_));
    std::size_t from = 0;
    for (;;) {
      const std::size_t k = rest.find(tok, from);
      if (k == std::string_view::npos)
        fail(at, "section $" + section + " has no " + tok + " (truncated file?)");
      const char* q = p_ + k;
      const char* after = q + tok.size();
      if ((q == b_ || q[-1] == '\n') && (after == e_ || is_space(*after))) {
        p_ = after;
        return;
      }
      from = k + 1;
    }
  }

  // ----- binary primitives
  void need(u64 bytes, const char* what) const {
    if (bytes > u64(e_ - p_))
      fail(p_, std::string("the file ends inside ") + what + " (" + std::to_string(bytes) +
                   " bytes needed, " + std::to_string(e_ - p_) + " left): truncated file?");
  }
  // Byte count of n items of `size` bytes, or fail when it overflows or exceeds the file.
  void need_items(u64 n, u64 size, const char* what) const {
    if (size == 0 || n <= u64(e_ - p_) / size) return;
    need(n <= std::numeric_limits<u64>::max() / size ? n * size : std::numeric_limits<u64>::max(), what);
  }
  i32 load_i32(const char* q) const {
    u32 v;
    std::memcpy(&v, q, 4);
    return i32(swap_ ? bswap32(v) : v);
  }
  u64 load_u64(const char* q) const {
    u64 v;
    std::memcpy(&v, q, 8);
    return swap_ ? bswap64(v) : v;
  }
  double load_f64(const char* q) const { return std::bit_cast<double>(load_u64(q)); }
  i32 get_i32() {
    const i32 v = load_i32(p_);
    p_ += 4;
    return v;
  }
  u64 get_u64() {
    const u64 v = load_u64(p_);
    p_ += 8;
    return v;
  }
  double get_f64() {
    const double v = load_f64(p_);
    p_ += 8;
    return v;
  }
  // A binary size_t tag: positive and within int64.
  i64 get_tag(const char* what) {
    const char* at = p_;
    const u64 v = get_u64();
    if (v == 0 || v > u64(std::numeric_limits<i64>::max()))
      fail(at, std::string(what) + " " + std::to_string(v) + " is not a positive 63-bit tag");
    return i64(v);
  }
  // A binary count: within the bytes left at `min_bytes` each.
  u64 get_count(const char* what, u64 min_bytes) {
    const char* at = p_;
    const u64 v = get_u64();
    check_count(at, v, min_bytes, what);
    return v;
  }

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
    const char* tat = p_;
    const i64 type = read_int("the file type (0 ASCII, 1 binary)");
    if (type != 0 && type != 1)
      fail(tat, "file type " + std::to_string(type) + " in $MeshFormat is neither 0 (ASCII) nor 1 (binary)");
    const char* sat = p_;
    const i64 size = read_int("the data size");
    if (size != 8)
      fail(sat, "data size " + std::to_string(size) +
                    " in $MeshFormat is not supported (only 8: files of 64-bit machines)");
    if (type == 1) {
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
    expect_end("MeshFormat", "");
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
    for (int dim = 0; dim < 4; ++dim) {
      const int nbox = dim == 0 ? 3 : 6;
      for (u64 i = 0; i < count[dim]; ++i) {
        skip_ws_ascii();
        const char* rec = p_;
        int tag = 0, physical = 0;
        if (binary_) {
          need(4 + 8 * nbox + 8, "$Entities");
          tag = get_i32();
          p_ += 8 * nbox;  // the bounding box: not kept
          const u64 nphys = get_count("number of physical tags", 4);
          need_items(nphys, 4, "$Entities");
          if (nphys > 0) physical = load_i32(p_);
          p_ += 4 * nphys;
          if (dim > 0) {
            need(8, "$Entities");
            const u64 nb = get_count("number of bounding entities", 4);
            need_items(nb, 4, "$Entities");
            p_ += 4 * nb;
          }
        } else {
          tag = read_int32("entity tag");
          for (int k = 0; k < nbox; ++k) read_double("entity bounding box coordinate");
          const u64 nphys = read_count("number of physical tags", 2);
          for (u64 k = 0; k < nphys; ++k) {
            const int t = read_int32("physical tag");
            if (k == 0) physical = t;
          }
          if (dim > 0) {
            const u64 nb = read_count("number of bounding entities", 2);
            for (u64 k = 0; k < nb; ++k) read_int32("bounding entity tag");
          }
        }
        if (!entity_physical_.emplace(entity_key(dim, tag), physical).second)
          fail(rec, "entity " + dim_tag(dim, tag) + " is listed twice in $Entities");
      }
    }
    expect_end("Entities", " (more entities than the declared counts?)");
  }

  void skip_ws_ascii() {
    if (!binary_) skip_ws();
  }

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
    u64 nblocks, n, max_tag;
    skip_ws_ascii();
    const char* header = p_;
    if (binary_) {
      need(32, "the $Nodes header");
      nblocks = get_count("number of node blocks", 20);
      n = get_count("number of nodes", 32);
      get_u64();
      max_tag = get_u64();
    } else {
      nblocks = read_count("number of node blocks", 8);
      n = read_count("number of nodes", 8);
      read_count("minimum node tag", 0);
      max_tag = read_count("maximum node tag", 0);
    }
    begin_nodes(section_at, n, max_tag);
    for (u64 b = 0; b < nblocks; ++b) {
      skip_ws_ascii();
      const char* bh = p_;
      int dim, parametric;
      u64 count;
      if (binary_) {
        need(20, "a $Nodes block header");
        dim = get_i32();
        get_i32();  // entity tag: nodes are not classified in Mesh
        parametric = get_i32();
        count = get_count("number of nodes in the block", 32);
      } else {
        dim = read_int32("node block entity dimension");
        read_int32("node block entity tag");
        parametric = read_int32("node block parametric flag");
        count = read_count("number of nodes in the block", 8);
      }
      if (dim < 0 || dim > 3)
        fail(bh, "node block entity dimension " + std::to_string(dim) + " is not 0, 1, 2 or 3");
      if (parametric != 0 && parametric != 1)
        fail(bh, "node block parametric flag " + std::to_string(parametric) + " is not 0 or 1");
      const u64 first = node_tags_.size();
      if (count > n - first)
        fail(bh, "the node blocks hold more nodes than the " + std::to_string(n) +
                     " the $Nodes header declares");
      const int extra = parametric ? dim : 0;  // Gmsh adds u (curves), u v (surfaces), ...
      if (binary_) {
        need_items(count, 8, "$Nodes");
        for (u64 j = 0; j < count; ++j) {
          const char* at = p_;
          add_node_tag(get_tag("node tag"), at);
        }
        need_items(count, 8 * u64(3 + extra), "$Nodes");
        for (u64 j = 0; j < count; ++j) {
          add_xyz_binary(node_tags_[first + j]);
          p_ += 8 * extra;
          tick();
        }
      } else {
        for (u64 j = 0; j < count; ++j) {
          skip_ws();
          const char* at = p_;
          add_node_tag(read_tag("node tag"), at);
        }
        for (u64 j = 0; j < count; ++j) {
          add_xyz_ascii(node_tags_[first + j]);
          for (int k = 0; k < extra; ++k) read_double("parametric node coordinate");
          tick();
        }
      }
    }
    if (node_tags_.size() != n)
      fail(header, "the $Nodes header declares " + std::to_string(n) + " nodes but its blocks hold " +
                   std::to_string(node_tags_.size()));
    expect_end("Nodes", " (more nodes or blocks than the $Nodes header declares?)");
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

  void read_elements2(const char* section_at) {
    const u64 n = read_count("number of elements", binary_ ? 16 : 4);
    begin_elements(section_at, n, 0);
    if (binary_) {
      line_end();
      while (mesh_.cell_types.size() < n) {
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
    } else {
      for (u64 c = 0; c < n; ++c) {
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
        for (int v = 0; v < k; ++v) {
          skip_ws();
          const char* nat = p_;
          mesh_.cell_nodes.push_back(node_of(read_int("node tag of an element"), tag, nat));
        }
        end_cell();
        tick();
      }
    }
    expect_end("Elements", " (more elements than the declared count?)");
  }

  void read_elements4(const char* section_at) {
    u64 nblocks, n, max_tag;
    skip_ws_ascii();
    const char* header = p_;
    if (binary_) {
      need(32, "the $Elements header");
      nblocks = get_count("number of element blocks", 20);
      n = get_count("number of elements", 16);
      get_u64();
      max_tag = get_u64();
    } else {
      nblocks = read_count("number of element blocks", 8);
      n = read_count("number of elements", 4);
      read_count("minimum element tag", 0);
      max_tag = read_count("maximum element tag", 0);
    }
    begin_elements(section_at, n, max_tag);
    for (u64 b = 0; b < nblocks; ++b) {
      skip_ws_ascii();
      const char* bh = p_;
      int dim, etag, type;
      u64 count;
      if (binary_) {
        need(20, "an $Elements block header");
        dim = get_i32();
        etag = get_i32();
        type = get_i32();
        count = get_count("number of elements in the block", 16);
      } else {
        dim = read_int32("element block entity dimension");
        etag = read_int32("element block entity tag");
        type = read_int32("element type");
        count = read_count("number of elements in the block", 4);
      }
      if (dim < 0 || dim > 3)
        fail(bh, "element block entity dimension " + std::to_string(dim) + " is not 0, 1, 2 or 3");
      CellType ct;
      if (!from_gmsh_type(type, ct)) fail(bh, unknown_type_message(type));
      const u64 first = mesh_.cell_types.size();
      if (count > n - first)
        fail(bh, "the element blocks hold more elements than the " + std::to_string(n) +
                     " the $Elements header declares");
      const int k = cell_node_count(ct);
      if (!binary_) check_count(bh, count, 2 * (1 + u64(k)), "number of elements in the block");
      // The entity's physical tag, when $Entities came first (else finish() fills it in).
      int physical = 0;
      const auto it = entity_physical_.find(entity_key(dim, etag));
      if (it != entity_physical_.end()) physical = it->second;
      blocks_.push_back({dim, etag, first, count});
      mesh_.cell_types.insert(mesh_.cell_types.end(), count, ct);
      mesh_.cell_entity.insert(mesh_.cell_entity.end(), count, etag);
      mesh_.cell_physical.insert(mesh_.cell_physical.end(), count, physical);
      if (binary_) need_items(count, 8 * (1 + u64(k)), "$Elements");
      reserve_cell_nodes(count * u64(k));
      if (binary_) {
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
      } else {
        for (u64 j = 0; j < count; ++j) {
          skip_ws();
          const char* at = p_;
          const i64 tag = read_tag("element tag");
          add_element_tag(tag, at);
          for (int v = 0; v < k; ++v) {
            skip_ws();
            const char* nat = p_;
            mesh_.cell_nodes.push_back(node_of(read_int("node tag of an element"), tag, nat));
          }
          end_cell();
          tick();
        }
      }
    }
    if (mesh_.cell_types.size() != n)
      fail(header, "the $Elements header declares " + std::to_string(n) + " elements but its blocks hold " +
                   std::to_string(mesh_.cell_types.size()));
    expect_end("Elements", " (more elements or blocks than the $Elements header declares?)");
  }

  // ----- element data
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
    const char* count_at = nullptr;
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
    const u64 n = u64(ints[2]);
    if (binary_) line_end();
    check_count(count_at, n, binary_ ? 12 : 4, "number of \"coarse_id\" entries");
    if (coarse_.empty() && have_elements_) coarse_.assign(mesh_.cell_types.size(), kUnsetCoarse);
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
    expect_end("ElementData", " (more entries than the declared count?)");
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

  const char* b_;
  const char* e_;
  const char* p_;
  const std::string& name_;
  ProgressCallback progress_;
  bool has_progress_ = false;
  std::size_t step_ = 1;
  const char* next_report_;

  bool v4_ = false, binary_ = false, swap_ = false;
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

// ---------------------------------------------------------------------------------------
// Output buffer: formatted in memory, flushed to the stream in large writes (or kept whole).

class Out {
 public:
  explicit Out(std::ostream* os) : os_(os), cap_(std::size_t(1) << 22), buf_(new char[cap_]) {}

  /// Room for n more bytes; write there, then call done() with the end pointer.
  char* room(std::size_t n) {
    if (size_ + n > cap_) make_room(n);
    return buf_.get() + size_;
  }
  void done(char* end) { size_ = std::size_t(end - buf_.get()); }

  void put(std::string_view s) {
    char* p = room(s.size());
    std::memcpy(p, s.data(), s.size());
    done(p + s.size());
  }
  template <class T>
  void raw(T v) {
    char* p = room(sizeof v);
    std::memcpy(p, &v, sizeof v);
    done(p + sizeof v);
  }
  void bytes(const void* data, std::size_t n) {
    if (os_ && n > cap_ / 2) {  // large blocks go straight to the stream
      flush();
      os_->write(static_cast<const char*>(data), std::streamsize(n));
      return;
    }
    char* p = room(n);
    std::memcpy(p, data, n);
    done(p + n);
  }

  void finish() {
    if (os_) flush();
  }
  std::string take() const { return std::string(buf_.get(), size_); }

 private:
  void flush() {
    if (size_ > 0) os_->write(buf_.get(), std::streamsize(size_));
    size_ = 0;
  }
  void make_room(std::size_t n) {
    if (os_) {
      flush();
      if (n <= cap_) return;
    }
    std::size_t cap = std::max(2 * cap_, size_ + n);
    std::unique_ptr<char[]> b(new char[cap]);
    std::memcpy(b.get(), buf_.get(), size_);
    buf_ = std::move(b);
    cap_ = cap;
  }

  std::ostream* os_;
  std::size_t cap_;
  std::unique_ptr<char[]> buf_;
  std::size_t size_ = 0;
};

inline char* put_int(char* p, i64 v) { return std::to_chars(p, p + 24, v).ptr; }
inline char* put_double(char* p, double v) { return std::to_chars(p, p + 32, v).ptr; }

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

  void write(Out& out) {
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

 private:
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

  void format(Out& out) {
    out.put("$MeshFormat\n");
    out.put(opt_.version == MshVersion::V41 ? "4.1 " : "2.2 ");
    out.put(binary() ? "1 8\n" : "0 8\n");
    if (binary()) {
      out.raw<i32>(1);
      out.put("\n");
    }
    out.put("$EndMeshFormat\n");
  }

  void physical_names(Out& out) {
    if (m_.physical_groups.empty()) return;
    out.put("$PhysicalNames\n");
    char* p = out.room(24);
    p = put_int(p, i64(m_.physical_groups.size()));
    *p++ = '\n';
    out.done(p);
    for (const PhysicalGroup& g : m_.physical_groups) {
      p = out.room(64 + g.name.size());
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
      for (int v = 0; v < m_.cell_size(c); ++v) {
        const Point3& x = m_.nodes[std::size_t(nd[v])];
        e.lo[0] = std::min(e.lo[0], x.x), e.hi[0] = std::max(e.hi[0], x.x);
        e.lo[1] = std::min(e.lo[1], x.y), e.hi[1] = std::max(e.hi[1], x.y);
        e.lo[2] = std::min(e.lo[2], x.z), e.hi[2] = std::max(e.hi[2], x.z);
      }
    }
    // The node block's entity: the first cell of the highest dimension, or, without cells,
    // a volume entity holding every node.
    node_entity_ = -1;
    int best_dim = -1;
    for (std::size_t c = 0; c < m; ++c) {
      const int d = cell_dimension(m_.cell_types[c]);
      if (d > best_dim) best_dim = d, node_entity_ = cell_entity_[c];
      if (d == 3) break;
    }
    if (node_entity_ < 0 && m_.node_count() > 0) {
      node_entity_ = int(ents_.size());
      ents_.push_back(new_entity(3, 1, 0));  // no cells: no other entity exists
      Entity& e = ents_.back();
      for (const Point3& x : m_.nodes) {
        e.lo[0] = std::min(e.lo[0], x.x), e.hi[0] = std::max(e.hi[0], x.x);
        e.lo[1] = std::min(e.lo[1], x.y), e.hi[1] = std::max(e.hi[1], x.y);
        e.lo[2] = std::min(e.lo[2], x.z), e.hi[2] = std::max(e.hi[2], x.z);
      }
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

  void entities(Out& out) {
    std::vector<int> order(ents_.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = int(i);
    std::sort(order.begin(), order.end(), [&](int a, int b) {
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
    for (int i : order) {
      const Entity& e = ents_[std::size_t(i)];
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
      } else {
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
    }
    if (binary()) out.put("\n");
    out.put("$EndEntities\n");
  }

  std::pair<i64, i64> tag_range(std::size_t n, const std::vector<i64>& tags) const {
    if (n == 0) return {0, 0};
    if (tags.empty()) return {1, i64(n)};
    const auto [lo, hi] = std::minmax_element(tags.begin(), tags.end());
    return {*lo, *hi};
  }

  void nodes4(Out& out) {
    const std::size_t n = m_.node_count();
    const auto [lo, hi] = tag_range(n, m_.node_tags);
    const u64 nblocks = n > 0 ? 1 : 0;
    out.put("$Nodes\n");
    if (binary()) {
      out.raw<u64>(nblocks);
      out.raw<u64>(n);
      out.raw<u64>(u64(lo));
      out.raw<u64>(u64(hi));
    } else {
      char* p = out.room(100);
      p = put_int(p, i64(nblocks));
      *p++ = ' ';
      p = put_int(p, i64(n));
      *p++ = ' ';
      p = put_int(p, lo);
      *p++ = ' ';
      p = put_int(p, hi);
      *p++ = '\n';
      out.done(p);
    }
    if (n > 0) {
      const Entity& e = ents_[std::size_t(node_entity_)];
      if (binary()) {
        out.raw<i32>(e.dim);
        out.raw<i32>(e.tag);
        out.raw<i32>(0);
        out.raw<u64>(n);
        for (std::size_t i = 0; i < n; ++i) out.raw<u64>(u64(m_.node_tag(i)));
        // Coordinates: the array is already three native doubles per node.
        const std::size_t chunk = std::size_t(1) << 10;
        for (std::size_t i = 0; i < n; i += chunk) {
          const std::size_t k = std::min(chunk, n - i);
          out.bytes(m_.nodes.data() + i, k * sizeof(Point3));
          tick(k);
        }
      } else {
        char* p = out.room(100);
        p = put_int(p, e.dim);
        *p++ = ' ';
        p = put_int(p, e.tag);
        std::memcpy(p, " 0 ", 3);
        p = put_int(p + 3, i64(n));
        *p++ = '\n';
        out.done(p);
        for (std::size_t i = 0; i < n; ++i) {
          p = out.room(24);
          p = put_int(p, m_.node_tag(i));
          *p++ = '\n';
          out.done(p);
        }
        for (std::size_t i = 0; i < n; ++i) {
          p = out.room(100);
          p = put_xyz(p, m_.nodes[i]);
          out.done(p);
          tick();
        }
      }
    }
    if (binary()) out.put("\n");
    out.put("$EndNodes\n");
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

  void elements4(Out& out) {
    const std::size_t m = m_.cell_count();
    const auto [lo, hi] = tag_range(m, m_.cell_tags);
    // Blocks: runs of cells with the same type and entity, so cell order is kept.
    u64 nblocks = 0;
    for (std::size_t c = 0; c < m; ++c)
      if (c == 0 || m_.cell_types[c] != m_.cell_types[c - 1] || cell_entity_[c] != cell_entity_[c - 1]) ++nblocks;
    out.put("$Elements\n");
    if (binary()) {
      out.raw<u64>(nblocks);
      out.raw<u64>(m);
      out.raw<u64>(u64(lo));
      out.raw<u64>(u64(hi));
    } else {
      char* p = out.room(100);
      p = put_int(p, i64(nblocks));
      *p++ = ' ';
      p = put_int(p, i64(m));
      *p++ = ' ';
      p = put_int(p, lo);
      *p++ = ' ';
      p = put_int(p, hi);
      *p++ = '\n';
      out.done(p);
    }
    std::size_t c = 0;
    while (c < m) {
      std::size_t end = c + 1;
      while (end < m && m_.cell_types[end] == m_.cell_types[c] && cell_entity_[end] == cell_entity_[c]) ++end;
      const Entity& e = ents_[std::size_t(cell_entity_[c])];
      const int type = gmsh_type(m_.cell_types[c]);
      const int k = cell_node_count(m_.cell_types[c]);
      if (binary()) {
        out.raw<i32>(e.dim);
        out.raw<i32>(e.tag);
        out.raw<i32>(type);
        out.raw<u64>(end - c);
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
          tick();
        }
      } else {
        char* p = out.room(100);
        p = put_int(p, e.dim);
        *p++ = ' ';
        p = put_int(p, e.tag);
        *p++ = ' ';
        p = put_int(p, type);
        *p++ = ' ';
        p = put_int(p, i64(end - c));
        *p++ = '\n';
        out.done(p);
        for (std::size_t j = c; j < end; ++j) {
          p = out.room(24 * 9 + 16);
          p = put_int(p, m_.cell_tag(j));
          const i64* nd = m_.cell(j);
          for (int v = 0; v < k; ++v) {
            *p++ = ' ';
            p = put_int(p, m_.node_tag(std::size_t(nd[v])));
          }
          *p++ = '\n';
          out.done(p);
          tick();
        }
      }
      c = end;
    }
    if (binary()) out.put("\n");
    out.put("$EndElements\n");
  }

  void nodes2(Out& out) {
    const std::size_t n = m_.node_count();
    out.put("$Nodes\n");
    char* p = out.room(24);
    p = put_int(p, i64(n));
    *p++ = '\n';
    out.done(p);
    for (std::size_t i = 0; i < n; ++i) {
      if (binary()) {
        p = out.room(28);
        const i32 t = i32(m_.node_tag(i));
        std::memcpy(p, &t, 4);
        std::memcpy(p + 4, &m_.nodes[i], 24);
        out.done(p + 28);
      } else {
        p = out.room(120);
        p = put_int(p, m_.node_tag(i));
        *p++ = ' ';
        p = put_xyz(p, m_.nodes[i]);
        out.done(p);
      }
      tick();
    }
    if (binary()) out.put("\n");
    out.put("$EndNodes\n");
  }

  void elements2(Out& out) {
    const std::size_t m = m_.cell_count();
    out.put("$Elements\n");
    char* p = out.room(24);
    p = put_int(p, i64(m));
    *p++ = '\n';
    out.done(p);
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
      for (std::size_t j = c; j < end; ++j) {
        const i64* nd = m_.cell(j);
        if (binary()) {
          p = out.room(4 * 11);
          i32 rec[11] = {i32(m_.cell_tag(j)), m_.cell_physical[j], m_.cell_entity[j]};
          for (int v = 0; v < k; ++v) rec[3 + v] = i32(m_.node_tag(std::size_t(nd[v])));
          std::memcpy(p, rec, 4 * std::size_t(3 + k));
          out.done(p + 4 * (3 + k));
        } else {
          p = out.room(24 * 12);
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
        tick();
      }
      c = end;
    }
    if (binary()) out.put("\n");
    out.put("$EndElements\n");
  }

  void element_data(Out& out) {
    if (m_.cell_coarse_id.empty()) return;
    const std::size_t m = m_.cell_count();
    out.put("$ElementData\n1\n\"coarse_id\"\n1\n0\n3\n0\n1\n");
    char* p = out.room(24);
    p = put_int(p, i64(m));
    *p++ = '\n';
    out.done(p);
    for (std::size_t c = 0; c < m; ++c) {
      if (binary()) {
        p = out.room(12);
        const i32 t = i32(m_.cell_tag(c));
        const double v = double(m_.cell_coarse_id[c]);
        std::memcpy(p, &t, 4);
        std::memcpy(p + 4, &v, 8);
        out.done(p + 12);
      } else {
        p = out.room(48);
        p = put_int(p, m_.cell_tag(c));
        *p++ = ' ';
        p = put_int(p, m_.cell_coarse_id[c]);
        *p++ = '\n';
        out.done(p);
      }
      tick();
    }
    if (binary()) out.put("\n");
    out.put("$EndElementData\n");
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
};

// The whole file in memory: mapped when it is a regular file (no copy; MAP_POPULATE maps it
// in one go instead of one page fault per page), else read in large blocks.
class FileBytes {
 public:
  explicit FileBytes(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw FileError(path + ": cannot open for reading: " + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
      void* p = ::mmap(nullptr, std::size_t(st.st_size), PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
      if (p != MAP_FAILED) {
        map_ = p;
        size_ = std::size_t(st.st_size);
        ::close(fd);
        return;
      }
    }
    // Pipes, empty or special files, or a failed mapping: read until the end.
    std::size_t cap = std::size_t(1) << 20;
    heap_.reset(new char[cap]);
    for (;;) {
      if (size_ == cap) {
        std::unique_ptr<char[]> bigger(new char[2 * cap]);
        std::memcpy(bigger.get(), heap_.get(), size_);
        heap_ = std::move(bigger);
        cap *= 2;
      }
      const ssize_t k = ::read(fd, heap_.get() + size_, cap - size_);
      if (k < 0 && errno == EINTR) continue;
      if (k < 0) {
        const int err = errno;
        ::close(fd);
        throw FileError(path + ": read failed: " + std::strerror(err));
      }
      if (k == 0) break;
      size_ += std::size_t(k);
    }
    ::close(fd);
  }
  ~FileBytes() {
    if (map_) ::munmap(map_, size_);
  }
  FileBytes(const FileBytes&) = delete;
  FileBytes& operator=(const FileBytes&) = delete;

  std::string_view view() const {
    return {map_ ? static_cast<const char*>(map_) : heap_.get(), size_};
  }

 private:
  void* map_ = nullptr;
  std::size_t size_ = 0;
  std::unique_ptr<char[]> heap_;
};

}  // namespace

Mesh read_msh_buffer(std::string_view data, const std::string& name_for_messages,
                     const MshReadOptions& options) {
  return Reader(data, name_for_messages, options).run();
}

Mesh read_msh(const std::string& path, const MshReadOptions& options) {
  const FileBytes bytes(path);
  return read_msh_buffer(bytes.view(), path, options);
}

std::string write_msh_buffer(const Mesh& mesh, const MshWriteOptions& options) {
  Writer w(mesh, options, "<buffer>");
  w.validate();
  Out out(nullptr);
  w.write(out);
  return out.take();
}

void write_msh(const Mesh& mesh, const std::string& path, const MshWriteOptions& options) {
  Writer w(mesh, options, path);
  w.validate();  // before the file exists: a mesh we cannot write leaves nothing behind
  AtomicOutputFile file(path);
  Out out(&file.stream());
  w.write(out);
  out.finish();
  file.commit();
}

}  // namespace dfn::io
