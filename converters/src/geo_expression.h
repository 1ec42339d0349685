#pragma once
// The .geo reader's lower half: tokens, and a parser base that reads Gmsh's expressions,
// lists and entity ids over them, with the variables they use. fracture_geo.cpp builds the
// statements and the fractures on it. Private to dfnkit::converters.

#include <algorithm>
#include <cstddef>
#include <initializer_list>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace dfn::io::detail::geo {

enum class Kind { Ident, Number, String, Punct, End };

struct Token {
  Kind kind = Kind::End;
  std::string text;
  double number = 0;
  int line = 0;
  std::size_t offset = 0;  // where it starts in the file's text
};

inline bool is_digit(char c) { return c >= '0' && c <= '9'; }

/// The tokens of a .geo text, ending with one of Kind::End; comments are dropped. Throws
/// ParseError on what is no token (an unterminated string or comment, a stray character).
std::vector<Token> tokenize(std::string_view text, const std::string& file);

/// The base of the .geo parser (fracture_geo.cpp): a cursor over the tokens, and what reads
/// values from them.
class ExpressionParser {
 protected:
  ExpressionParser(std::string_view text, std::vector<Token> tokens, std::string file)
      : text_(text), t_(std::move(tokens)), file_(std::move(file)) {}

  // ----- tokens
  const Token& peek(std::size_t k = 0) const { return t_[std::min(pos_ + k, t_.size() - 1)]; }
  const Token& take() {
    const Token& t = t_[pos_];
    if (pos_ + 1 < t_.size()) ++pos_;
    return t;
  }
  static bool is(const Token& t, std::string_view punct) { return t.kind == Kind::Punct && t.text == punct; }
  static bool is_word(const Token& t, std::string_view word) { return t.kind == Kind::Ident && t.text == word; }
  /// A token for messages.
  static std::string show(const Token& t);
  [[noreturn]] void fail(int line, const std::string& message) const;
  void expect(std::string_view punct);
  void expect_word(std::string_view word);
  /// The statement from the current token to its ';' as written (spaces collapsed), for
  /// messages.
  std::string describe_statement() const;
  void skip_statement();

  // ----- lists and ids
  /// `{a, b:c, ...}`, ranges expanded.
  std::vector<double> list();
  long entity_id(double v, int line, const std::string& what) const;
  long signed_id_of(double v, int line, const std::string& what) const;

  // ----- expressions: Gmsh's operators and precedence, and its one- and two-argument
  // functions; the new* names give the next free entity ids.
  double expression();

  std::string_view text_;
  std::vector<Token> t_;
  std::size_t pos_ = 0;
  std::string file_;
  std::string statement_;  // what is being read, for messages
  std::map<std::string, double> vars_;
  long max_point_ = 0, max_curve_ = 0, max_loop_ = 0, max_surface_ = 0, max_surface_loop_ = 0,
       max_volume_ = 0;

 private:
  struct Depth;  // bounds the nesting of expressions

  template <class Apply>
  double binary(double (ExpressionParser::*next)(), std::initializer_list<std::string_view> ops, Apply apply);

  double logical_or();
  double logical_and();
  double equality();
  double relation();
  double sum();
  double product();
  double unary();
  double primary();
  double call(const Token& name);

  std::size_t list_entries_ = 0;  // over the whole file, bounded (ranges make lists cheap to write)
  int depth_ = 0;
};

}  // namespace dfn::io::detail::geo
