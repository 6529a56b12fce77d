// The URIs of a glTF's buffers: base64 data URIs (their payload and its bytes, decoded as tinygltf
// 2.7 decoded them, so that the same files read the same), and relative file names, %-decoded and
// kept inside the glTF file's folder.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace posec::gltf_input {

// The base64 payload of a data URI with one of the seven headers glTF readers decode
// ("data:application/octet-stream;base64,", "data:image/png;base64,", …); nothing for another URI.
[[nodiscard]] std::optional<std::string_view> data_payload(std::string_view uri);

// The bytes base64_decode makes of `payload`: it stops at the first '=' or byte outside the alphabet.
[[nodiscard]] std::size_t base64_length(std::string_view payload);
[[nodiscard]] std::vector<unsigned char> base64_decode(std::string_view payload);

// A relative URI's file name, %-decoded (RFC 3986), or nothing with `why` said: a scheme, a NUL
// byte, an absolute path, or one that climbs out of its folder lexically is refused.
[[nodiscard]] std::optional<std::string> external_name(const std::string& uri, std::string& why);

// base/name (base empty: name).
[[nodiscard]] std::string join(const std::string& base, const std::string& name);

}  // namespace posec::gltf_input
