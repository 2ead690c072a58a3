#include "io/stl_file.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <string_view>

#include "io/input_file.h"
#include "util/error.h"
#include "util/hash.h"
#include "util/output.h"

namespace millsim {
namespace {

constexpr std::uint64_t kBinaryHeaderBytes = 84;  // 80-byte header + uint32 count
constexpr std::uint64_t kBinaryRecordBytes = 50;  // normal, 3 vertices (12 floats), uint16 attribute
// An ASCII facet is ~250 bytes as CAD tools write it; 4 kB a triangle leaves room for any indentation and
// comments in the solid's name while keeping a runaway file (or /dev/zero behind a link) from filling memory.
constexpr std::uint64_t kMaxAsciiBytesPerTriangle = 4096;

const char* const kAsciiForm =
    "an ASCII STL: solid NAME, then per triangle 'facet normal nx ny nz', 'outer loop', three 'vertex x y z', 'endloop', 'endfacet', "
    "and endsolid NAME";

std::string allowed_text(std::size_t max_triangles) {
  return "an ASCII or binary STL file of 1 to " + std::to_string(max_triangles) + " triangles";
}

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

std::uint32_t le32(const unsigned char* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
}

void put_le32(char* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = char((v >> (8 * i)) & 0xffu);
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }

bool iequal(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
  return true;
}

/// Whether the text begins, after white space, with the word "solid" (the ASCII form's first word).
bool starts_with_solid(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size() && is_space(text[i])) ++i;
  if (text.size() - i < 5 || !iequal(text.substr(i, 5), "solid")) return false;
  return i + 5 == text.size() || is_space(text[i + 5]);
}

/// Whether the bytes are those of a binary file rather than text: a NUL or another control character
/// that no ASCII STL holds, in the first kilobytes.
bool looks_binary(std::string_view text) {
  const std::size_t n = std::min<std::size_t>(text.size(), 4096);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 && !is_space(char(c))) return true;
  }
  return false;
}

/// The triangle count of the binary form when `size` bytes are exactly what the header's count asks for.
bool binary_form(std::uint64_t size, std::uint32_t count) {
  return size >= kBinaryHeaderBytes && size - kBinaryHeaderBytes == kBinaryRecordBytes * count;
}

void check_finite(const Triangle& t, const std::string& path, std::size_t number) {
  for (const Eigen::Vector3d* v : {&t.a, &t.b, &t.c})
    for (int i = 0; i < 3; ++i)
      if (!std::isfinite((*v)[i]))
        throw InputError(path + ": triangle " + std::to_string(number) + ": a coordinate is not finite (" + num((*v)[i]) +
                         " m after the unit); allowed: finite coordinates");
}

std::vector<Triangle> read_binary(const std::string& path, std::string_view bytes, double unit_m, std::size_t max_triangles) {
  const std::uint32_t count = le32(reinterpret_cast<const unsigned char*>(bytes.data()) + 80);
  if (count == 0) throw InputError(path + ": a binary STL that holds no triangle; allowed: " + allowed_text(max_triangles));
  if (count > max_triangles)
    throw InputError(path + ": holds " + std::to_string(count) + " triangles; allowed: at most " + std::to_string(max_triangles));
  std::vector<Triangle> out(count);
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data()) + kBinaryHeaderBytes;
  for (std::uint32_t k = 0; k < count; ++k, p += kBinaryRecordBytes) {
    // Little-endian IEEE floats by their bits, whatever the host's order; the record's normal (p[0..11]) is not used.
    auto coord = [&](int i) { return double(std::bit_cast<float>(le32(p + 12 + 4 * i))) * unit_m; };
    Triangle& t = out[k];
    t.a = {coord(0), coord(1), coord(2)};
    t.b = {coord(3), coord(4), coord(5)};
    t.c = {coord(6), coord(7), coord(8)};
    check_finite(t, path, std::size_t(k) + 1);
  }
  return out;
}

/// The ASCII form, word by word (CAD tools differ in line breaks and indentation), each word with its line.
class AsciiReader {
 public:
  AsciiReader(const std::string& path, std::string_view text, double unit_m, std::size_t max_triangles)
      : path_(path), text_(text), unit_m_(unit_m), max_triangles_(max_triangles) {}

