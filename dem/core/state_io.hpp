// Raw binary writer/reader for the engine state file. Values are written as their in-memory
// bytes (same build, same machine: the file exists to resume runs bit-identically, not to
// exchange data). A length prefix guards each array; the reader checks every read.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <type_traits>
#include <vector>

#include "dem/core/error.hpp"

namespace entrain::dem {

class StateWriter {
 public:
  explicit StateWriter(const std::string& path) : path_(path), tmp_(path + ".tmp") {
    f_ = std::fopen(tmp_.c_str(), "wb");
    if (!f_) throw RuntimeError("cannot open " + tmp_ + " for writing the state file");
  }
  ~StateWriter() {
    if (f_) {
      std::fclose(f_);
      std::remove(tmp_.c_str());
    }
  }
  StateWriter(const StateWriter&) = delete;
  StateWriter& operator=(const StateWriter&) = delete;

  void bytes(const void* d, std::size_t n) {
    if (n && std::fwrite(d, 1, n, f_) != n) throw RuntimeError("write failed: " + tmp_);
  }
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable<T>::value, "pod() needs a trivially copyable type");
    bytes(&v, sizeof v);
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable<T>::value, "vec() needs a trivially copyable type");
    const std::uint64_t n = v.size();
    pod(n);
    bytes(v.data(), n * sizeof(T));
  }
  /// Close and move the file into place (atomic on POSIX): a crash never leaves half a state.
  void finish() {
    const std::uint64_t end = 0x454E44454E44454Eull;
    pod(end);
    if (std::fclose(f_) != 0) {
      f_ = nullptr;
      throw RuntimeError("close failed: " + tmp_);
    }
    f_ = nullptr;
    if (std::rename(tmp_.c_str(), path_.c_str()) != 0)
      throw RuntimeError("cannot rename " + tmp_ + " to " + path_);
  }

 private:
  std::string path_, tmp_;
  std::FILE* f_ = nullptr;
};

class StateReader {
 public:
  explicit StateReader(const std::string& path) : path_(path) {
    f_ = std::fopen(path.c_str(), "rb");
    if (!f_) throw RuntimeError("cannot open state file " + path);
  }
  ~StateReader() {
    if (f_) std::fclose(f_);
  }
  StateReader(const StateReader&) = delete;
  StateReader& operator=(const StateReader&) = delete;

  void bytes(void* d, std::size_t n) {
    if (n && std::fread(d, 1, n, f_) != n)
      throw RuntimeError(path_ + ": truncated or corrupt state file");
  }
  template <class T>
  void pod(T& v) {
    static_assert(std::is_trivially_copyable<T>::value, "pod() needs a trivially copyable type");
    bytes(&v, sizeof v);
  }
  template <class T>
  void vec(std::vector<T>& v) {
    std::uint64_t n = 0;
    pod(n);
    if (n > (std::uint64_t{1} << 34) / sizeof(T))
      throw RuntimeError(path_ + ": corrupt state file (array length " + std::to_string(n) + ")");
    v.resize(static_cast<std::size_t>(n));
    bytes(v.data(), static_cast<std::size_t>(n) * sizeof(T));
  }
  void finish() {
    std::uint64_t end = 0;
    pod(end);
    if (end != 0x454E44454E44454Eull) throw RuntimeError(path_ + ": corrupt state file (no end mark)");
  }

 private:
  std::string path_;
  std::FILE* f_ = nullptr;
};

}  // namespace entrain::dem
