#include "util/state_archive.h"

#include "util/error.h"

namespace millsim {

void StateWriter::header(const char* name, std::size_t elem, std::size_t count) {
  const std::uint32_t len = std::uint32_t(std::strlen(name));
  const std::uint64_t e = elem, c = count;
  append(&len, sizeof len);
  append(name, len);
  append(&e, sizeof e);
  append(&c, sizeof c);
}

void StateWriter::put(const char* name, const std::vector<std::string>& v) {
  put(name, std::uint64_t(v.size()));
  for (const auto& s : v) put(name, s);
}

void StateReader::fail(const std::string& name, const std::string& what) const {
  throw InputError(source_ + ": record '" + name + "' (byte " + std::to_string(pos_) + "): " + what +
                   "; allowed: a checkpoint written by this build of millsim for this scene");
}

void StateReader::read(void* out, std::size_t n, const char* name) {
  if (n > bytes_.size() - pos_) fail(name, "truncated (" + std::to_string(n) + " bytes wanted, " + std::to_string(bytes_.size() - pos_) + " left)");
  if (n) std::memcpy(out, bytes_.data() + pos_, n);
  pos_ += n;
}

std::size_t StateReader::count(const char* name, std::size_t elem, long long expect) {
  std::uint32_t len = 0;
  read(&len, sizeof len, name);
  if (len > 256 || len > bytes_.size() - pos_) fail(name, "not a record header");
  const std::string got(bytes_.data() + pos_, len);
  pos_ += len;
  if (got != name) fail(name, "found record '" + got + "' instead");
  std::uint64_t e = 0, c = 0;
  read(&e, sizeof e, name);
  read(&c, sizeof c, name);
  if (e != elem) fail(name, "element size " + std::to_string(e) + " bytes, this build's is " + std::to_string(elem));
  if (expect >= 0 && c != std::uint64_t(expect)) fail(name, std::to_string(c) + " elements where this scene has " + std::to_string(expect));
  if (elem && c > (bytes_.size() - pos_) / elem) fail(name, "truncated (" + std::to_string(c) + " elements announced)");
  return std::size_t(c);
}

void StateReader::take(const char* name, std::size_t elem, std::size_t n, void* out) {
  count(name, elem, (long long)n);
  read(out, elem * n, name);
}

void StateReader::get(const char* name, std::string& s) {
  const std::size_t n = count(name, 1, -1);
  s.assign(bytes_.data() + pos_, n);
  pos_ += n;
}

void StateReader::get(const char* name, std::vector<std::string>& v) {
  const auto n = value<std::uint64_t>(name);
  if (n > bytes_.size()) fail(name, "bad count");
  v.resize(n);
  for (auto& s : v) get(name, s);
}

}  // namespace millsim
