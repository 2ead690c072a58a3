// StateArchive: the byte stream of a checkpoint. Engines and observers write their state as tagged
// records (a name, the element size and count, the bytes) and read it back in the same order; a record
// that does not match (another name, another element size, another count where the reader knows it) is an
// InputError naming the checkpoint file and the record, so a checkpoint from another build or scene is
// refused instead of misread.
//
// Records hold plain values and arrays of them, copied bytewise: scalars, enums, structs of scalars and
// fixed-size Eigen vectors (arrays of doubles). The archive is read by the build that wrote it or one with
// the same layouts (the element sizes check that); it is not a portable interchange format.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

namespace millsim {

class StateWriter {
 public:
  /// One value.
  template <class T>
  void put(const char* name, const T& v) {
    static_assert(std::is_trivially_destructible_v<T>, "bytewise records only");
    header(name, sizeof(T), 1);
    append(&v, sizeof(T));
  }
  /// An array.
  template <class T>
  void put(const char* name, const std::vector<T>& v) {
    static_assert(std::is_trivially_destructible_v<T>, "bytewise records only");
    header(name, sizeof(T), v.size());
    append(v.data(), v.size() * sizeof(T));
  }
  void put(const char* name, const std::string& s) {
    header(name, 1, s.size());
    append(s.data(), s.size());
  }
  void put(const char* name, const std::vector<std::string>& v);
  const std::string& bytes() const { return bytes_; }

 private:
  void header(const char* name, std::size_t elem, std::size_t count);
  void append(const void* p, std::size_t n) { bytes_.append(static_cast<const char*>(p), n); }
  std::string bytes_;
};

class StateReader {
 public:
  /// Reads `bytes`; `source` names them in errors (the checkpoint file).
  StateReader(std::string bytes, std::string source) : bytes_(std::move(bytes)), source_(std::move(source)) {}

  template <class T>
  void get(const char* name, T& v) {
    static_assert(std::is_trivially_destructible_v<T>, "bytewise records only");
    take(name, sizeof(T), 1, &v);
  }
  /// An array; `expect` >= 0: the count it must have (else any count is taken).
  template <class T>
  void get(const char* name, std::vector<T>& v, long long expect = -1) {
    static_assert(std::is_trivially_destructible_v<T>, "bytewise records only");
    const std::size_t n = count(name, sizeof(T), expect);
    v.resize(n);
    read(v.data(), n * sizeof(T), name);
  }
  void get(const char* name, std::string& s);
  void get(const char* name, std::vector<std::string>& v);
  /// Convenience: the value.
  template <class T>
  T value(const char* name) {
    T v{};
    get(name, v);
    return v;
  }
  /// True when every record has been read.
  bool at_end() const { return pos_ == bytes_.size(); }
  /// Throws InputError "SOURCE: record NAME: what".
  [[noreturn]] void fail(const std::string& name, const std::string& what) const;
  const std::string& source() const { return source_; }

 private:
  void take(const char* name, std::size_t elem, std::size_t n, void* out);
  std::size_t count(const char* name, std::size_t elem, long long expect);
  void read(void* out, std::size_t n, const char* name);
  std::string bytes_, source_;
  std::size_t pos_ = 0;
};

}  // namespace millsim
