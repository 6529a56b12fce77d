// JSON tokens from a TextWindow. The grammar is nlohmann's (RFC 8259, strict UTF-8, a leading BOM
// skipped); the words of a syntax error are nlohmann's too: at the first error, nlohmann parses a
// stand-in text that puts its parser where this one stands (the containers open and what they
// expect, then the rest of the window from the offending token on), so its message is the one a
// whole-text parse gives, and the position maps back by the stand-in prefix's length.
#include "formats/json_pull.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>

#include <fast_float/fast_float.h>

#include "formats/plain_decimal.hpp"

namespace posec::json {

namespace {

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }

// Characters parse_document takes for part of a word when it looks for a token's start.
bool in_word(char c) {
  return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '.' || c == '+' ||
         c == '-';
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// Text as nlohmann's lexer quotes what it read: control characters as <U+XXXX>.
std::string token_text(std::string_view read) {
  std::string out;
  for (const char c : read) {
    if (static_cast<unsigned char>(c) <= 0x1F) {
      char escaped[9];
      std::snprintf(escaped, sizeof escaped, "<U+%.4X>", static_cast<unsigned char>(c));
      out += escaped;
    } else {
      out += c;
    }
  }
  return out;
}

void append_utf8(std::string& out, std::uint32_t cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

// Records nlohmann's first error on the stand-in text, ignoring everything else.
struct FirstError {
  std::string what;
  std::size_t byte = 0;
  bool failed = false;
  bool null() { return true; }
  bool boolean(bool) { return true; }
  bool number_integer(Json::number_integer_t) { return true; }
  bool number_unsigned(Json::number_unsigned_t) { return true; }
  bool number_float(Json::number_float_t, const std::string&) { return true; }
  bool string(std::string&) { return true; }
  bool binary(Json::binary_t&) { return true; }
  bool start_object(std::size_t) { return true; }
  bool end_object() { return true; }
  bool start_array(std::size_t) { return true; }
  bool end_array() { return true; }
  bool key(std::string&) { return true; }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) {
    what = e.what();
    if (const auto* p = dynamic_cast<const Json::parse_error*>(&e)) byte = p->byte;
    failed = true;
    return false;
  }
};

}  // namespace

Token PullParser::next() {
  while (true) {
    const Lexeme lexeme = lex();
    switch (expect_) {
      case Expect::TopValue:
      case Expect::Value:
        return value(lexeme);
      case Expect::FirstValue:
        if (lexeme == Lexeme::EndArray) return close();
        return value(lexeme);
      case Expect::AfterValue:
        if (lexeme == Lexeme::Comma) {
          expect_ = levels_[depth_ - 1].object ? Expect::Key : Expect::Value;
          continue;
        }
        if (lexeme == (levels_[depth_ - 1].object ? Lexeme::EndObject : Lexeme::EndArray)) return close();
        syntax_error();
      case Expect::FirstKey:
        if (lexeme == Lexeme::EndObject) return close();
        [[fallthrough]];
      case Expect::Key:
        if (lexeme != Lexeme::String) syntax_error();
        note_key();
        expect_ = Expect::Colon;
        return Token::Key;
      case Expect::Colon:
        if (lexeme != Lexeme::Colon) syntax_error();
        expect_ = Expect::Value;
        continue;
      case Expect::TopEnd:
        if (lexeme != Lexeme::EndOfInput) syntax_error();
        expect_ = Expect::Finished;
        if (!duplicates_.empty()) {
          std::vector<Diagnostic> diagnostics;
          for (const std::string& at : duplicates_) diagnostics.push_back(at_pointer(source_, at, "duplicate key"));
          throw InputError(std::move(diagnostics));
        }
        return Token::End;
      case Expect::Finished:
        return Token::End;
    }
  }
}

Token PullParser::value(Lexeme lexeme) {
  switch (lexeme) {
    case Lexeme::BeginObject:
      open(true);
      expect_ = Expect::FirstKey;
      return Token::BeginObject;
    case Lexeme::BeginArray:
      open(false);
      expect_ = Expect::FirstValue;
      return Token::BeginArray;
    case Lexeme::String:
      after_value();
      return Token::String;
    case Lexeme::Number:
      if (!std::isfinite(number_)) number_out_of_range();
      after_value();
      return Token::Number;
    case Lexeme::True:
      after_value();
      return Token::True;
    case Lexeme::False:
      after_value();
      return Token::False;
    case Lexeme::Null:
      after_value();
      return Token::Null;
    default:
      syntax_error();
  }
}

void PullParser::open(bool object) {
  if (depth_ == levels_.size()) levels_.emplace_back();
  Level& level = levels_[depth_++];
  level.object = object;
  level.index = 0;
  level.key.clear();
  level.keys.clear();
}

Token PullParser::close() {
  const bool object = levels_[--depth_].object;
  after_value();
  return object ? Token::EndObject : Token::EndArray;
}

void PullParser::after_value() {
  if (depth_ == 0) {
    expect_ = Expect::TopEnd;
    return;
  }
  Level& level = levels_[depth_ - 1];
  if (!level.object) ++level.index;
  expect_ = Expect::AfterValue;
}

void PullParser::note_key() {
  // As parse_document's duplicate check: every object's keys, the first 100 repeats by pointer.
  Level& level = levels_[depth_ - 1];
  level.key.assign(text_);
  if (!level.keys.insert(level.key).second && duplicates_.size() < 100) duplicates_.push_back(pointer());
}

std::string PullParser::pointer() const {
  std::string at;
  for (std::size_t i = 0; i < depth_; ++i) {
    at = levels_[i].object ? child(at, levels_[i].key) : child(at, levels_[i].index);
  }
  return at;
}

Json PullParser::number_json() const {
  // nlohmann keeps an integer that fits as one (signed when it has a minus) and the rest as a double.
  if (number_integer_) {
    const char* first = number_text_.data();
    const char* last = first + number_text_.size();
    if (number_text_.front() == '-') {
      std::int64_t x = 0;
      if (const auto r = std::from_chars(first, last, x); r.ec == std::errc() && r.ptr == last) return Json(x);
    } else {
      std::uint64_t x = 0;
      if (const auto r = std::from_chars(first, last, x); r.ec == std::errc() && r.ptr == last) return Json(x);
    }
  }
  return Json(number_);
}

PullParser::Lexeme PullParser::lex() {
  if (!started_) {
    // nlohmann skips a UTF-8 BOM at the start and rejects a broken one.
    view_ = window_.view();
    while (view_.size() < 3 && refill(0)) {
    }
    if (!view_.empty() && static_cast<unsigned char>(view_[0]) == 0xEF) {
      if (view_.size() < 3 || static_cast<unsigned char>(view_[1]) != 0xBB ||
          static_cast<unsigned char>(view_[2]) != 0xBF) {
        token_ = 0;
        syntax_error();
      }
      pos_ = 3;
      bom_ = true;
    }
    started_ = true;
  }
  while (true) {
    while (pos_ < view_.size() && is_blank(view_[pos_])) ++pos_;
    if (pos_ < view_.size()) break;
    if (!refill(pos_)) {
      token_ = pos_;
      return Lexeme::EndOfInput;
    }
  }
  token_ = pos_;
  while (true) {
    bool need_more = false;
    Lexeme lexeme = Lexeme::Invalid;
    switch (view_[token_]) {
      case '{': lexeme = Lexeme::BeginObject; break;
      case '}': lexeme = Lexeme::EndObject; break;
      case '[': lexeme = Lexeme::BeginArray; break;
      case ']': lexeme = Lexeme::EndArray; break;
      case ':': lexeme = Lexeme::Colon; break;
      case ',': lexeme = Lexeme::Comma; break;
      case '\0': return Lexeme::EndOfInput;  // as nlohmann reads a NUL outside strings: the text ends
      case '"': lexeme = lex_string(token_, need_more); break;
      case 't': lexeme = lex_literal(token_, "true", Lexeme::True, need_more); break;
      case 'f': lexeme = lex_literal(token_, "false", Lexeme::False, need_more); break;
      case 'n': lexeme = lex_literal(token_, "null", Lexeme::Null, need_more); break;
      case '-': case '0': case '1': case '2': case '3': case '4':
      case '5': case '6': case '7': case '8': case '9':
        lexeme = lex_number(token_, need_more);
        break;
      default: break;
    }
    if (need_more) {
      // The token runs past what has been read: read on and lex it again from its start.
      (void)refill(token_);
      continue;
    }
    if (lexeme == Lexeme::String || lexeme == Lexeme::Number) reset_ = base_ + token_;
    if (lexeme <= Lexeme::Comma) pos_ = token_ + 1;
    return lexeme;
  }
}

PullParser::Lexeme PullParser::lex_literal(std::size_t start, std::string_view word, Lexeme lexeme,
                                           bool& need_more) {
  for (std::size_t k = 1; k < word.size(); ++k) {
    if (start + k >= view_.size()) {
      need_more = !window_.complete();
      return Lexeme::Invalid;
    }
    if (view_[start + k] != word[k]) return Lexeme::Invalid;
  }
  pos_ = start + word.size();
  return lexeme;
}

PullParser::Lexeme PullParser::lex_number(std::size_t start, bool& need_more) {
  const std::size_t n = view_.size();
  std::size_t i = start;
  // True when view_[i] can be looked at; false at the end of the text (or when more must be read).
  auto have = [&](std::size_t at) {
    if (at < n) return true;
    need_more = !window_.complete();
    return false;
  };
  bool integer = true;
  bool exponent = false;
  // The digits as one integer, for plain_decimal.hpp's exact path.
  std::uint64_t w = 0;
  std::size_t digits = 0, fraction = 0;
  const auto take = [&](std::size_t at) {
    w = w * 10 + static_cast<unsigned>(view_[at] - '0');
    ++digits;
  };
  const bool negative = view_[i] == '-';
  if (negative) ++i;
  if (!have(i)) return Lexeme::Invalid;
  if (view_[i] == '0') {
    take(i++);
  } else if (view_[i] >= '1' && view_[i] <= '9') {
    take(i++);
    while (have(i) && is_digit(view_[i])) take(i++);
    if (need_more) return Lexeme::Invalid;
  } else {
    return Lexeme::Invalid;
  }
  if (have(i) && view_[i] == '.') {
    integer = false;
    ++i;
    if (!have(i) || !is_digit(view_[i])) return Lexeme::Invalid;
    while (have(i) && is_digit(view_[i])) {
      take(i++);
      ++fraction;
    }
  }
  if (need_more) return Lexeme::Invalid;
  if (have(i) && (view_[i] == 'e' || view_[i] == 'E')) {
    integer = false;
    exponent = true;
    ++i;
    if (have(i) && (view_[i] == '+' || view_[i] == '-')) ++i;
    if (!have(i) || !is_digit(view_[i])) return Lexeme::Invalid;
    while (have(i) && is_digit(view_[i])) ++i;
  }
  if (need_more) return Lexeme::Invalid;
  number_text_ = view_.substr(start, i - start);
  number_integer_ = integer;
  if (integer && number_text_ == "-0") {
    number_ = 0.0;  // nlohmann reads "-0" as the integer 0
  } else if (!exponent && is_exact_decimal(w, digits)) {
    number_ = exact_decimal(w, fraction, negative);
  } else {
    // Correctly rounded, as strtod (nlohmann's floats and large integers) and the conversion of an
    // int64 or uint64 (nlohmann's other integers) are.
    (void)fast_float::from_chars(number_text_.data(), number_text_.data() + number_text_.size(), number_);
  }
  pos_ = i;
  return Lexeme::Number;
}

PullParser::Lexeme PullParser::lex_string(std::size_t start, bool& need_more) {
  const std::size_t n = view_.size();
  const auto* d = reinterpret_cast<const unsigned char*>(view_.data());
  auto have = [&](std::size_t at) {
    if (at < n) return true;
    need_more = !window_.complete();
    return false;
  };
  auto in = [&](std::size_t at, unsigned lo, unsigned hi) { return d[at] >= lo && d[at] <= hi; };
  auto codepoint = [&](std::size_t at) -> long {  // four hex digits at `at`, -1 if not
    long cp = 0;
    for (std::size_t k = 0; k < 4; ++k) {
      if (!have(at + k)) return -1;
      const int h = hex_value(static_cast<char>(d[at + k]));
      if (h < 0) return -1;
      cp = cp * 16 + h;
    }
    return cp;
  };
  bool escaped = false;
  std::size_t i = start + 1;
  while (true) {
    if (!have(i)) return Lexeme::Invalid;
    const unsigned char c = d[i];
    if (c == '"') break;
    if (c == '\\') {
      escaped = true;
      if (!have(i + 1)) return Lexeme::Invalid;
      switch (d[i + 1]) {
        case '"': case '\\': case '/': case 'b': case 'f': case 'n': case 'r': case 't':
          i += 2;
          continue;
        case 'u': {
          const long cp = codepoint(i + 2);
          if (cp < 0) return Lexeme::Invalid;
          i += 6;
          if (cp >= 0xD800 && cp <= 0xDBFF) {
            if (!have(i) || d[i] != '\\' || !have(i + 1) || d[i + 1] != 'u') return Lexeme::Invalid;
            const long low = codepoint(i + 2);
            if (low < 0xDC00 || low > 0xDFFF) return Lexeme::Invalid;
            i += 6;
          } else if (cp >= 0xDC00 && cp <= 0xDFFF) {
            return Lexeme::Invalid;
          }
          continue;
        }
        default:
          return Lexeme::Invalid;
      }
    }
    if (c < 0x20) return Lexeme::Invalid;
    if (c < 0x80) {
      ++i;
      continue;
    }
    // Well-formed UTF-8 only, as nlohmann checks it: no overlong forms, surrogates or beyond U+10FFFF.
    std::size_t tail = 0;
    unsigned lo = 0x80, hi = 0xBF;
    if (c >= 0xC2 && c <= 0xDF) {
      tail = 1;
    } else if (c == 0xE0) {
      tail = 2, lo = 0xA0;
    } else if ((c >= 0xE1 && c <= 0xEC) || c == 0xEE || c == 0xEF) {
      tail = 2;
    } else if (c == 0xED) {
      tail = 2, hi = 0x9F;
    } else if (c == 0xF0) {
      tail = 3, lo = 0x90;
    } else if (c >= 0xF1 && c <= 0xF3) {
      tail = 3;
    } else if (c == 0xF4) {
      tail = 3, hi = 0x8F;
    } else {
      return Lexeme::Invalid;
    }
    for (std::size_t k = 1; k <= tail; ++k) {
      if (!have(i + k) || !in(i + k, k == 1 ? lo : 0x80, k == 1 ? hi : 0xBF)) return Lexeme::Invalid;
    }
    i += tail + 1;
  }
  pos_ = i + 1;
  if (escaped) {
    unescape(start + 1, i);
    text_ = unescaped_;
  } else {
    text_ = view_.substr(start + 1, i - start - 1);
  }
  return Lexeme::String;
}

void PullParser::unescape(std::size_t begin, std::size_t end) {
  unescaped_.clear();
  for (std::size_t i = begin; i < end;) {
    const char c = view_[i];
    if (c != '\\') {
      unescaped_ += c;
      ++i;
      continue;
    }
    const char e = view_[i + 1];
    i += 2;
    switch (e) {
      case 'b': unescaped_ += '\b'; break;
      case 'f': unescaped_ += '\f'; break;
      case 'n': unescaped_ += '\n'; break;
      case 'r': unescaped_ += '\r'; break;
      case 't': unescaped_ += '\t'; break;
      case 'u': {
        auto hex4 = [&](std::size_t at) {
          std::uint32_t cp = 0;
          for (std::size_t k = 0; k < 4; ++k) cp = cp * 16 + static_cast<std::uint32_t>(hex_value(view_[at + k]));
          return cp;
        };
        std::uint32_t cp = hex4(i);
        i += 4;
        if (cp >= 0xD800 && cp <= 0xDBFF) {
          const std::uint32_t low = hex4(i + 2);
          i += 6;
          cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
        }
        append_utf8(unescaped_, cp);
        break;
      }
      default: unescaped_ += e; break;  // " \ /
    }
  }
}

bool PullParser::refill(std::size_t keep) {
  if (window_.complete()) return false;
  const std::size_t dropped = std::min<std::size_t>(keep, static_cast<std::size_t>(reset_ - base_));
  consume(dropped);
  pos_ -= std::min(pos_, dropped);
  token_ -= std::min(token_, dropped);
  const std::size_t before = view_.size();
  window_.read_more();
  view_ = window_.view();
  return view_.size() > before || !window_.complete();
}

void PullParser::consume(std::size_t bytes) {
  if (bytes == 0) return;
  const char* d = view_.data();
  // The last quote that a run of backslashes of even length (maybe none) precedes.
  for (std::size_t end = bytes; end > 0;) {
    const void* found = ::memrchr(d, '"', end);
    if (found == nullptr) break;
    const std::size_t q = static_cast<std::size_t>(static_cast<const char*>(found) - d);
    std::uint64_t run = 0;
    while (run < q && d[q - 1 - run] == '\\') ++run;
    if (run == q) run += trailing_backslashes_;
    if (run % 2 == 0) {
      has_quote_ = true;
      quote_ = base_ + q;
      quote_line_ = lines_ + static_cast<std::uint64_t>(std::count(d, d + q, '\n'));
      const void* nl = ::memrchr(d, '\n', q);
      quote_line_start_ = nl == nullptr ? line_start_ : base_ + (static_cast<const char*>(nl) - d) + 1;
      break;
    }
    end = q;
  }
  lines_ += static_cast<std::uint64_t>(std::count(d, d + bytes, '\n'));
  if (const void* nl = ::memrchr(d, '\n', bytes)) line_start_ = base_ + (static_cast<const char*>(nl) - d) + 1;
  std::uint64_t run = 0;
  while (run < bytes && d[bytes - 1 - run] == '\\') ++run;
  trailing_backslashes_ = run == bytes ? trailing_backslashes_ + run : run;
  run = 0;
  while (run < bytes && in_word(d[bytes - 1 - run])) ++run;
  trailing_word_ = run == bytes ? trailing_word_ + run : run;
  last_dropped_ = d[bytes - 1];
  window_.consume(bytes);
  base_ += bytes;
  view_ = window_.view();
}

std::uint64_t PullParser::error_start(std::uint64_t last) const {
  // parse_document's guess at where the token ends at `last` starts: the quote before a closing
  // quote, or the start of a run of word characters.
  const std::uint64_t end = base_ + view_.size();
  if (last >= end) return end;
  auto at = [&](std::uint64_t offset) { return view_[static_cast<std::size_t>(offset - base_)]; };
  if (at(last) == '"' && last > 0) {
    for (std::uint64_t i = last; i > base_;) {
      --i;
      if (at(i) != '"') continue;
      std::uint64_t run = 0;
      while (i - run > base_ && at(i - run - 1) == '\\') ++run;
      if (i - run == base_) run += trailing_backslashes_;
      if (run % 2 == 0) return i;
    }
    return has_quote_ ? quote_ : last;
  }
  if (!in_word(at(last))) return last;
  std::uint64_t i = last;
  while (i > base_ && in_word(at(i - 1))) --i;
  if (i == base_ && base_ > 0) i -= trailing_word_;
  return i;
}

Diagnostic PullParser::at_offset(std::uint64_t offset, std::string message) const {
  std::uint64_t line = lines_ + 1;
  std::uint64_t line_start = line_start_;
  if (offset >= base_) {
    const std::size_t in_view = static_cast<std::size_t>(std::min<std::uint64_t>(offset - base_, view_.size()));
    line += static_cast<std::uint64_t>(std::count(view_.data(), view_.data() + in_view, '\n'));
    if (const void* nl = ::memrchr(view_.data(), '\n', in_view)) {
      line_start = base_ + (static_cast<const char*>(nl) - view_.data()) + 1;
    }
    offset = base_ + in_view;
  } else if (has_quote_ && offset == quote_) {
    line = quote_line_ + 1;
    line_start = quote_line_start_;
  }  // else: within the run of word characters the dropped text ends with, which holds no line break
  return at_position(source_, static_cast<std::size_t>(line), static_cast<std::size_t>(offset - line_start + 1),
                     std::move(message));
}

void PullParser::syntax_error() {
  // The stand-in: each enclosing container as a value opened in its parent, the innermost one as
  // far as what it expects now, then the text from the offending token on.
  std::string prefix;
  std::size_t prefix_reset = 0;  // where the stand-in's last string or number before the token starts
  auto add = [&](std::string_view part, std::size_t reset) {
    if (reset != std::string_view::npos) prefix_reset = prefix.size() + reset;
    prefix += part;
  };
  constexpr std::size_t none = std::string_view::npos;
  for (std::size_t i = 0; i + 1 < depth_; ++i) levels_[i].object ? add("{\"\":", 1) : add("[", none);
  const bool object = depth_ > 0 && levels_[depth_ - 1].object;
  switch (expect_) {
    case Expect::TopValue:
      // Whether a BOM may start here matters to nlohmann: keep the token at the start or not.
      if (base_ + token_ > 0) add(bom_ ? "\xEF\xBB\xBF" : " ", none);
      break;
    case Expect::TopEnd: add("0 ", 0); break;
    case Expect::FirstValue: add("[", none); break;
    case Expect::Value: object ? add("{\"\":", 1) : add("[0,", 1); break;
    case Expect::AfterValue: object ? add("{\"\":0 ", 4) : add("[0 ", 1); break;
    case Expect::FirstKey: add("{", none); break;
    case Expect::Key: add("{\"\":0,", 4); break;
    case Expect::Colon: add("{\"\"", 1); break;
    case Expect::Finished: break;
  }
  const std::string stand_in = prefix + std::string(view_.substr(token_));
  FirstError error;
  Json::sax_parse(stand_in, &error);
  const std::uint64_t token = base_ + token_;
  if (!error.failed || (error.byte > 0 && error.byte - 1 < prefix.size())) {
    // Not reached while this parser and nlohmann agree on the grammar (the tests compare them).
    throw InputError(at_offset(token, "syntax error"));
  }
  std::string message = plain_message(error.what);
  if (error.byte == 0) throw InputError(at_offset(0, message));
  const std::uint64_t last = token + (error.byte - 1 - prefix.size());
  const char first = token_ < view_.size() ? view_[token_] : '"';
  if (first != '"' && first != '-' && !is_digit(first)) {
    // A bad literal or character: nlohmann quotes what it read since the last string or number
    // began, which in the real text lies before the token.
    const std::string quoted = token_text(stand_in.substr(prefix_reset, std::min(error.byte, stand_in.size()) - prefix_reset));
    const std::uint64_t end = std::min<std::uint64_t>(last + 1, base_ + view_.size());
    const std::string real = token_text(view_.substr(static_cast<std::size_t>(reset_ - base_),
                                                     static_cast<std::size_t>(end - reset_)));
    const std::string from = "; last read: '" + quoted + "'";
    if (const auto at = message.find(from); at != std::string::npos) {
      message.replace(at, from.size(), "; last read: '" + real + "'");
    }
  }
  throw InputError(at_offset(error_start(last), message));
}

void PullParser::number_out_of_range() {
  // As parse_document: at the first place where the number's text stands alone as a number (its
  // own, unless what follows it there is not a blank or , ] }), else for the whole file.
  const std::string token(number_text_);
  const std::string message = "number " + token + " is out of range of a double";
  const char before = token_ > 0 ? view_[token_ - 1] : last_dropped_;
  const bool starts =
      base_ + token_ == 0 || std::string_view(" \t\r\n,:[").find(before) != std::string_view::npos;
  while (pos_ >= view_.size() && refill(token_)) {
  }
  const bool ends = pos_ >= view_.size() || std::string_view(" \t\r\n,]}").find(view_[pos_]) != std::string_view::npos;
  if (starts && ends) throw InputError(at_offset(base_ + token_, message));
  while (refill(token_)) {
  }
  // The number's own place failed; look after it, as parse_document looks through the text.
  if (const std::size_t at = find_number(view_, token, token_ + 1); at != std::string_view::npos) {
    throw InputError(at_offset(base_ + at, message));
  }
  throw InputError(in_file(source_, "number overflow parsing '" + token + "'"));
}

}  // namespace posec::json
