// The glTF reader's checks of JSON values, each fault recorded at its JSON pointer (json::Problems)
// and reading on, so that one run names every fault: typed members, indices into the document's
// arrays, arrays of numbers.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "formats/json_document.hpp"
#include "formats/shown_text.hpp"

namespace posec::gltf_input {

using json::child;
using json::Json;

// A value as a message quotes it: a number or string itself (shortened), else its type.
inline std::string describe(const Json& value) {
  if (value.is_number()) return shown(value.dump(), 40);
  if (value.is_string()) return "\"" + shown(value.get_ref<const std::string&>(), 40) + "\"";
  return json::type_name(value);
}

// A value as a whole number of at least 0, or nothing. JSON has one kind of number: 4.0 is the whole
// number 4 (as glTF's validator reads it), up to 2^53, where doubles stop holding every one.
inline std::optional<std::uint64_t> as_whole(const Json& v) {
  if (v.is_number_unsigned() || (v.is_number_integer() && v.get<std::int64_t>() >= 0)) return v.get<std::uint64_t>();
  if (v.is_number_float() && v.get<double>() >= 0 && v.get<double>() <= 0x1p53 && v.get<double>() == std::floor(v.get<double>())) {
    return static_cast<std::uint64_t>(v.get<double>());
  }
  return std::nullopt;
}

// Typed checks of members at a JSON pointer; each returns nothing (and records why) when the value is
// missing where required, mistyped or out of range.
class Checker {
 public:
  explicit Checker(json::Problems& p) : p_(p) {}

  static const Json* member(const Json& object, std::string_view key) {
    const auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
  }

  // A top-level array (absent: nullptr).
  const Json* array(const Json& object, const std::string& pointer, std::string_view key, bool required) {
    const Json* v = member(object, key);
    if (v == nullptr) {
      if (required) p_.add(pointer, "missing required key \"" + std::string(key) + "\"");
      return nullptr;
    }
    if (!v->is_array()) {
      p_.add(child(pointer, key), "expected an array, got " + describe(*v));
      return nullptr;
    }
    return v;
  }

  bool object(const Json& value, const std::string& pointer) { return p_.expect_object(value, pointer); }

  std::optional<std::uint64_t> whole_value(const Json& v, const std::string& pointer, std::uint64_t min) {
    const auto whole = as_whole(v);
    if (!whole) {
      p_.add(pointer, "expected a whole number of at least " + std::to_string(min) + ", got " + describe(v));
      return std::nullopt;
    }
    const std::uint64_t x = *whole;
    if (x < min) {
      p_.add(pointer, "must be at least " + std::to_string(min) + ", got " + std::to_string(x));
      return std::nullopt;
    }
    return x;
  }

  std::optional<std::uint64_t> whole(const Json& object, const std::string& pointer, std::string_view key,
                                     bool required, std::uint64_t min = 0) {
    const Json* v = member(object, key);
    if (v == nullptr) {
      if (required) p_.add(pointer, "missing required key \"" + std::string(key) + "\"");
      return std::nullopt;
    }
    return whole_value(*v, child(pointer, key), min);
  }

  std::optional<std::size_t> index_value(const Json& v, const std::string& pointer, std::size_t count,
                                         const char* what) {
    const auto x = whole_value(v, pointer, 0);
    if (!x) return std::nullopt;
    if (*x >= count) {
      p_.add(pointer, std::string(what) + " " + std::to_string(*x) + " does not exist (the file has " +
                          std::to_string(count) + ")");
      return std::nullopt;
    }
    return static_cast<std::size_t>(*x);
  }

  std::optional<std::size_t> index(const Json& object, const std::string& pointer, std::string_view key,
                                   bool required, std::size_t count, const char* what) {
    const Json* v = member(object, key);
    if (v == nullptr) {
      if (required) p_.add(pointer, "missing required key \"" + std::string(key) + "\"");
      return std::nullopt;
    }
    return index_value(*v, child(pointer, key), count, what);
  }

  // An array of indices (absent: nullptr).
  const Json* indices(const Json& object, const std::string& pointer, std::string_view key, bool required,
                      std::size_t count, const char* what, bool non_empty = false) {
    const Json* v = array(object, pointer, key, required);
    if (v == nullptr) return nullptr;
    if (non_empty && v->empty()) p_.add(child(pointer, key), "must not be empty");
    for (std::size_t i = 0; i < v->size(); ++i) index_value((*v)[i], child(child(pointer, key), i), count, what);
    return v;
  }

  std::optional<std::string> string(const Json& object, const std::string& pointer, std::string_view key,
                                    bool required) {
    return p_.string_at(object, pointer, key, required);
  }

  // An array of numbers, of `count` (0: any number of them). Returns them when `count` is given and
  // they are good (absent: nothing, and no fault).
  std::optional<std::vector<double>> numbers(const Json& object, const std::string& pointer, std::string_view key,
                                             std::size_t count) {
    const Json* v = member(object, key);
    if (v == nullptr) return std::nullopt;
    const std::string at = child(pointer, key);
    if (count > 0) return p_.numbers(*v, at, count);
    if (!v->is_array()) {
      p_.add(at, "expected an array of numbers, got " + describe(*v));
      return std::nullopt;
    }
    for (std::size_t i = 0; i < v->size(); ++i) (void)p_.number((*v)[i], child(at, i));
    return std::nullopt;
  }

  void boolean(const Json& object, const std::string& pointer, std::string_view key) {
    const Json* v = member(object, key);
    if (v != nullptr && !v->is_boolean()) p_.add(child(pointer, key), "expected true or false, got " + describe(*v));
  }
  void add(const std::string& pointer, std::string message) { p_.add(pointer, std::move(message)); }
  void add_always(const std::string& pointer, std::string message) { p_.add_always(pointer, std::move(message)); }

  // A number member (the message of json::Problems::number_at).
  void number(const Json& object, const std::string& pointer, std::string_view key, bool required) {
    (void)p_.number_at(object, pointer, key, required);
  }

 private:
  json::Problems& p_;
};

}  // namespace posec::gltf_input
