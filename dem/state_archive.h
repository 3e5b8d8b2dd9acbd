// A run's state as named byte blobs: what a checkpoint holds (io/checkpoint_file.h writes it
// to disk) and what the determinism hash covers.
//
// Each stateful class lists its fields once, in a static `state_fields(self, visitor)`
// template, and the same list both saves (ArchiveWriter, self const) and restores
// (ArchiveReader, self mutable): a field added to one direction cannot be forgotten in the
// other. Blobs are raw bytes of plain values (doubles, integers, Eigen fixed-size vectors),
// tagged with the element size so a checkpoint of a different build is refused by name
// instead of read as garbage. Structs (the laws' History, a mesh contact, a bond breakage)
// list their members with state_fields too and a vector of them is stored as one column per
// member: a struct's padding bytes are indeterminate, and stored raw they would make equal
// states hash differently. Byte order is the machine's: a checkpoint is for
// continuing a run on the same kind of machine, not an exchange format (the HDF5 results are).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace furrow::dem {

/// A checkpoint that cannot be read into this run: missing field, wrong element size or
/// count. what() names the field.
class ArchiveError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One named field: element_size bytes per element, bytes.size() / element_size elements.
struct ArchiveBlob {
  std::uint32_t element_size = 0;  ///< B
  std::vector<std::byte> bytes;
};

/// Named blobs, ordered by name (so the hash and the file do not depend on insertion order).
using StateArchive = std::map<std::string, ArchiveBlob>;

template <class T>
inline constexpr bool kArchivable =
    std::is_trivially_destructible_v<T>&& std::is_standard_layout_v<T> && !std::is_pointer_v<T>;

/// A visitor that does nothing: what HasStateFields probes with.
struct FieldProbe {
  template <class U>
  void operator()(const char*, U&) const {}
  [[nodiscard]] FieldProbe nested(const std::string&) const { return {}; }
};

/// Types that list their members with a static state_fields(self, visitor).
template <class T>
concept HasStateFields = requires(T& t, FieldProbe& p) {
  T::state_fields(t, p);
};

template <class T>
struct IsStdArray : std::false_type {};
template <class E, std::size_t N>
struct IsStdArray<std::array<E, N>> : std::true_type {};

namespace detail {

// Appends one element's members to per-member columns "<prefix><member>".
class ColumnGather {
 public:
  ColumnGather(StateArchive& archive, std::string prefix)
      : archive_(archive), prefix_(std::move(prefix)) {}
  template <class U>
  void operator()(const char* name, const U& m) {
    if constexpr (HasStateFields<U>) {
      ColumnGather g(archive_, prefix_ + name + "/");
      U::state_fields(m, g);
    } else if constexpr (IsStdArray<U>::value) {
      for (const auto& e : m) (*this)(name, e);
    } else {
      static_assert(kArchivable<U>, "only plain values are archived");
      ArchiveBlob& b = archive_[prefix_ + name];
      b.element_size = sizeof(U);
      const auto* p = reinterpret_cast<const std::byte*>(&m);
      b.bytes.insert(b.bytes.end(), p, p + sizeof(U));
    }
  }
  [[nodiscard]] ColumnGather nested(const std::string& name) const {
    return {archive_, prefix_ + name + "/"};
  }

