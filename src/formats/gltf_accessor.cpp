// The glTF reader's accessors (gltf_accessor.hpp).
#include "formats/gltf_accessor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <span>

#include "formats/gltf_read_fault.hpp"

namespace posec::gltf_read {

namespace {

// a + b·c, or nothing when it passes 2^64.
std::optional<std::size_t> reach(std::size_t a, std::size_t b, std::size_t c) {
  std::size_t product = 0;
  std::size_t sum = 0;
  if (__builtin_mul_overflow(b, c, &product) || __builtin_add_overflow(a, product, &sum)) return std::nullopt;
  return sum;
}

std::string byte_text(const std::optional<std::size_t>& at) { return at ? "byte " + std::to_string(*at) : "past byte 2^64"; }

// Bytes per component of a glTF component type; 0 for one posec does not read.
int component_size(int type) {
  switch (type) {
    case gltf_input::kByte:
    case gltf_input::kUnsignedByte: return 1;
    case gltf_input::kShort:
    case gltf_input::kUnsignedShort: return 2;
    case gltf_input::kUnsignedInt:
    case gltf_input::kFloat: return 4;
    default: return 0;
  }
}

// One component at q; nothing for a type posec does not read.
std::optional<double> component_value(int type, bool normalized, const unsigned char* q) {
  switch (type) {
    case gltf_input::kFloat: {
      float f;
      std::memcpy(&f, q, 4);
      return f;
    }
    case gltf_input::kByte: {
      const auto x = static_cast<std::int8_t>(*q);
      return normalized ? std::max(x / 127.0, -1.0) : x;
    }
    case gltf_input::kUnsignedByte: return normalized ? *q / 255.0 : *q;
    case gltf_input::kShort: {
      std::int16_t x;
      std::memcpy(&x, q, 2);
      return normalized ? std::max(x / 32767.0, -1.0) : x;
    }
    case gltf_input::kUnsignedShort: {
      std::uint16_t x;
      std::memcpy(&x, q, 2);
      return normalized ? x / 65535.0 : x;
    }
    case gltf_input::kUnsignedInt: {
      std::uint32_t x;
      std::memcpy(&x, q, 4);
      return x;
    }
    default: return std::nullopt;
  }
}

// The most components an accessor without a buffer view (all zeros) may have: 128 MiB of doubles.
constexpr std::size_t kMostZeros = std::size_t{1} << 24;

// Where an accessor's elements are, once checked.
struct ElementLayout {
  const unsigned char* first = nullptr;
  std::size_t stride = 0;
  int components = 0;
  int size = 0;  // bytes per component
};

ElementLayout checked_layout(const gltf_input::Model& model, const gltf_input::Accessor& accessor,
                             const std::string& path, const std::string& at, const std::string& where) {
  const int components = accessor.components;
  const int size = component_size(accessor.component_type);
  if (components <= 0) fail_at(path, at + "/type", where + " has an unknown type");
  if (size <= 0) fail_at(path, at + "/componentType", where + " has an unknown component type");
  if (accessor.buffer_view < 0 || static_cast<std::size_t>(accessor.buffer_view) >= model.buffer_views.size()) {
    fail_at(path, at, where + " names a buffer view the file does not have");
  }
  const auto view_index = static_cast<std::size_t>(accessor.buffer_view);
  const std::string view_at = item("bufferViews", view_index);
  const gltf_input::BufferView& view = model.buffer_views[view_index];
  if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= model.buffers.size()) {
    fail_at(path, view_at + "/buffer", where + ": its buffer view " + std::to_string(view_index) + " points to a missing buffer");
  }
  const std::span<const unsigned char> data = model.buffers[static_cast<std::size_t>(view.buffer)].bytes();
  const std::size_t element = static_cast<std::size_t>(components) * static_cast<std::size_t>(size);
  const std::size_t stride = view.byte_stride != 0 ? view.byte_stride : element;
  const std::size_t count = accessor.count;
  if (view.byte_offset > data.size() || view.byte_length > data.size() - view.byte_offset) {
    fail_at(path, view_at + (view.byte_length <= data.size() ? "/byteOffset" : "/byteLength"),
            where + ": its buffer view lies outside its buffer: buffer view " + std::to_string(view_index) + " reaches " +
                byte_text(reach(view.byte_offset, 1, view.byte_length)) + " of buffer " + std::to_string(view.buffer) +
                ", which has " + std::to_string(data.size()) + " bytes");
  }
  if (stride < element) {
    fail_at(path, view_at + "/byteStride",
            where + ": byteStride " + std::to_string(stride) + " is less than its " + std::to_string(element) + "-byte elements");
  }
  if (count > 0 && (accessor.byte_offset > view.byte_length ||
                    (count - 1) > (view.byte_length - accessor.byte_offset - std::min(element, view.byte_length - accessor.byte_offset)) / stride ||
                    accessor.byte_offset + (count - 1) * stride + element > view.byte_length)) {
    const auto end = reach(accessor.byte_offset, count - 1, stride);
    // The offset is at fault when the elements would fit from byte 0 of the view, else the count.
    const auto from_start = reach(0, count - 1, stride);
    const bool fits_from_start = from_start && *from_start <= view.byte_length && element <= view.byte_length - *from_start;
    fail_at(path, at + (fits_from_start ? "/byteOffset" : "/count"),
            where + ": " + std::to_string(count) + " elements do not fit in its buffer view: they reach " +
                byte_text(end ? reach(*end, 1, element) : end) + " of buffer view " + std::to_string(view_index) +
                ", which has " + std::to_string(view.byte_length) + " bytes");
  }
  return {data.data() + view.byte_offset + accessor.byte_offset, stride, components, size};
}

// A non-sparse accessor's elements from its buffer view (zeros without one), each finite.
std::vector<double> stored_elements(const gltf_input::Model& model, const gltf_input::Accessor& accessor,
                                    const std::string& path, const std::string& at, const std::string& where) {
  if (accessor.buffer_view < 0 && accessor.components > 0 && component_size(accessor.component_type) > 0) {
    // glTF: an accessor without a buffer view holds zeros. Bounded, as its count is the file's say.
    if (accessor.count > kMostZeros / static_cast<std::size_t>(accessor.components)) {
      fail_at(path, at + "/count", where + ": " + std::to_string(accessor.count) + " elements of zeros (it has no buffer view) are more than posec holds");
    }
    return std::vector<double>(accessor.count * static_cast<std::size_t>(accessor.components), 0.0);
  }
  const ElementLayout layout = checked_layout(model, accessor, path, at, where);
  std::vector<double> out;
  out.reserve(accessor.count * static_cast<std::size_t>(layout.components));
  for (std::size_t i = 0; i < accessor.count; ++i) {
    const unsigned char* p = layout.first + i * layout.stride;
    for (int c = 0; c < layout.components; ++c) {
      const auto v = component_value(accessor.component_type, accessor.normalized, p + static_cast<std::size_t>(c * layout.size));
      if (!v) fail_at(path, at + "/componentType", where + " has a component type posec does not read");
      if (!std::isfinite(*v)) fail_at(path, at, where + " holds a value that is not finite (element " + std::to_string(i) + ")");
      out.push_back(*v);
    }
  }
  return out;
}

// glTF's sparse storage applied to `out`: the elements its indices name (increasing, below the
// accessor's count) replaced by its values, which are stored as the accessor's own are.
void apply_sparse(const gltf_input::Model& model, const gltf_input::Accessor& accessor, const std::string& path,
                  const std::string& at, const std::string& where, std::vector<double>& out) {
  const gltf_input::SparsePart& sparse = accessor.sparse_part;
  const std::string sparse_at = at + "/sparse";
  if (sparse.count > accessor.count) {
    fail_at(path, sparse_at + "/count", where + ": " + std::to_string(sparse.count) + " sparse elements, more than its " +
                                            std::to_string(accessor.count));
  }
  const int type = sparse.indices_type;
  if (!gltf_input::is_unsigned_integer(type)) {
    fail_at(path, sparse_at + "/indices/componentType", where + ": sparse indices must be unsigned bytes, shorts or ints");
  }
  gltf_input::Accessor indices_of;
  indices_of.buffer_view = sparse.indices_view;
  indices_of.byte_offset = sparse.indices_offset;
  indices_of.component_type = type;
  indices_of.components = 1;
  indices_of.count = sparse.count;
  gltf_input::Accessor values_of = accessor;
  values_of.sparse = false;
  values_of.buffer_view = sparse.values_view;
  values_of.byte_offset = sparse.values_offset;
  values_of.count = sparse.count;
  const std::vector<double> indices = stored_elements(model, indices_of, path, sparse_at + "/indices", where + "'s sparse indices");
  const std::vector<double> values = stored_elements(model, values_of, path, sparse_at + "/values", where + "'s sparse values");
  const auto width = static_cast<std::size_t>(accessor.components);
  for (std::size_t k = 0; k < indices.size(); ++k) {
    if (indices[k] >= static_cast<double>(accessor.count) || (k > 0 && !(indices[k] > indices[k - 1]))) {
      fail_at(path, sparse_at + "/indices",
              where + ": sparse index " + std::to_string(k) + " is " + std::to_string(static_cast<std::uint64_t>(indices[k])) +
                  (indices[k] >= static_cast<double>(accessor.count) ? ", past its " + std::to_string(accessor.count) + " elements"
                                                                    : ", not above the one before it"));
    }
    std::copy_n(values.begin() + static_cast<std::ptrdiff_t>(k * width), width,
                out.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(indices[k]) * width));
  }
}

}  // namespace

std::vector<double> read_accessor(const gltf_input::Model& model, int index, const std::string& path,
                                  const std::string& what, const std::string& reference) {
  if (index < 0 || static_cast<std::size_t>(index) >= model.accessors.size()) {
    fail_at(path, reference, what + ": accessor " + std::to_string(index) + " does not exist");
  }
  const std::string at = item("accessors", static_cast<std::size_t>(index));
  const std::string where = "accessor " + std::to_string(index) + " (" + what + ")";
  const gltf_input::Accessor& accessor = model.accessors[static_cast<std::size_t>(index)];
  std::vector<double> out = stored_elements(model, accessor, path, at, where);
  if (accessor.sparse) apply_sparse(model, accessor, path, at, where, out);
  return out;
}

}  // namespace posec::gltf_read
