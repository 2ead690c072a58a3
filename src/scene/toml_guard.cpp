#include "scene/toml_guard.h"

#include <algorithm>
#include <cctype>

#include "util/error.h"

namespace millsim {
namespace {

bool bare_key_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'; }

}  // namespace

void check_scene_text(const std::string& text, const std::string& name) {
  if (text.size() > kMaxSceneBytes)
    throw InputError(name + ": " + std::to_string(text.size()) + " bytes is too long for a scene file; allowed: at most " +
                     std::to_string(kMaxSceneBytes) + " bytes");
  // A small scanner: strings and comments are skipped; a chain is a run of key parts (bare words or
  // quoted strings) joined by dots, with blanks around the dots. A number such as 1.5 is a chain of 2;
  // that is below any limit. Only the longest chain matters.
  int line = 1, chain_line = 1, parts = 0;
  bool after_dot = false;  // the chain ended with a dot and waits for its next part
  const size_t n = text.size();
  auto part = [&] {
    if (parts == 0 || !after_dot)
      parts = 1, chain_line = line;
    else
      ++parts;
    after_dot = false;
    if (parts > kMaxKeyParts)
      throw InputError(name + ":" + std::to_string(chain_line) + ": a dotted key of more than " + std::to_string(kMaxKeyParts) +
                       " parts; allowed: sections nested at most " + std::to_string(kMaxKeyParts) + " deep");
  };
  for (size_t i = 0; i < n;) {
    const char c = text[i];
    if (c == '\n') {
      ++line, ++i;
      if (!after_dot) parts = 0;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r') {
      ++i;
      continue;
    }
    if (c == '#') {
      while (i < n && text[i] != '\n') ++i;
      continue;
    }
    if (c == '.') {
      after_dot = parts > 0;
      ++i;
      continue;
    }
    if (c == '"' || c == '\'') {
      const bool multi = text.compare(i, 3, std::string(3, c)) == 0;
      const std::string close = multi ? std::string(3, c) : std::string(1, c);
      size_t j = i + close.size();
      while (j < n) {
        if (c == '"' && text[j] == '\\') {
          j += 2;
          continue;
        }
        if (text.compare(j, close.size(), close) == 0) break;
        if (text[j] == '\n') {
          ++line;
          if (!multi) break;  // an unterminated string: the parser reports it
        }
        ++j;
      }
      i = std::min(n, j + close.size());
      if (multi)
        parts = 0, after_dot = false;
      else
        part();
      continue;
    }
    if (bare_key_char(c)) {
      while (i < n && bare_key_char(text[i])) ++i;
      part();
      continue;
    }
    parts = 0, after_dot = false;  // '=', brackets, commas, braces end a chain
    ++i;
  }
}

}  // namespace millsim
