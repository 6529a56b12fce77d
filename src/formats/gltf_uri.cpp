// glTF buffer URIs (gltf_uri.hpp): data URIs and their base64 payload, relative file names.
#include "formats/gltf_uri.hpp"

#include <tiny_gltf.h>

#include <algorithm>
#include <array>
#include <cctype>

#include "formats/shown_text.hpp"

namespace posec::gltf_input {

namespace {

// A URI reference's path, %-decoded as RFC 3986 says ("%41" is "A"; a '%' not followed by two hex
// digits stays itself).
std::string uri_decode(std::string_view uri) {
  auto hex = [](char c) {
    return (c >= '0' && c <= '9') ? c - '0' : (c >= 'a' && c <= 'f') ? c - 'a' + 10 : (c >= 'A' && c <= 'F') ? c - 'A' + 10 : -1;
  };
  std::string out;
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() && hex(uri[i + 1]) >= 0 && hex(uri[i + 2]) >= 0) {
      out += static_cast<char>(hex(uri[i + 1]) * 16 + hex(uri[i + 2]));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

// The data URI headers a buffer or image may have (those tinygltf 2.7 decoded).
const std::array<std::string_view, 7> kDataHeaders = {
    "data:application/octet-stream;base64,", "data:image/jpeg;base64,", "data:image/png;base64,",
    "data:image/bmp;base64,",  "data:image/gif;base64,", "data:text/plain;base64,",
    "data:application/gltf-buffer;base64,"};

bool in_base64_alphabet(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '+' || c == '/';
}

// The leading run of alphabet bytes: where the decoder stops.
std::size_t base64_run(std::string_view payload) {
  std::size_t k = 0;
  while (k < payload.size() && in_base64_alphabet(payload[k])) ++k;
  return k;
}

}  // namespace

std::optional<std::string_view> data_payload(std::string_view uri) {
  for (std::string_view header : kDataHeaders) {
    if (uri.starts_with(header)) return uri.substr(header.size());
  }
  return std::nullopt;
}

std::size_t base64_length(std::string_view payload) {
  const std::size_t k = base64_run(payload);
  return k / 4 * 3 + (k % 4 > 1 ? k % 4 - 1 : 0);
}

// tinygltf decodes the payload, as it decodes every data URI it reads.
std::vector<unsigned char> base64_decode(std::string_view payload) {
  std::vector<unsigned char> out;
  std::string mime;
  std::string uri = "data:application/octet-stream;base64,";
  uri += payload;
  (void)tinygltf::DecodeDataURI(&out, mime, uri, 0, false);
  return out;
}

std::optional<std::string> external_name(const std::string& uri, std::string& why) {
  if (uri.empty()) {
    why = "an empty uri names no file";
    return std::nullopt;
  }
  std::size_t colon = 0;
  while (colon < uri.size() && (std::isalnum(static_cast<unsigned char>(uri[colon])) != 0 || uri[colon] == '+' ||
                                uri[colon] == '-' || uri[colon] == '.')) {
    ++colon;
  }
  if (colon > 0 && colon < uri.size() && uri[colon] == ':' && std::isalpha(static_cast<unsigned char>(uri[0])) != 0) {
    why = "\"" + shown(uri) + "\" is not a relative file name (it has the scheme \"" + shown(uri.substr(0, colon)) +
          ":\"); posec reads buffers only from files in the glTF file's folder, or from base64 data: URIs";
    return std::nullopt;
  }
  const std::string name = uri_decode(uri);
  if (name.find('\0') != std::string::npos) {
    why = "\"" + shown(uri) + "\" holds a NUL byte";
    return std::nullopt;
  }
  if (name.front() == '/') {
    why = "\"" + shown(uri) + "\" is an absolute path; posec reads buffers only from the glTF file's folder";
    return std::nullopt;
  }
  int depth = 0;
  for (std::size_t start = 0; start <= name.size();) {
    std::size_t end = name.find('/', start);
    if (end == std::string::npos) end = name.size();
    const std::string_view part = std::string_view(name).substr(start, end - start);
    if (part == "..") {
      if (--depth < 0) {
        why = "\"" + shown(uri) + "\" climbs out of the glTF file's folder; posec reads buffers only from inside it";
        return std::nullopt;
      }
    } else if (!part.empty() && part != ".") {
      ++depth;
    }
    start = end + 1;
  }
  return name;
}

std::string join(const std::string& base, const std::string& name) {
  if (base.empty()) return name;
  return base.back() == '/' ? base + name : base + "/" + name;
}

}  // namespace posec::gltf_input