 private:
  StateArchive& archive_;
  std::string prefix_;
};

// Reads one element's members back from the columns, each column's cursor advancing.
class ColumnScatter {
 public:
  ColumnScatter(const StateArchive& archive, std::string prefix,
                std::map<std::string, std::size_t>& cursor)
      : archive_(archive), prefix_(std::move(prefix)), cursor_(cursor) {}
  template <class U>
  void operator()(const char* name, U& m) const {
    if constexpr (HasStateFields<U>) {
      ColumnScatter s(archive_, prefix_ + name + "/", cursor_);
      U::state_fields(m, s);
    } else if constexpr (IsStdArray<U>::value) {
      for (auto& e : m) (*this)(name, e);
    } else {
      static_assert(kArchivable<U>, "only plain values are archived");
      const std::string key = prefix_ + name;
      const auto it = archive_.find(key);
      if (it == archive_.end())
        throw ArchiveError("checkpoint has no field " + key +
                           " (written by a different version or kind of run)");
      if (it->second.element_size != sizeof(U))
        throw ArchiveError("checkpoint field " + key + " has " +
                           std::to_string(it->second.element_size) + "-byte elements, this build " +
                           std::to_string(sizeof(U)) + " (written by a different build)");
      std::size_t& at = cursor_[key];
      if (at + sizeof(U) > it->second.bytes.size())
        throw ArchiveError("checkpoint field " + key + " is shorter than its count says");
      std::memcpy(static_cast<void*>(&m), it->second.bytes.data() + at, sizeof(U));
      at += sizeof(U);
    }
  }
  [[nodiscard]] ColumnScatter nested(const std::string& name) const {
    return {archive_, prefix_ + name + "/", cursor_};
  }

 private:
  const StateArchive& archive_;
  std::string prefix_;
  std::map<std::string, std::size_t>& cursor_;
};

}  // namespace detail

/// Saves fields under "<prefix><name>".
class ArchiveWriter {
 public:
  ArchiveWriter(StateArchive& archive, std::string prefix)
      : archive_(archive), prefix_(std::move(prefix)) {}

  template <class T>
  void operator()(const char* name, const std::vector<T>& v) {
    if constexpr (HasStateFields<T>) {
      (*this)((std::string(name) + "#count").c_str(), static_cast<std::uint64_t>(v.size()));
      // Every column exists even for an empty vector (a reader can tell it from a missing one).
      const T probe{};
      StateArchive cols;
      detail::ColumnGather shape(cols, prefix_ + name + "/");
      T::state_fields(probe, shape);
      for (auto& [key, blob] : cols) {
        ArchiveBlob& b = archive_[key];
        b.element_size = blob.element_size;
        b.bytes.clear();
      }
      detail::ColumnGather g(archive_, prefix_ + name + "/");
      for (const T& e : v) T::state_fields(e, g);
    } else {
      static_assert(kArchivable<T>, "only plain values are archived");
      ArchiveBlob& b = slot(name);
      b.element_size = sizeof(T);
      b.bytes.resize(v.size() * sizeof(T));
      if (!v.empty()) std::memcpy(b.bytes.data(), v.data(), b.bytes.size());
    }
  }
  void operator()(const char* name, const std::vector<bool>& v) {
    std::vector<std::uint8_t> u(v.begin(), v.end());
    (*this)(name, u);
  }
  template <class T>
  void operator()(const char* name, const T& value) {
    if constexpr (HasStateFields<T>) {
      ArchiveWriter w = nested(name);
      T::state_fields(value, w);
    } else {
      static_assert(kArchivable<T>, "only plain values are archived");
      ArchiveBlob& b = slot(name);
      b.element_size = sizeof(T);
      b.bytes.resize(sizeof(T));
      std::memcpy(b.bytes.data(), &value, sizeof(T));
    }
  }
  void operator()(const char* name, const std::string& s) {
    std::vector<char> c(s.begin(), s.end());
    (*this)(name, c);
  }
  /// A writer for a nested object's fields, "<prefix><name>/".
  [[nodiscard]] ArchiveWriter nested(const std::string& name) const {
    return {archive_, prefix_ + name + "/"};
  }

 private:
  ArchiveBlob& slot(const char* name) { return archive_[prefix_ + name]; }
  StateArchive& archive_;
  std::string prefix_;
};

/// Restores fields saved by ArchiveWriter; throws ArchiveError naming a missing or
/// mismatched field.
class ArchiveReader {
 public:
  ArchiveReader(const StateArchive& archive, std::string prefix)
      : archive_(archive), prefix_(std::move(prefix)) {}

