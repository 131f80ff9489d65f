#pragma once
// A small self-describing binary container for checkpoints: a magic line, then named
// blocks (name, element size, element count, raw bytes). Readers look blocks up by name
// and check their sizes, so a file from another version or a truncated file gives an
// error that names the file and the block instead of a silently wrong state.
// Byte order and floating-point format are the machine's own (checkpoints are for
// restarting on the same kind of machine, bit for bit).

#include <algorithm>
#include <cstdint>
#include <map>
#include <string>
#include <type_traits>
#include <vector>

namespace spa::io {

class BlockWriter {
 public:
  explicit BlockWriter(std::string magic) : magic_(std::move(magic)) {}

  template <class T>
  void add(const std::string& name, const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put(name, sizeof(T), v.size(), v.data());
  }
  template <class T>
  void add_scalar(const std::string& name, T value) {
    static_assert(std::is_trivially_copyable_v<T>);
    put(name, sizeof(T), 1, &value);
  }

  // Writes to a temporary file beside `path`, then renames it over `path`, so a reader
  // never sees a half-written checkpoint.
  void write_atomically(const std::string& path) const;
  std::string bytes() const;  // the file as write_atomically writes it

 private:
  void put(const std::string& name, std::size_t elem_size, std::size_t count, const void* data);
  std::string magic_;
  std::string body_;
};

class BlockReader {
 public:
  // Reads the whole file; throws std::runtime_error naming the file when it is missing,
  // has another magic line, or is truncated.
  BlockReader(const std::string& path, const std::string& magic);

  template <class T>
  std::vector<T> get(const std::string& name) const {
    const Block& b = find(name, sizeof(T));
    std::vector<T> v(b.count);
    if (b.count) std::copy_n(reinterpret_cast<const char*>(b.data), b.count * sizeof(T), reinterpret_cast<char*>(v.data()));
    return v;
  }
  template <class T>
  T get_scalar(const std::string& name) const {
    const auto v = get<T>(name);
    if (v.size() != 1) fail(name, "expected one value, found " + std::to_string(v.size()));
    return v[0];
  }
  bool has(const std::string& name) const { return blocks_.count(name) > 0; }
  const std::string& path() const { return path_; }

 private:
  struct Block {
    std::size_t elem_size, count;
    const char* data;
  };
  const Block& find(const std::string& name, std::size_t elem_size) const;
  [[noreturn]] void fail(const std::string& name, const std::string& why) const;

  std::string path_;
  std::string bytes_;
  std::map<std::string, Block> blocks_;
};

}  // namespace spa::io
