#include "graspq/experiments/shard.h"

#include <cctype>

#include "graspq/common/error.h"

namespace graspq::experiments {
namespace {

bool Digits(const std::string& s) {
  if (s.empty() || s.size() > 12) return false;
  for (char c : s) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  }
  return true;
}

}  // namespace

ShardSpec ParseShard(const std::string& text, const std::string& option) {
  const std::size_t slash = text.find('/');
  const std::string i = slash == std::string::npos ? text : text.substr(0, slash);
  const std::string n = slash == std::string::npos ? std::string() : text.substr(slash + 1);
  GRASPQ_THROW_UNLESS(Digits(i) && Digits(n), option, ": expected I/N (shard I of N, 0 <= I < N), got '", text, "'");
  ShardSpec s;
  s.index = std::stoull(i);
  s.count = std::stoull(n);
  GRASPQ_THROW_UNLESS(s.count >= 1 && s.index < s.count, option, ": expected 0 <= I < N and N >= 1, got '", text,
                      "'");
  return s;
}

}  // namespace graspq::experiments
