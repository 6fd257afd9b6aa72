// I/N shares of a session list.
#include "host/run/batch_share.h"

#include <cstdlib>

namespace gazeflow {

bool parse_share(const std::string& text, int* part, int* parts) {
  const size_t slash = text.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 == text.size()) return false;
  char* end = nullptr;
  const std::string a = text.substr(0, slash), b = text.substr(slash + 1);
  const long i = std::strtol(a.c_str(), &end, 10);
  if (*end || a.find_first_not_of("0123456789") != std::string::npos) return false;
  const long n = std::strtol(b.c_str(), &end, 10);
  if (*end || b.find_first_not_of("0123456789") != std::string::npos) return false;
  if (n < 1 || n > 100000 || i < 0 || i >= n) return false;
  *part = static_cast<int>(i);
  *parts = static_cast<int>(n);
  return true;
}

std::pair<size_t, size_t> share_range(size_t n, int part, int parts) {
  const size_t p = static_cast<size_t>(parts), i = static_cast<size_t>(part);
  const size_t base = n / p, extra = n % p;
  const size_t begin = i * base + (i < extra ? i : extra);
  return {begin, begin + base + (i < extra ? 1 : 0)};
}

int parts_for(size_t n, int per_part) {
  if (per_part < 1 || n == 0) return 1;
  return static_cast<int>((n + static_cast<size_t>(per_part) - 1) / static_cast<size_t>(per_part));
}

}  // namespace gazeflow
