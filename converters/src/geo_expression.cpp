#include "geo_expression.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <numbers>

#include "dfnkit/io/parse_error.h"
#include "fracture_common.h"

namespace dfn::io::detail::geo {

namespace {

constexpr int kMaxDepth = 200;
constexpr std::size_t kMaxListSize = 1000000;  // list entries in a whole file

bool is_ident_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool is_ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

class Lexer {
 public:
  Lexer(std::string_view text, const std::string& file) : text_(text), file_(file) {}

  std::vector<Token> run() {
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") i_ = 3;
    std::vector<Token> out;
    while (skip_blanks()) out.push_back(token());
    Token end;
    end.line = line_;
    end.offset = text_.size();
    out.push_back(end);
    return out;
  }

 private:
  // Skips whitespace and comments; false at the end of the text.
  bool skip_blanks() {
    const std::size_t n = text_.size();
    while (i_ < n) {
      const char c = text_[i_];
      if (c == '\n') {
        ++line_, ++i_;
      } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
        ++i_;
      } else if (c == '/' && i_ + 1 < n && text_[i_ + 1] == '/') {
        while (i_ < n && text_[i_] != '\n') ++i_;
      } else if (c == '/' && i_ + 1 < n && text_[i_ + 1] == '*') {
        const std::size_t close = text_.find("*/", i_ + 2);
        if (close == std::string_view::npos) throw ParseError(file_, line_, "unterminated /* comment");
        line_ += int(std::count(text_.begin() + std::ptrdiff_t(i_), text_.begin() + std::ptrdiff_t(close), '\n'));
        i_ = close + 2;
      } else {
        return true;
      }
    }
    return false;
  }

  Token token() {
    const std::size_t n = text_.size();
    const char c = text_[i_];
    Token t;
    t.line = line_;
    t.offset = i_;
    if (is_ident_start(c)) {
      const std::size_t start = i_;
      while (i_ < n && is_ident_char(text_[i_])) ++i_;
      t.kind = Kind::Ident;
      t.text = std::string(text_.substr(start, i_ - start));
    } else if (is_digit(c) || (c == '.' && i_ + 1 < n && is_digit(text_[i_ + 1]))) {
      number(t);
    } else if (c == '"') {
      string(t);
    } else {
      punct(t);
    }
    return t;
  }

  void number(Token& t) {
    const std::size_t n = text_.size();
    const std::size_t start = i_;
    while (i_ < n && is_digit(text_[i_])) ++i_;
    if (i_ < n && text_[i_] == '.') {
      ++i_;
      while (i_ < n && is_digit(text_[i_])) ++i_;
    }
    if (i_ < n && (text_[i_] == 'e' || text_[i_] == 'E')) {
      std::size_t k = i_ + 1;
      if (k < n && (text_[k] == '+' || text_[k] == '-')) ++k;
      if (k < n && is_digit(text_[k])) {
        i_ = k;
        while (i_ < n && is_digit(text_[i_])) ++i_;
      }
    }
    t.kind = Kind::Number;
    t.text = std::string(text_.substr(start, i_ - start));
    if (!parse_double(t.text, t.number)) throw ParseError(file_, line_, "bad number " + quote_text(t.text));
  }

  void string(Token& t) {
    const std::size_t n = text_.size();
    ++i_;
    std::string s;
    while (i_ < n && text_[i_] != '"') {
      if (text_[i_] == '\n') throw ParseError(file_, line_, "unterminated string");
      if (text_[i_] == '\\' && i_ + 1 < n) ++i_;
      s += text_[i_++];
    }
    if (i_ >= n) throw ParseError(file_, line_, "unterminated string");
    ++i_;
    t.kind = Kind::String;
    t.text = std::move(s);
  }

  void punct(Token& t) {
    static const char* const two_char[] = {"==", "!=", "<=", ">=", "&&", "||",
                                           "+=", "-=", "*=", "/=", "++", "--"};
    const char c = text_[i_];
    t.kind = Kind::Punct;
    for (const char* op : two_char)
      if (text_.substr(i_, 2) == op) t.text = op;
    if (t.text.empty()) {
      if (!std::strchr("(){}[],;=+-*/^%<>!?:.#&|~", c) || c == '\0')
        throw ParseError(file_, line_, "unexpected character " + quote_text(std::string_view(&c, 1)));
      t.text = std::string(1, c);
    }
    i_ += t.text.size();
  }

  std::string_view text_;
  const std::string& file_;
  std::size_t i_ = 0;
  int line_ = 1;
};

}  // namespace

std::vector<Token> tokenize(std::string_view text, const std::string& file) { return Lexer(text, file).run(); }

