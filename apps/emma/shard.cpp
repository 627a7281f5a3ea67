#include "shard.hpp"

#include <charconv>
#include <cstdlib>
#include <stdexcept>

#include <fmt/format.h>

#include "stable_hash.hpp"

namespace emma::cli {
namespace {

constexpr int kMaxShards = 1000000;

// A whole number of `text`, or -1 when `text` is anything else ("", "2.5", "-1", "3x").
long long whole_number(const std::string& text) {
  long long value = -1;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return error == std::errc() && end == text.data() + text.size() && !text.empty() ? value : -1;
}

long long environment_number(const EnvironmentLookup& environment, const char* name) {
  const char* text = environment(name);
  if (text == nullptr) return -1;
  const long long value = whole_number(text);
  if (value < 0) throw std::invalid_argument(fmt::format("{}='{}' is not a whole number", name, text));
  return value;
}

Shard checked(long long index, long long count, const std::string& what) {
  if (count < 1 || count > kMaxShards)
    throw std::invalid_argument(fmt::format("{}: N = {} shards; N must be 1 to {}", what, count, kMaxShards));
  if (index < 1 || index > count)
    throw std::invalid_argument(fmt::format(
        "{}: shard K = {} of N = {}; K must be 1 to N (shards count from 1)", what, index, count));
  return {static_cast<int>(index), static_cast<int>(count)};
}

// "env" and "env/N": a SLURM array task, else a Kubernetes indexed Job's pod.
Shard from_environment(long long count, const EnvironmentLookup& environment) {
  const long long slurm_id = environment_number(environment, "SLURM_ARRAY_TASK_ID");
  if (slurm_id >= 0) {
    const long long slurm_count = environment_number(environment, "SLURM_ARRAY_TASK_COUNT");
    const long long min = environment_number(environment, "SLURM_ARRAY_TASK_MIN");
    const long long max = environment_number(environment, "SLURM_ARRAY_TASK_MAX");
    // Any other array (0-based, stepped, with gaps) would silently leave shards out.
    if ((min >= 0 && min != 1) || (max >= 0 && slurm_count >= 0 && max != slurm_count))
      throw std::invalid_argument(
          fmt::format("env: the SLURM array runs tasks {} to {} ({} tasks); submit it as --array=1-N", min,
                      max, slurm_count));
    if (count < 0) count = slurm_count;
    if (count < 0)
      throw std::invalid_argument("env: SLURM_ARRAY_TASK_COUNT is not set: give N as --shard env/N");
    return checked(slurm_id, count, fmt::format("env (SLURM_ARRAY_TASK_ID={})", slurm_id));
  }
  const long long job_index = environment_number(environment, "JOB_COMPLETION_INDEX");
  if (job_index < 0)
    throw std::invalid_argument(
        "env: neither SLURM_ARRAY_TASK_ID (a SLURM job array) nor JOB_COMPLETION_INDEX (a Kubernetes "
        "indexed Job) is set");
  if (count < 0)
    throw std::invalid_argument(
        "env: JOB_COMPLETION_INDEX gives the shard, not their number: use --shard env/N, N the Job's "
        "completions");
  return checked(job_index + 1, count, fmt::format("env (JOB_COMPLETION_INDEX={})", job_index));
}

}  // namespace

Shard parse_shard(const std::string& text, const EnvironmentLookup& environment) {
  const std::size_t slash = text.find('/');
  const std::string k = text.substr(0, slash);
  const long long n = slash == std::string::npos ? -1 : whole_number(text.substr(slash + 1));
  if (slash != std::string::npos && n < 0)
    throw std::invalid_argument("'" + text + "': N is not a whole number");
  if (k == "env") return from_environment(n, environment);
  const long long index = whole_number(k);
  if (slash == std::string::npos || index < 0)
    throw std::invalid_argument("'" + text + "': expected K/N (e.g. 2/4: the second of four), env or env/N");
  return checked(index, n, "'" + text + "'");
}

CLI::Validator shard_option() {
  return CLI::Validator(
      [](std::string& text) {
        try {
          text = to_string(parse_shard(text, [](const char* name) { return std::getenv(name); }));
          return std::string();
        } catch (const std::invalid_argument& e) {
          return std::string(e.what());
        }
      },
      "K/N");
}

int shard_of(const std::string& run_id, int count) {
  return static_cast<int>(stable_hash(run_id) % static_cast<std::uint64_t>(count)) + 1;
}

std::string to_string(const Shard& shard) {
  return fmt::format("{}/{}", shard.index, shard.count);
}

std::string shard_file_name(const Shard& shard) {
  return fmt::format("shard-{}-of-{}.jsonl", shard.index, shard.count);
}

}  // namespace emma::cli