  std::vector<Triangle> read() {
    std::vector<Triangle> out;
    expect("solid", "'solid NAME'");
    skip_line();  // the name
    for (;;) {
      const std::string_view w = word();
      if (w.empty()) fail("the file ends before 'endsolid' (a truncated file?)");
      if (iequal(w, "endsolid")) {
        skip_line();  // the name
        // Some tools put several solids in one file: their triangles are read as one mesh.
        const std::string_view next = word();
        if (next.empty()) break;
        if (!iequal(next, "solid")) fail("expected 'solid NAME' or the end of the file after 'endsolid', found '" + shown(next) + "'");
        skip_line();
        continue;
      }
      if (!iequal(w, "facet")) fail("expected 'facet normal nx ny nz' or 'endsolid', found '" + shown(w) + "'");
      if (out.size() == max_triangles_)
        throw InputError(path_ + ":" + std::to_string(line_) + ": holds more than " + std::to_string(max_triangles_) +
                         " triangles; allowed: at most " + std::to_string(max_triangles_));
      expect("normal", "'facet normal nx ny nz'");
      for (int i = 0; i < 3; ++i) number("'facet normal nx ny nz'", nullptr);  // not used: the vertex order orients
      expect("outer", "'outer loop'");
      expect("loop", "'outer loop'");
      Triangle t;
      const std::size_t n = out.size() + 1;
      for (Eigen::Vector3d* v : {&t.a, &t.b, &t.c}) {
        expect("vertex", "'vertex x y z'");
        for (int i = 0; i < 3; ++i) {
          const double x = number("'vertex x y z'", &n) * unit_m_;
          if (!std::isfinite(x))
            throw InputError(path_ + ":" + std::to_string(line_) + ": triangle " + std::to_string(n) + ": a coordinate is not finite (" + num(x) +
                             " m after the unit); allowed: finite coordinates");
          (*v)[i] = x;
        }
      }
      expect("endloop", "'endloop' (an STL facet is a triangle: three vertices)");
      expect("endfacet", "'endfacet'");
      out.push_back(t);
    }
    if (out.empty()) throw InputError(path_ + ": an ASCII STL that holds no triangle; allowed: " + allowed_text(max_triangles_));
    return out;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(path_ + ":" + std::to_string(line_) + ": " + what + "; allowed: " + kAsciiForm);
  }

  /// A word for a message: at most 40 characters, control bytes as '?'.
  static std::string shown(std::string_view w) {
    std::string s(w.substr(0, 40));
    for (char& c : s)
      if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
    return w.size() > 40 ? s + "..." : s;
  }

  /// The next word ("" at the end); line_ is the line it is on (at the end, the last word's line).
  std::string_view word() {
    const std::size_t line = line_;
    while (pos_ < text_.size() && is_space(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
    if (pos_ == text_.size()) {
      line_ = line;
      return {};
    }
    const std::size_t b = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    return text_.substr(b, pos_ - b);
  }

  void skip_line() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  }

  void expect(std::string_view keyword, const std::string& form) {
    const std::string_view w = word();
    if (w.empty()) fail("the file ends where " + form + " was expected");
    if (!iequal(w, keyword)) fail("expected " + form + ", found '" + shown(w) + "'");
  }

  /// A number of the form; a coordinate out of the range of double is reported for its triangle (*triangle).
  double number(const std::string& form, const std::size_t* triangle) {
    std::string_view w = word();
    if (w.empty()) fail("the file ends where " + form + " was expected");
    const std::string_view original = w;
    if (w.size() > 1 && w[0] == '+') w.remove_prefix(1);  // from_chars takes no '+'
    double v = 0;
    const auto r = std::from_chars(w.data(), w.data() + w.size(), v);
    if (r.ec == std::errc::result_out_of_range && r.ptr == w.data() + w.size()) {
      if (!triangle) return 0;  // a normal's value does not matter
      throw InputError(path_ + ":" + std::to_string(line_) + ": triangle " + std::to_string(*triangle) + ": the coordinate '" + shown(original) +
                       "' is out of the range of numbers (not finite); allowed: finite coordinates");
    }
    if (r.ec != std::errc() || r.ptr != w.data() + w.size()) fail("expected " + form + ", found '" + shown(original) + "' where a number belongs");
    return v;
  }

  const std::string& path_;
  std::string_view text_;
  double unit_m_;
  std::size_t max_triangles_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
};

}  // namespace