std::string ExpressionParser::show(const Token& t) {
  switch (t.kind) {
    case Kind::End:
      return "the end of the file";
    case Kind::String:
      return quote_text("\"" + t.text + "\"");
    default:
      return quote_text(t.text);
  }
}
void ExpressionParser::fail(int line, const std::string& message) const {
  throw ParseError(file_, line, message);
}
void ExpressionParser::expect(std::string_view punct) {
  if (!is(peek(), punct))
    fail(peek().line,
         "expected " + quote_text(punct) + " in " + statement_ + ", got " + show(peek()));
  take();
}
void ExpressionParser::expect_word(std::string_view word) {
  if (!is_word(peek(), word))
    fail(peek().line,
         "expected " + quote_text(word) + " in " + statement_ + ", got " + show(peek()));
  take();
}
std::string ExpressionParser::describe_statement() const {
  std::size_t end = pos_;
  while (t_[end].kind != Kind::End && !is(t_[end], ";")) ++end;
  const std::size_t from = t_[pos_].offset;
  const std::string_view raw = text_.substr(from, t_[end].offset - from);
  std::string s;
  for (char c : raw) {
    const bool space = c == ' ' || c == '\t' || c == '\n' || c == '\r';
    if (space && (s.empty() || s.back() == ' ')) continue;
    s += space ? ' ' : c;
  }
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return quote_text(s, 60);
}
void ExpressionParser::skip_statement() {
  int depth = 0;
  while (peek().kind != Kind::End) {
    const Token& t = take();
    if (is(t, "{") || is(t, "(") || is(t, "[")) ++depth;
    if (is(t, "}") || is(t, ")") || is(t, "]")) --depth;
    if (is(t, ";") && depth <= 0) return;
  }
  fail(peek().line, "missing ';' at the end of " + statement_);
}

std::vector<double> ExpressionParser::list() {
  expect("{");
  std::vector<double> out;
  if (is(peek(), "}")) {
    take();
    return out;
  }
  for (;;) {
    const int at = peek().line;
    const double a = expression();
    if (is(peek(), ":")) {  // a range a:b or a:b:step
      take();
      const double b = expression();
      double step = 1;
      if (is(peek(), ":")) {
        take();
        step = expression();
      }
      if (!std::isfinite(a) || !std::isfinite(b) || !std::isfinite(step) || step == 0)
        fail(at, "bad range " + fmt(a) + ":" + fmt(b) + ":" + fmt(step) + " in " + statement_);
      const double count = std::floor((b - a) / step + 1e-9) + 1;
      if (count > double(kMaxListSize - list_entries_))
        fail(at, "range too long in " + statement_);
      list_entries_ += count > 0 ? std::size_t(count) : 0;
      for (double k = 0; k < count; ++k) out.push_back(a + k * step);
    } else {
      if (++list_entries_ > kMaxListSize)
        fail(at, "too many list entries in the file (more than " + std::to_string(kMaxListSize) +
                     ") in " + statement_);
      out.push_back(a);
    }
    if (is(peek(), "}")) {
      take();
      return out;
    }
    expect(",");
  }
}

long ExpressionParser::entity_id(double v, int line, const std::string& what) const {
  if (!(v >= 1 && v <= 2147483647.0 && v == std::floor(v)))
    fail(line, what + " tag must be a positive integer (got " + fmt(v) + ")");
  return long(v);
}
long ExpressionParser::signed_id_of(double v, int line, const std::string& what) const {
  if (!(std::fabs(v) >= 1 && std::fabs(v) <= 2147483647.0 && v == std::floor(v)))
    fail(line, what + " must be a non-zero integer (got " + fmt(v) + ")");
  return long(v);
}

struct ExpressionParser::Depth {
  ExpressionParser& p;
  explicit Depth(ExpressionParser& parser) : p(parser) {
    if (++p.depth_ > kMaxDepth)
      p.fail(p.peek().line, "expression nested too deeply in " + p.statement_);
  }
  ~Depth() { --p.depth_; }
};

double ExpressionParser::expression() {
  Depth guard(*this);
  const double c = logical_or();
  if (!is(peek(), "?")) return c;
  take();
  const double a = expression();
  expect(":");
  const double b = expression();
  return c != 0 ? a : b;
}
// One level of left-associative binary operators: operands from `next`, joined by `apply`
// for each operator of `ops` between them.
template <class Apply>
double ExpressionParser::binary(double (ExpressionParser::*next)(), std::initializer_list<std::string_view> ops,
                                Apply apply) {
  double v = (this->*next)();
  for (;;) {
    const auto op = std::find_if(ops.begin(), ops.end(), [&](std::string_view o) { return is(peek(), o); });
    if (op == ops.end()) return v;
    take();
    const double w = (this->*next)();
    v = apply(*op, v, w);
  }
}

