#include "rapid_check.hpp"

#include <algorithm>
#include <cctype>
#include <map>
#include <stdexcept>
#include <tuple>

namespace gtamp::test {
namespace {

enum class Kind { kIdent, kNumber, kString, kPunct, kEnd };

struct Token {
  Kind kind;
  std::string text;
  int line;
};

std::string upper(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

struct Failure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

[[noreturn]] void fail(int line, const std::string& what) {
  throw Failure("line " + std::to_string(line) + ": " + what);
}

std::vector<Token> tokenize(const std::string& s) {
  std::vector<Token> out;
  int line = 1;
  std::size_t i = 0;
  const auto at = [&](std::size_t k) { return k < s.size() ? s[k] : '\0'; };
  while (i < s.size()) {
    const char c = s[i];
    const auto uc = static_cast<unsigned char>(c);
    if (c == '\n')
      ++line, ++i;
    else if (std::isspace(uc))
      ++i;
    else if (c == '!')
      while (i < s.size() && s[i] != '\n') ++i;
    else if (std::isalpha(uc)) {
      std::size_t j = i;
      while (j < s.size() && (std::isalnum(static_cast<unsigned char>(s[j])) || s[j] == '_')) ++j;
      out.push_back({Kind::kIdent, s.substr(i, j - i), line});
      if (j - i > 32) fail(line, "identifier longer than 32 characters: " + out.back().text);
      i = j;
    } else if (std::isdigit(uc) || (c == '.' && std::isdigit(static_cast<unsigned char>(at(i + 1))))) {
      std::size_t j = i;
      while (std::isdigit(static_cast<unsigned char>(at(j))) || at(j) == '.') ++j;
      if (at(j) == 'E' || at(j) == 'e') {
        ++j;
        if (at(j) == '+' || at(j) == '-') ++j;
        if (!std::isdigit(static_cast<unsigned char>(at(j)))) fail(line, "bad number exponent");
        while (std::isdigit(static_cast<unsigned char>(at(j)))) ++j;
      }
      if (std::isalpha(static_cast<unsigned char>(at(j))) || at(j) == '_')
        fail(line, "bad number " + s.substr(i, j + 1 - i));
      out.push_back({Kind::kNumber, s.substr(i, j - i), line});
      i = j;
    } else if (c == '"') {
      std::size_t j = i + 1;
      std::string text;
      for (;; ++j) {
        if (j >= s.size() || s[j] == '\n') fail(line, "unterminated string");
        if ((s[j] == '"' || s[j] == '\\') && at(j + 1) == s[j])
          text += s[j++];
        else if (s[j] == '"')
          break;
        else
          text += s[j];
      }
      if (text.size() > 80) fail(line, "string longer than 80 characters");
      out.push_back({Kind::kString, text, line});
      i = j + 1;
    } else if (c == ':' && at(i + 1) == '=') {
      out.push_back({Kind::kPunct, ":=", line});
      i += 2;
    } else if (std::string(",;[](){}\\-+*/<>=:").find(c) != std::string::npos) {
      out.push_back({Kind::kPunct, std::string(1, c), line});
      ++i;
    } else {
      fail(line, std::string("unexpected character '") + c + "'");
    }
  }
  out.push_back({Kind::kEnd, "", line});
  return out;
}

struct Decl {
  std::string type;
  std::vector<Token> value;
};

class Checker {
 public:
  Checker(std::vector<Token> t, std::vector<double> lo, std::vector<double> hi)
      : t_(std::move(t)), lo_(std::move(lo)), hi_(std::move(hi)) {}

  void run() {
    expect_word("MODULE");
    ident("module name");
    while (!is_word("ENDMODULE")) {
      if (peek().kind == Kind::kEnd) fail(peek().line, "missing ENDMODULE");
      if (is_word("CONST") || is_word("VAR") || is_word("PERS"))
        declaration();
      else if (is_word("PROC"))
        proc();
      else
        fail(peek().line, "expected a declaration or PROC, found '" + peek().text + "'");
    }
    next();
    if (peek().kind != Kind::kEnd) fail(peek().line, "text after ENDMODULE");
    for (const auto& [line, name, type] : uses_) check_use(line, name, type);
  }

 private:
  std::vector<Token> t_;
  std::vector<double> lo_, hi_;
  std::size_t p_ = 0;
  std::map<std::string, Decl> decls_;
  std::vector<std::tuple<int, std::string, std::string>> uses_;

  const Token& peek() const { return t_[p_]; }
  const Token& next() { return t_[std::min(p_++, t_.size() - 1)]; }
  bool is_word(const std::string& w) const { return peek().kind == Kind::kIdent && upper(peek().text) == w; }
  bool is_punct(const std::string& s) const { return peek().kind == Kind::kPunct && peek().text == s; }
  void expect_word(const std::string& w) {
    if (!is_word(w)) fail(peek().line, "expected " + w + ", found '" + peek().text + "'");
    next();
  }
  void expect_punct(const std::string& s) {
    if (!is_punct(s)) fail(peek().line, "expected '" + s + "', found '" + peek().text + "'");
    next();
  }
  std::string ident(const std::string& what) {
    if (peek().kind != Kind::kIdent) fail(peek().line, "expected " + what + ", found '" + peek().text + "'");
    return next().text;
  }
  bool is_keyword() const {
    for (const char* w : {"MODULE", "ENDMODULE", "PROC", "ENDPROC", "CONST", "VAR", "PERS"})
      if (is_word(w)) return true;
    return false;
  }

  /// Tokens up to the next ';' at bracket depth 0 (consumed), brackets balanced.
  std::vector<Token> until_semicolon(int line) {
    std::vector<Token> out;
    std::string stack;
    for (;;) {
      if (peek().kind == Kind::kEnd || is_keyword()) fail(line, "statement does not end with ';'");
      const Token& tok = next();
      if (tok.kind == Kind::kPunct) {
        const std::string& x = tok.text;
        if (x == ";" && stack.empty()) return out;
        if (x == ";") fail(tok.line, "unbalanced brackets before ';'");
        if (x == "[" || x == "(" || x == "{") stack += x;
        if (x == "]" || x == ")" || x == "}") {
          const char open = x == "]" ? '[' : x == ")" ? '(' : '{';
          if (stack.empty() || stack.back() != open) fail(tok.line, "unbalanced '" + x + "'");
          stack.pop_back();
        }
      }
      out.push_back(tok);
    }
  }

  void declaration() {
    const int line = next().line;
    const std::string type = ident("a data type");
    const std::string name = ident("a data name");
    if (is_punct("{")) {
      next();
      if (peek().kind != Kind::kNumber) fail(line, "array size must be a number");
      next();
      expect_punct("}");
    }
    Decl d{type, {}};
    if (is_punct(":=")) {
      next();
      d.value = until_semicolon(line);
      if (d.value.empty()) fail(line, "empty value");
    } else {
      expect_punct(";");
    }
    if (decls_.count(upper(name))) fail(line, "'" + name + "' declared twice");
    if (upper(type) == "JOINTTARGET") check_jointtarget(line, d.value);
    decls_[upper(name)] = d;
  }

  void proc() {
    next();
    ident("a procedure name");
    expect_punct("(");
    while (!is_punct(")")) {
      if (peek().kind == Kind::kEnd || is_keyword()) fail(peek().line, "unclosed parameter list");
      next();
    }
    next();
    while (!is_word("ENDPROC")) {
      if (peek().kind == Kind::kEnd || is_keyword()) fail(peek().line, "PROC without ENDPROC");
      statement();
    }
    next();
  }

  /// Splits arguments at top-level commas.
  static std::vector<std::vector<Token>> arguments(const std::vector<Token>& s) {
    std::vector<std::vector<Token>> args(1);
    int depth = 0;
    for (std::size_t i = 1; i < s.size(); ++i) {
      const auto& x = s[i].text;
      if (s[i].kind == Kind::kPunct && (x == "[" || x == "(" || x == "{")) ++depth;
      if (s[i].kind == Kind::kPunct && (x == "]" || x == ")" || x == "}")) --depth;
      if (depth == 0 && s[i].kind == Kind::kPunct && x == ",")
        args.emplace_back();
      else
        args.back().push_back(s[i]);
    }
    return args;
  }

  void statement() {
    const int line = peek().line;
    if (peek().kind != Kind::kIdent)
      fail(line, "a statement must start with an instruction, found '" + peek().text + "'");
    const auto s = until_semicolon(line);
    for (std::size_t i = 2; i < s.size(); ++i)
      if (s[i].kind != Kind::kPunct && s[i - 1].kind != Kind::kPunct)
        fail(s[i].line, "missing ';' or ',' before '" + s[i].text + "'");
    const std::string op = upper(s[0].text);
    const auto args = arguments(s);
    if (op == "MOVEABSJ") {
      if (args.size() != 4 || args[0].empty() || args[0][0].kind != Kind::kIdent)
        fail(line, "MoveAbsJ needs target, speed, zone, tool");
      uses_.emplace_back(line, args[0][0].text, "JOINTTARGET");
    } else if (op == "WAITSYNCTASK") {
      if (args.size() != 2 || args[0].size() != 1 || args[1].size() != 1)
        fail(line, "WaitSyncTask needs a syncident and a task list");
      uses_.emplace_back(line, args[0][0].text, "SYNCIDENT");
      uses_.emplace_back(line, args[1][0].text, "TASKS");
    } else if (op == "WAITTIME") {
      if (s.size() != 2 || s[1].kind != Kind::kNumber) fail(line, "WaitTime needs one number");
    }
  }

  void check_use(int line, const std::string& name, const std::string& type) const {
    const auto it = decls_.find(upper(name));
    if (it == decls_.end()) fail(line, "'" + name + "' is not declared");
    if (upper(it->second.type) != type) fail(line, "'" + name + "' is a " + it->second.type + ", not a " + type);
  }

  /// [[a1,..,a6],[e1,..,e6]]
  void check_jointtarget(int line, const std::vector<Token>& v) const {
    std::vector<std::vector<double>> groups;
    std::size_t i = 0;
    const auto punct = [&](const char* x) {
      if (i >= v.size() || v[i].kind != Kind::kPunct || v[i].text != x)
        fail(line, std::string("jointtarget: expected '") + x + "'");
      ++i;
    };
    punct("[");
    for (int g = 0; g < 2; ++g) {
      if (g) punct(",");
      punct("[");
      groups.emplace_back();
      for (;;) {
        double sign = 1.0;
        if (i < v.size() && v[i].kind == Kind::kPunct && v[i].text == "-") sign = -1.0, ++i;
        if (i >= v.size() || v[i].kind != Kind::kNumber) fail(line, "jointtarget: expected a number");
        groups.back().push_back(sign * std::stod(v[i++].text));
        if (i < v.size() && v[i].kind == Kind::kPunct && v[i].text == ",")
          ++i;
        else
          break;
      }
      punct("]");
    }
    punct("]");
    if (i != v.size()) fail(line, "jointtarget: text after the value");
    if (groups[0].size() != 6 || groups[1].size() != 6) fail(line, "jointtarget needs 6 robax and 6 extax values");
    for (std::size_t k = 0; k < lo_.size() && k < 6; ++k)
      if (groups[0][k] < lo_[k] - 1e-3 || groups[0][k] > hi_[k] + 1e-3)
        fail(line, "jointtarget: axis " + std::to_string(k + 1) + " = " + std::to_string(groups[0][k]) +
                       " deg is outside its limits");
  }
};

}  // namespace

std::vector<std::string> check_rapid(const std::string& module, const std::vector<double>& lower_deg,
                                     const std::vector<double>& upper_deg) {
  try {
    Checker(tokenize(module), lower_deg, upper_deg).run();
  } catch (const Failure& f) {
    return {f.what()};
  }
  return {};
}

}  // namespace gtamp::test
