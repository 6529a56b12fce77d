// Reads rename maps (`old,new` a line) for joint edits, reporting problems at FILE:LINE:COL.
#include <algorithm>
#include <map>

#include "formats/shown_text.hpp"
#include "posec/base/error.hpp"
#include "posec/formats/rename_map.hpp"

namespace posec {

namespace {

struct Field {
  std::string text;
  std::size_t column = 1;  // 1-based, where the field's text (or its opening quote) starts
};

bool is_space(char c) { return c == ' ' || c == '\t'; }

// The fields of one line, RFC 4180 style (quotes do not span lines).
std::vector<Field> split(std::string_view line, std::size_t number, const std::string& source) {
  std::vector<Field> fields;
  std::size_t i = 0;
  while (true) {
    while (i < line.size() && is_space(line[i])) ++i;
    Field field;
    field.column = i + 1;
    if (i < line.size() && line[i] == '"') {
      std::size_t j = i + 1;
      while (true) {
        if (j >= line.size()) throw InputError(at_position(source, number, i + 1, "unterminated quoted field"));
        if (line[j] == '"') {
          if (j + 1 < line.size() && line[j + 1] == '"') {
            field.text += '"';
            j += 2;
            continue;
          }
          ++j;
          break;
        }
        field.text += line[j++];
      }
      while (j < line.size() && is_space(line[j])) ++j;
      if (j < line.size() && line[j] != ',') {
        throw InputError(at_position(source, number, j + 1, "unexpected character after a quoted field"));
      }
      i = j;
    } else {
      const std::size_t comma = std::min(line.find(',', i), line.size());
      std::size_t end = comma;
      while (end > i && is_space(line[end - 1])) --end;
      field.text = std::string(line.substr(i, end - i));
      i = comma;
    }
    fields.push_back(std::move(field));
    if (i >= line.size()) break;
    ++i;  // the comma
  }
  return fields;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> read_rename_map(std::string_view text,
                                                                const std::string& source) {
  // A UTF-8 byte order mark, as spreadsheets write, is not part of the first name.
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  std::vector<std::pair<std::string, std::string>> renames;
  std::map<std::string, std::size_t, std::less<>> line_of_old;
  bool first_pair = true;
  std::size_t number = 0;
  while (!text.empty()) {
    const std::size_t end = std::min(text.find('\n'), text.size());
    std::string_view line = text.substr(0, end);
    text.remove_prefix(std::min(end + 1, text.size()));
    ++number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    std::size_t lead = 0;
    while (lead < line.size() && is_space(line[lead])) ++lead;
    if (lead == line.size() || line[lead] == '#') continue;

    const std::vector<Field> fields = split(line, number, source);
    if (fields.size() != 2) {
      const std::size_t column = fields.size() > 2 ? fields[2].column : line.size() + 1;
      throw InputError(at_position(source, number, column,
                                   "expected two fields, old name and new name; got " +
                                       std::to_string(fields.size())));
    }
    const bool header = first_pair && fields[0].text == "old" && fields[1].text == "new";
    first_pair = false;
    if (header) continue;
    for (const Field& field : fields) {
      if (field.text.empty()) {
        throw InputError(at_position(source, number, field.column,
                                     &field == &fields[0] ? "the old name is empty" : "the new name is empty"));
      }
    }
    const auto [it, fresh] = line_of_old.emplace(fields[0].text, number);
    if (!fresh) {
      throw InputError(at_position(source, number, fields[0].column,
                                   "joint \"" + shown(fields[0].text) + "\" is renamed already on line " +
                                       std::to_string(it->second)));
    }
    renames.emplace_back(fields[0].text, fields[1].text);
  }
  return renames;
}

}  // namespace posec
