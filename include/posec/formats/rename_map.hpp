// Rename maps: a two-column CSV of joint names, `old,new`, for the renames of posec/model/joint_edits.hpp.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace posec {

// Reads a rename map: one `old,new` pair a line, in the file's order. An optional first line
// `old,new` is a header; fields may be quoted as in RFC 4180 ("a,b" holds a comma, "" a quote, and
// spaces around an unquoted field are not part of it); blank lines and lines whose first character
// other than a space is `#` are skipped; a UTF-8 byte order mark and CRLF line ends are allowed.
// Throws InputError at FILE:LINE:COL for a line without exactly two fields, an empty name, a broken
// quoted field, or an old name given twice. `source` names the file in messages.
//
//   edits.renames = read_rename_map(text, "bones.csv");  // "mixamorig:Hips,Hips" …
[[nodiscard]] std::vector<std::pair<std::string, std::string>> read_rename_map(std::string_view text,
                                                                              const std::string& source);

}  // namespace posec
