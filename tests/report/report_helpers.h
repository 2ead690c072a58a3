// Helpers shared by the report tests: what a printing function writes on a stream, as text, and a text
// split into its lines.
#pragma once

#include <sstream>
#include <string>
#include <vector>

namespace millsim::test {

/// What `print(os)` writes on a fresh stream.
template <class Print>
std::string printed_by(Print print) {
  std::ostringstream os;
  print(os);
  return os.str();
}

/// The lines of `text`, without their newlines.
inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

}  // namespace millsim::test
