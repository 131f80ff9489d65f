#include "binary_blocks.hpp"

#include "atomic_file.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace spa::io {

namespace {

template <class T>
void append_raw(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

}  // namespace

void BlockWriter::put(const std::string& name, std::size_t elem_size, std::size_t count, const void* data) {
  append_raw(body_, static_cast<std::uint64_t>(name.size()));
  body_ += name;
  append_raw(body_, static_cast<std::uint64_t>(elem_size));
  append_raw(body_, static_cast<std::uint64_t>(count));
  body_.append(static_cast<const char*>(data), elem_size * count);
}

std::string BlockWriter::bytes() const { return magic_ + '\n' + body_; }

void BlockWriter::write_atomically(const std::string& path) const { write_file_atomically(path, bytes()); }

BlockReader::BlockReader(const std::string& path, const std::string& magic) : path_(path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open checkpoint '" + path + "': " + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  bytes_ = ss.str();
  const std::string head = magic + '\n';
  if (bytes_.compare(0, head.size(), head) != 0)
    throw std::runtime_error("'" + path + "' is not a file of this kind (expected it to start with '" + magic + "')");
  std::size_t at = head.size();
  auto read_u64 = [&](const char* what) {
    if (at + 8 > bytes_.size()) throw std::runtime_error("'" + path + "' is truncated (while reading " + what + ")");
    std::uint64_t v;
    std::memcpy(&v, bytes_.data() + at, 8);
    at += 8;
    return v;
  };
  while (at < bytes_.size()) {
    const std::uint64_t name_len = read_u64("a block name");
    if (at + name_len > bytes_.size()) throw std::runtime_error("'" + path + "' is truncated (in a block name)");
    std::string name = bytes_.substr(at, name_len);
    at += name_len;
    const std::uint64_t elem = read_u64(name.c_str());
    const std::uint64_t count = read_u64(name.c_str());
    if (elem == 0 || count > (bytes_.size() - at) / elem)
      throw std::runtime_error("'" + path + "' is truncated (block '" + name + "')");
    blocks_[name] = Block{elem, count, bytes_.data() + at};
    at += elem * count;
  }
}

const BlockReader::Block& BlockReader::find(const std::string& name, std::size_t elem_size) const {
  const auto it = blocks_.find(name);
  if (it == blocks_.end()) fail(name, "block is missing");
  if (it->second.elem_size != elem_size)
    fail(name, "element size " + std::to_string(it->second.elem_size) + ", expected " + std::to_string(elem_size));
  return it->second;
}

void BlockReader::fail(const std::string& name, const std::string& why) const {
  throw std::runtime_error("'" + path_ + "': block '" + name + "': " + why);
}

}  // namespace spa::io