double ExpressionParser::logical_or() {
  return binary(&ExpressionParser::logical_and, {"||"},
                [](std::string_view, double v, double w) { return v != 0 || w != 0 ? 1.0 : 0.0; });
}
double ExpressionParser::logical_and() {
  return binary(&ExpressionParser::equality, {"&&"},
                [](std::string_view, double v, double w) { return v != 0 && w != 0 ? 1.0 : 0.0; });
}
double ExpressionParser::equality() {
  return binary(&ExpressionParser::relation, {"==", "!="},
                [](std::string_view op, double v, double w) { return (v == w) == (op == "==") ? 1.0 : 0.0; });
}
double ExpressionParser::relation() {
  return binary(&ExpressionParser::sum, {"<", ">", "<=", ">="}, [](std::string_view op, double v, double w) {
    return (op == "<" ? v < w : op == ">" ? v > w : op == "<=" ? v <= w : v >= w) ? 1.0 : 0.0;
  });
}
double ExpressionParser::sum() {
  return binary(&ExpressionParser::product, {"+", "-"},
                [](std::string_view op, double v, double w) { return op == "+" ? v + w : v - w; });
}
double ExpressionParser::product() {
  return binary(&ExpressionParser::unary, {"*", "/", "%"}, [](std::string_view op, double v, double w) {
    return op == "*" ? v * w : op == "/" ? v / w : std::fmod(v, w);
  });
}
double ExpressionParser::unary() {
  Depth guard(*this);
  if (is(peek(), "-")) return take(), -unary();
  if (is(peek(), "+")) return take(), unary();
  if (is(peek(), "!")) return take(), (unary() == 0 ? 1.0 : 0.0);
  const double base = primary();
  if (!is(peek(), "^")) return base;
  take();
  return std::pow(base,
                  unary());  // right-associative, binds tighter than unary minus on its left
}
double ExpressionParser::primary() {
  const Token& t = peek();
  if (t.kind == Kind::Number) return take().number;
  if (is(t, "(")) {
    take();
    const double v = expression();
    expect(")");
    return v;
  }
  if (t.kind != Kind::Ident)
    fail(t.line, "expected a number or a name in " + statement_ + ", got " + show(t));
  const Token& name = take();
  if (is(peek(), "(") || is(peek(), "[")) return call(name);
  if (name.text == "Pi") return std::numbers::pi;
  if (name.text == "newp") return double(max_point_ + 1);
  if (name.text == "newl" || name.text == "newc") return double(max_curve_ + 1);
  if (name.text == "news") return double(max_surface_ + 1);
  if (name.text == "newll" || name.text == "newcl") return double(max_loop_ + 1);
  if (name.text == "newsl") return double(max_surface_loop_ + 1);
  if (name.text == "newv") return double(max_volume_ + 1);
  if (name.text == "newreg")
    return double(std::max({max_point_, max_curve_, max_surface_, max_loop_, max_surface_loop_,
                            max_volume_}) +
                  1);
  const auto it = vars_.find(name.text);
  if (it == vars_.end())
    fail(name.line, "undefined variable " + quote_text(name.text) + " in " + statement_);
  return it->second;
}
double ExpressionParser::call(const Token& name) {
  using F1 = double (*)(double);
  using F2 = double (*)(double, double);
  static const std::map<std::string, F1> one = {
      {"Sqrt", [](double x) { return std::sqrt(x); }},
      {"Sin", [](double x) { return std::sin(x); }},
      {"Cos", [](double x) { return std::cos(x); }},
      {"Tan", [](double x) { return std::tan(x); }},
      {"Asin", [](double x) { return std::asin(x); }},
      {"Acos", [](double x) { return std::acos(x); }},
      {"Atan", [](double x) { return std::atan(x); }},
      {"Sinh", [](double x) { return std::sinh(x); }},
      {"Cosh", [](double x) { return std::cosh(x); }},
      {"Tanh", [](double x) { return std::tanh(x); }},
      {"Exp", [](double x) { return std::exp(x); }},
      {"Log", [](double x) { return std::log(x); }},
      {"Log10", [](double x) { return std::log10(x); }},
      {"Fabs", [](double x) { return std::fabs(x); }},
      {"Abs", [](double x) { return std::fabs(x); }},
      {"Floor", [](double x) { return std::floor(x); }},
      {"Ceil", [](double x) { return std::ceil(x); }},
      {"Round", [](double x) { return std::round(x); }},
  };
  static const std::map<std::string, F2> two = {
      {"Atan2", [](double y, double x) { return std::atan2(y, x); }},
      {"Fmod", [](double a, double b) { return std::fmod(a, b); }},
      {"Modulo", [](double a, double b) { return std::fmod(a, b); }},
      {"Hypot", [](double a, double b) { return std::hypot(a, b); }},
      {"Min", [](double a, double b) { return std::min(a, b); }},
      {"Max", [](double a, double b) { return std::max(a, b); }},
  };
  const auto f1 = one.find(name.text);
  const auto f2 = two.find(name.text);
  if (f1 == one.end() && f2 == two.end())
    fail(name.line, "unknown function " + quote_text(name.text) + " in " + statement_);
  const std::string close = is(take(), "(") ? ")" : "]";
  std::vector<double> args;
  if (!is(peek(), close)) {
    args.push_back(expression());
    while (is(peek(), ",")) take(), args.push_back(expression());
  }
  expect(close);
  const std::size_t arity = f1 != one.end() ? 1 : 2;
  if (args.size() != arity)
    fail(name.line, quote_text(name.text) + " takes " + std::to_string(arity) +
                        " argument(s), got " + std::to_string(args.size()));
  return arity == 1 ? f1->second(args[0]) : f2->second(args[0], args[1]);
}

}  // namespace dfn::io::detail::geo
