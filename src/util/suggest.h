// Suggest: the nearest of a few names to a misspelt one, for "did you mean ...?" in the messages of
// unknown options and scene keys. Nearness is the optimal-string-alignment distance (insertions,
// deletions, substitutions and swaps of two neighbours, each 1), case-insensitive.
#pragma once

#include <string>
#include <vector>

namespace millsim {

/// The optimal-string-alignment distance between a and b, letters compared case-insensitively.
int edit_distance(const std::string& a, const std::string& b);

/// The candidate nearest to `word` when it is near enough to be a slip: a distance of at most 1 for words
/// of up to 4 letters, 2 up to 8, 3 beyond; "" when none is, or when two candidates are equally near.
std::string nearest_name(const std::string& word, const std::vector<std::string>& candidates);

/// " (did you mean 'NAME'?)" for nearest_name's answer, "" when there is none.
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates, const std::string& prefix = "");

}  // namespace millsim