  template <class T>
  void operator()(const char* name, std::vector<T>& v) const {
    if constexpr (HasStateFields<T>) {
      std::uint64_t n = 0;
      (*this)((std::string(name) + "#count").c_str(), n);
      v.assign(n, T{});
      std::map<std::string, std::size_t> cursor;
      const detail::ColumnScatter s(archive_, prefix_ + name + "/", cursor);
      for (T& e : v) T::state_fields(e, s);
    } else {
      static_assert(kArchivable<T>, "only plain values are archived");
      const ArchiveBlob& b = find(name, sizeof(T));
      if (b.bytes.size() % sizeof(T) != 0)
        throw ArchiveError("checkpoint field " + prefix_ + name + ": " +
                           std::to_string(b.bytes.size()) + " bytes is not a whole number of " +
                           std::to_string(sizeof(T)) + "-byte elements");
      v.resize(b.bytes.size() / sizeof(T));
      if (!v.empty()) std::memcpy(static_cast<void*>(v.data()), b.bytes.data(), b.bytes.size());
    }
  }
  void operator()(const char* name, std::vector<bool>& v) const {
    std::vector<std::uint8_t> u;
    (*this)(name, u);
    v.assign(u.begin(), u.end());
  }
  template <class T>
  void operator()(const char* name, T& value) const {
    if constexpr (HasStateFields<T>) {
      const ArchiveReader r = nested(name);
      T::state_fields(value, r);
    } else {
      static_assert(kArchivable<T>, "only plain values are archived");
      const ArchiveBlob& b = find(name, sizeof(T));
      if (b.bytes.size() != sizeof(T))
        throw ArchiveError("checkpoint field " + prefix_ + name + ": " +
                           std::to_string(b.bytes.size()) + " bytes where one " +
                           std::to_string(sizeof(T)) + "-byte value was expected");
      std::memcpy(static_cast<void*>(&value), b.bytes.data(), sizeof(T));
    }
  }
  void operator()(const char* name, std::string& s) const {
    std::vector<char> c;
    (*this)(name, c);
    s.assign(c.begin(), c.end());
  }
  [[nodiscard]] ArchiveReader nested(const std::string& name) const {
    return {archive_, prefix_ + name + "/"};
  }
  /// Whether "<prefix><name>" is present.
  [[nodiscard]] bool has(const std::string& name) const {
    return archive_.count(prefix_ + name) != 0;
  }

 private:
  const ArchiveBlob& find(const char* name, std::size_t element_size) const {
    const auto it = archive_.find(prefix_ + name);
    if (it == archive_.end())
      throw ArchiveError("checkpoint has no field " + prefix_ + name +
                         " (written by a different version or kind of run)");
    if (it->second.element_size != element_size)
      throw ArchiveError("checkpoint field " + prefix_ + name + " has " +
                         std::to_string(it->second.element_size) + "-byte elements, this build " +
                         std::to_string(element_size) + " (written by a different build)");
    return it->second;
  }
  const StateArchive& archive_;
  std::string prefix_;
};

/// 64-bit FNV-1a over every blob's name, element size and bytes, in name order: equal
/// hashes mean (up to a collision) bit-identical states.
[[nodiscard]] inline std::uint64_t archive_hash(const StateArchive& archive) {
  std::uint64_t h = 14695981039346656037ull;
  auto mix = [&h](const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t k = 0; k < n; ++k) {
      h ^= c[k];
      h *= 1099511628211ull;
    }
  };
  for (const auto& [name, blob] : archive) {
    mix(name.data(), name.size() + 1);
    mix(&blob.element_size, sizeof(blob.element_size));
    const std::uint64_t n = blob.bytes.size();
    mix(&n, sizeof(n));
    mix(blob.bytes.data(), blob.bytes.size());
  }
  return h;
}

}  // namespace furrow::dem
