#include "vtu_xml.h"

#include <charconv>
#include <cstdint>
#include <system_error>

#include "vtu_common.h"

namespace dfn::io::detail {

namespace {

bool all_space(std::string_view s) { return std::all_of(s.begin(), s.end(), is_xml_space); }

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
        pos = end_tag(pos, open);
        if (open.empty()) root_done = true;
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

  // Closes the innermost open element; returns where scanning resumes.
  std::size_t end_tag(std::size_t pos, std::vector<int>& open) {
    const std::size_t n = s_.size();
    std::size_t p = pos + 2;
    const std::string_view name = read_name(p);
    while (p < n && is_xml_space(s_[p])) ++p;
    if (p >= n) src_.fail_at(pos, "file ends inside the closing tag </" + std::string(name) + "> (truncated?)");
    if (s_[p] != '>') src_.fail_at(p, "expected '>' to end the closing tag </" + std::string(name) + ">");
    if (open.empty()) src_.fail_at(pos, "closing tag </" + std::string(name) + "> without an opening tag");
    const Element& top = elements_[std::size_t(open.back())];
    if (top.tag != name)
      src_.fail_at(pos, "closing tag </" + std::string(name) + "> does not match <" + std::string(top.tag) +
                            "> opened on line " + std::to_string(src_.line_of(top.begin)));
    open.pop_back();
    return p + 1;
  }

  std::size_t skip_past(std::size_t pos, std::string_view end, const char* what) {
    const std::size_t e = s_.find(end, pos + 2);
    if (e == std::string_view::npos) src_.fail_at(pos, std::string("unterminated ") + what + " (truncated file?)");
    return e + end.size();
  }

  static bool is_name_char(char c) {
    return !is_xml_space(c) && c != '/' && c != '>' && c != '=' && c != '<' && c != '"' && c != '\'';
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
      while (p < n && is_xml_space(s_[p])) ++p;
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
      while (p < n && is_xml_space(s_[p])) ++p;
      if (p >= n) src_.fail_at(begin, "file ends inside the tag <" + std::string(el.tag) + "> (truncated?)");
      if (s_[p] != '=')
        src_.fail_at(p, "attribute " + std::string(key) + " of <" + std::string(el.tag) + "> has no '=' and value");
      ++p;
      while (p < n && is_xml_space(s_[p])) ++p;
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
    while (p < s_.size() && is_xml_space(s_[p])) ++p;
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
      while (b < e && is_xml_space(s_[b])) ++b;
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

}  // namespace

std::vector<Element> scan_xml(const Source& src, Appended& appended) { return XmlScanner(src).scan(appended); }

}  // namespace dfn::io::detail
