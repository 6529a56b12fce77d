// JSON read a token at a time from a TextWindow, so that a reader can act on a long document as it
// arrives instead of holding its text and a DOM. It accepts what parse_document accepts and rejects
// the rest in parse_document's words and places: syntax errors at LINE:COL (nlohmann's message),
// duplicate keys at their JSON pointer once the document has ended.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_set>
#include <vector>

#include "formats/json_document.hpp"
#include "formats/text_window.hpp"

namespace posec::json {

enum class Token : std::uint8_t {
  BeginObject, EndObject, BeginArray, EndArray, Key, String, Number, True, False, Null, End
};

class PullParser {
 public:
  PullParser(TextWindow& window, std::string source)
      : window_(window), source_(std::move(source)), view_(window.view()) {}

  // The next token; End once the document and the blanks after it have been read. Throws InputError
  // at the first syntax error, and at End for the duplicate keys, if any.
  Token next();

  // The last Key or String, unescaped; valid until next().
  [[nodiscard]] std::string_view text() const { return text_; }
  // The last Number as nlohmann's get<double>() gives it (an integer converted, so "-0" is +0).
  [[nodiscard]] double number() const { return number_; }
  // The last Number held as nlohmann holds it (integer, unsigned or float), for messages that print it.
  [[nodiscard]] Json number_json() const;
  // Containers open around the next token: 1 inside the top-level object.
  [[nodiscard]] std::size_t depth() const { return depth_; }
  // A key repeated in its object: the document will be rejected when it ends.
  [[nodiscard]] bool has_duplicates() const { return !duplicates_.empty(); }
  // Bytes of the text read up to the end of the last token.
  [[nodiscard]] std::uint64_t offset() const { return base_ + pos_; }

 private:
  // What the grammar allows next, as nlohmann's parser tracks it.
  enum class Expect : std::uint8_t {
    TopValue, TopEnd, FirstValue, Value, AfterValue, FirstKey, Key, Colon, Finished
  };
  enum class Lexeme : std::uint8_t {
    BeginObject, EndObject, BeginArray, EndArray, Colon, Comma, String, Number, True, False, Null,
    EndOfInput, Invalid
  };
  struct Level {
    bool object = false;
    std::size_t index = 0;  // values completed in an array, for pointers
    std::string key;        // the key being read in an object, for pointers
    std::unordered_set<std::string> keys;
  };

  Lexeme lex();
  Lexeme lex_string(std::size_t start, bool& need_more);
  Lexeme lex_number(std::size_t start, bool& need_more);
  void unescape(std::size_t begin, std::size_t end);
  Lexeme lex_literal(std::size_t start, std::string_view word, Lexeme lexeme, bool& need_more);
  // Drops what has been parsed before view_[keep] (and is not needed for messages) and reads more;
  // false at the end of the text.
  bool refill(std::size_t keep);
  void consume(std::size_t bytes);
  Token value(Lexeme lexeme);
  void open(bool object);
  Token close();
  void after_value();
  void note_key();
  [[nodiscard]] std::string pointer() const;
  [[noreturn]] void syntax_error();
  [[noreturn]] void number_out_of_range();
  // parse_document's position of an error whose last byte read is at `last` (absolute).
  [[nodiscard]] std::uint64_t error_start(std::uint64_t last) const;
  [[nodiscard]] Diagnostic at_offset(std::uint64_t offset, std::string message) const;

  TextWindow& window_;
  std::string source_;
  std::string_view view_;     // window_.view() as last read
  std::uint64_t base_ = 0;    // offset of view_[0] in the text
  std::size_t pos_ = 0;       // in view_: end of the last token
  std::size_t token_ = 0;     // in view_: start of the current token
  // Where the last string or number began (0 before any): nlohmann's "last read" quotes the text
  // from there, so the window keeps it.
  std::uint64_t reset_ = 0;
  Expect expect_ = Expect::TopValue;
  std::vector<Level> levels_;  // [0, depth_) are open; the rest are kept for their allocations
  std::size_t depth_ = 0;
  std::vector<std::string> duplicates_;
  bool started_ = false;  // the start has been looked at for a BOM
  bool bom_ = false;      // and held one

  std::string_view text_;
  std::string unescaped_;
  double number_ = 0.0;
  std::string_view number_text_;
  bool number_integer_ = false;

  // What error positions need of the text already dropped from the window: its lines, its last
  // quote not escaped by backslashes (with that quote's line), and the runs of backslashes and of
  // word characters it ends with.
  std::uint64_t lines_ = 0;                  // '\n' in the dropped text
  std::uint64_t line_start_ = 0;             // offset after its last '\n'
  bool has_quote_ = false;
  std::uint64_t quote_ = 0, quote_line_ = 0, quote_line_start_ = 0;
  std::uint64_t trailing_backslashes_ = 0;
  std::uint64_t trailing_word_ = 0;
  char last_dropped_ = 0;
};

}  // namespace posec::json
