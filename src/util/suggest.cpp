#include "util/suggest.h"

#include <algorithm>
#include <cctype>

namespace millsim {

int edit_distance(const std::string& a, const std::string& b) {
  const auto low = [](char c) { return char(std::tolower(static_cast<unsigned char>(c))); };
  const size_t n = a.size(), m = b.size();
  // Three rows of the dynamic programme: i - 2, i - 1 and i.
  std::vector<int> d2(m + 1), d1(m + 1), d0(m + 1);
  for (size_t j = 0; j <= m; ++j) d1[j] = int(j);
  for (size_t i = 1; i <= n; ++i) {
    d0[0] = int(i);
    for (size_t j = 1; j <= m; ++j) {
      const int cost = low(a[i - 1]) == low(b[j - 1]) ? 0 : 1;
      d0[j] = std::min({d1[j] + 1, d0[j - 1] + 1, d1[j - 1] + cost});
      if (i > 1 && j > 1 && low(a[i - 1]) == low(b[j - 2]) && low(a[i - 2]) == low(b[j - 1])) d0[j] = std::min(d0[j], d2[j - 2] + 1);
    }
    std::swap(d2, d1);
    std::swap(d1, d0);
  }
  return d1[m];
}

std::string nearest_name(const std::string& word, const std::vector<std::string>& candidates) {
  const int limit = word.size() <= 4 ? 1 : word.size() <= 8 ? 2 : 3;
  std::string best;
  int best_d = limit + 1;
  bool tie = false;
  for (const std::string& c : candidates) {
    if (c == word) continue;
    const int d = edit_distance(word, c);
    if (d < best_d) best = c, best_d = d, tie = false;
    else if (d == best_d && c != best) tie = true;
  }
  return best_d <= limit && !tie ? best : std::string();
}

std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates, const std::string& prefix) {
  const std::string n = nearest_name(word, candidates);
  return n.empty() ? std::string() : " (did you mean '" + prefix + n + "'?)";
}

}  // namespace millsim
