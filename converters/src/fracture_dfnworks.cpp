// dfnWorks' polygon files (see fracture_dfnworks.h): a header `nPolygons: N`, then one
// polygon a line, `k {x, y, z} ... `.

#include "dfnkit/io/fracture_dfnworks.h"

#include <charconv>
#include <string>
#include <string_view>
#include <vector>

#include "dfnkit/io/parse_error.h"
#include "fracture_common.h"

namespace dfn::io {

namespace {

using namespace detail;

constexpr std::string_view kHeader = "nPolygons:";

// The line without its `//` comment, trimmed.
std::string_view content(std::string_view line) {
  const std::size_t comment = line.find("//");
  return trim(line.substr(0, comment));
}

// A cursor over one line's content; every read skips the spaces before it.
class Cursor {
 public:
  Cursor(std::string_view s, const std::string& file, int line) : s_(s), file_(file), line_(line) {}
  bool at_end() {
    skip();
    return s_.empty();
  }
  // The next token up to a space, a brace or a comma.
  std::string_view token() {
    skip();
    std::size_t n = 0;
    while (n < s_.size() && s_[n] != ' ' && s_[n] != '\t' && s_[n] != '{' && s_[n] != '}' && s_[n] != ',') ++n;
    const std::string_view t = s_.substr(0, n);
    s_.remove_prefix(n);
    return t;
  }
  void expect(char c, const std::string& what) {
    skip();
    if (s_.empty() || s_[0] != c)
      fail(what + ": expected '" + std::string(1, c) + "', found " + (s_.empty() ? "the end of the line" : quote_text(s_.substr(0, 12))));
    s_.remove_prefix(1);
  }
  [[noreturn]] void fail(const std::string& why) const { throw ParseError(file_, line_, why); }

 private:
  void skip() {
    while (!s_.empty() && (s_[0] == ' ' || s_[0] == '\t')) s_.remove_prefix(1);
  }
  std::string_view s_;
  const std::string& file_;
  int line_;
};

// A whole token as a non-negative integer, else nullopt-like -1.
long long count_of(std::string_view t) {
  long long v = -1;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (r.ec != std::errc() || r.ptr != t.data() + t.size() || v < 0) return -1;
  return v;
}

// "nPolygons: N", the first line with content.
long long header_count(std::string_view text, const std::string& file, int line) {
  Cursor c(text, file, line);
  const std::string_view word = c.token();
  std::string_view rest;
  if (word.substr(0, kHeader.size()) != kHeader)
    c.fail("expected the dfnWorks header \"nPolygons: N\", found " + quote_text(text));
  rest = word.substr(kHeader.size());
  const std::string_view number = rest.empty() ? c.token() : rest;
  const long long n = count_of(number);
  if (n < 0 || !c.at_end())
    c.fail("nPolygons: expected a number of polygons (a non-negative integer), found " + quote_text(text));
  if (n > kMaxIndex) c.fail("nPolygons: " + std::to_string(n) + " is more polygons than dfnkit takes");
  return n;
}

// "k {x, y, z} ..." as fracture `index`.
FractureSpec polygon_line(std::string_view text, int index, const std::string& file, int line,
                          const FractureReadOptions& options) {
  const std::string what = "fracture " + std::to_string(index);
  Cursor c(text, file, line);
  const std::string_view k_text = c.token();
  const long long k = count_of(k_text);
  if (k < 0) c.fail(what + ": the vertex count is not a non-negative integer (" + quote_text(k_text) + ")");
  if (k < 3) c.fail(what + ": " + std::to_string(k) + " vertices; a polygon has at least 3");
  FractureSpec f;
  f.index = index;
  f.limit = options.limit_for(FractureFormat::Dfnworks);
  f.material_id = default_material_id(index);
  f.file = file;
  f.line = line;
  for (long long v = 0; v < k; ++v) {
    const std::string vertex = what + ", vertex " + std::to_string(v + 1);
    if (c.at_end())
      c.fail(what + ": the line announces " + std::to_string(k) + " vertices but has " + std::to_string(v));
    c.expect('{', vertex);
    double xyz[3];
    for (int a = 0; a < 3; ++a) {
      if (a > 0) c.expect(',', vertex);
      const std::string_view t = c.token();
      if (!parse_double(t, xyz[a]))
        c.fail(vertex + ": coordinate " + std::string(1, char('x' + a)) + " is not a number (" + quote_text(t) + ")");
    }
    c.expect('}', vertex);
    f.corners.push_back({xyz[0], xyz[1], xyz[2]});
  }
  if (!c.at_end())
    c.fail(what + ": more than the " + std::to_string(k) + " vertices the line announces (" + quote_text(c.token()) + "...)");
  return f;
}

}  // namespace

FractureList parse_fractures_dfnworks(std::string_view text, const std::string& file,
                                      const FractureReadOptions& options) {
  FractureList out;
  IndexRegistry registry(options);
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  long long announced = -1;
  int header_line = 0, line = 0;
  for (std::size_t pos = 0; pos < text.size();) {  // one line a step: bounded by the text
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view row = content(text.substr(pos, end - pos));
    pos = end + 1;
    ++line;
    if (row.empty()) continue;
    if (announced < 0) {
      announced = header_count(row, file, line);
      header_line = line;
      continue;
    }
    const int index = int(out.fractures.size()) + 1;
    if (index > announced)
      throw ParseError(file, line, "fracture " + std::to_string(index) + ": more polygons than the header's nPolygons: " +
                                       std::to_string(announced) + " (line " + std::to_string(header_line) + ")");
    FractureSpec f = polygon_line(row, index, file, line, options);
    registry.add(f);
    validate_fracture(f, {}, 0, options);
    out.fractures.push_back(std::move(f));
  }
  if (announced < 0) throw ParseError(file, line, "no \"nPolygons: N\" header: not a dfnWorks polygon file");
  if (std::size_t(announced) != out.fractures.size())
    throw ParseError(file, header_line, "nPolygons: " + std::to_string(announced) + " announces more polygons than the " +
                                            std::to_string(out.fractures.size()) + " lines that follow");
  return out;
}

}  // namespace dfn::io