std::vector<Triangle> read_stl(const std::string& path, double unit_m, std::size_t max_triangles, std::string* checksum_hex) {
  if (!(unit_m > 0) || !std::isfinite(unit_m))
    throw InputError(path + ": unit " + num(unit_m) + " m per file unit; allowed: a finite length > 0 (1 for metres, 0.001 for millimetres)");
  const std::string allowed = allowed_text(max_triangles);
  const std::uint64_t size = check_input_file(path, kMaxBinaryFileBytes, allowed);
  if (size == 0) throw InputError(path + ": is empty; allowed: " + allowed);

  // A binary file's size follows from its count: refuse an oversized one before reading it whole.
  if (size >= kBinaryHeaderBytes) {
    std::ifstream in(path, std::ios::binary);
    unsigned char head[kBinaryHeaderBytes];
    if (!in || !in.read(reinterpret_cast<char*>(head), sizeof head))
      throw InputError(path + ": cannot be read (" + std::strerror(errno) + "); allowed: " + allowed);
    const std::uint32_t count = le32(head + 80);
    if (binary_form(size, count) && count > max_triangles)
      throw InputError(path + ": holds " + std::to_string(count) + " triangles; allowed: at most " + std::to_string(max_triangles));
  }
  const std::uint64_t per = kMaxAsciiBytesPerTriangle;
  const std::uint64_t max_bytes =
      max_triangles >= (kMaxBinaryFileBytes - kBinaryHeaderBytes) / per ? kMaxBinaryFileBytes : kBinaryHeaderBytes + per * max_triangles;
  const std::string bytes = read_input_file(path, max_bytes, allowed);
  if (bytes.empty()) throw InputError(path + ": is empty; allowed: " + allowed);
  if (checksum_hex) {
    Fnv1a h;
    h.add(bytes.data(), bytes.size());
    *checksum_hex = h.hex();
  }

  if (bytes.size() >= kBinaryHeaderBytes && binary_form(bytes.size(), le32(reinterpret_cast<const unsigned char*>(bytes.data()) + 80)))
    return read_binary(path, bytes, unit_m, max_triangles);
  if (!looks_binary(bytes) && starts_with_solid(bytes)) return AsciiReader(path, bytes, unit_m, max_triangles).read();

  if (bytes.size() < kBinaryHeaderBytes)
    throw InputError(path + ": " + std::to_string(bytes.size()) + " bytes that are neither ASCII STL (which begins with 'solid') nor binary STL (" +
                     std::to_string(kBinaryHeaderBytes) + " bytes at least); allowed: " + allowed);
  const std::uint32_t count = le32(reinterpret_cast<const unsigned char*>(bytes.data()) + 80);
  const std::uint64_t expected = kBinaryHeaderBytes + kBinaryRecordBytes * std::uint64_t(count);
  throw InputError(path + ": truncated or not an STL: as binary STL its header says " + std::to_string(count) + " triangles (" +
                   std::to_string(expected) + " bytes) but the file has " + std::to_string(bytes.size()) +
                   " bytes, and it is not ASCII STL (text beginning with 'solid'); allowed: " + allowed);
}

void write_stl_binary(const std::string& path, const std::string& name, const std::vector<Triangle>& triangles) {
  if (triangles.size() > std::numeric_limits<std::uint32_t>::max())
    throw OutputError("cannot write '" + path + "': " + std::to_string(triangles.size()) + " triangles, more than a binary STL holds (2^32 - 1)");
  AtomicFile f(path);
  // Not "solid ...": a header that begins so makes naive readers take the file for ASCII.
  char header[kBinaryHeaderBytes] = {};
  const std::string text = "millsim binary STL: " + name;
  std::memcpy(header, text.data(), std::min<std::size_t>(text.size(), 80));
  put_le32(header + 80, std::uint32_t(triangles.size()));
  f.stream().write(header, sizeof header);
  char rec[kBinaryRecordBytes];
  for (const Triangle& t : triangles) {
    const Eigen::Vector3d c = (t.b - t.a).cross(t.c - t.a);
    const double len = c.norm();
    const Eigen::Vector3d n = len > 0 ? Eigen::Vector3d(c / len) : Eigen::Vector3d::Zero();  // a degenerate triangle: a zero normal
    const Eigen::Vector3d* v[4] = {&n, &t.a, &t.b, &t.c};
    for (int i = 0; i < 12; ++i) put_le32(rec + 4 * i, std::bit_cast<std::uint32_t>(float((*v[i / 3])[i % 3])));
    rec[48] = rec[49] = 0;  // attribute byte count
    f.stream().write(rec, sizeof rec);
  }
  f.commit();
}

}  // namespace millsim
