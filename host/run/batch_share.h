// The parts of a session list that the tasks of a Slurm array take (`batch --share I/N`).
#pragma once
#include <cstddef>
#include <string>
#include <utility>

namespace gazeflow {

// "I/N" with 0 <= I < N <= 100000.
bool parse_share(const std::string& text, int* part, int* parts);

// Sessions [first, second) of part `part` of `parts` contiguous parts of `n` sessions, as
// equal as possible (the first n % parts parts have one more).
std::pair<size_t, size_t> share_range(size_t n, int part, int parts);

// Parts of at most `per_part` sessions each: ceil(n / per_part).
int parts_for(size_t n, int per_part);

}  // namespace gazeflow
