// What the CLI tests share: running the `emma` binary, a scratch output folder per test, reading its files.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace cli_test {

inline const std::string kSource = EMMA_SOURCE_DIR;

struct Result {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

inline Result run(const std::string& args) {
  // One file per process and call: ctest runs these tests in parallel processes.
  static int calls = 0;
  const std::string err_file = ::testing::TempDir() + "emma_cli_stderr_" + std::to_string(getpid()) + "_" +
                               std::to_string(calls++) + ".txt";
  const std::string command = std::string(EMMA_BINARY) + " " + args + " 2>" + err_file;
  Result r;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) r.out.append(buffer.data(), n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (FILE* f = fopen(err_file.c_str(), "r")) {
    while ((n = fread(buffer.data(), 1, buffer.size(), f)) > 0) r.err.append(buffer.data(), n);
    fclose(f);
  }
  std::remove(err_file.c_str());
  return r;
}

// An output folder of this process's own, removed with everything in it when the test ends, unless the test
// failed (then it is kept, and its path printed, to look at; a test that throws is recorded as failed only
// after this has gone, so its folder is removed). Without it every run of the suite left ~45 MB of run
// folders in the temporary directory.
struct ScratchDir {
  const std::string path;
  explicit ScratchDir(const std::string& name)
      : path(::testing::TempDir() + name + "_" + std::to_string(getpid())) {
    std::filesystem::remove_all(path);
  }
  ~ScratchDir() {
    std::error_code ignored;  // the overload that does not throw, in a destructor
    if (::testing::Test::HasFailure())
      std::printf("[ kept ] %s\n", path.c_str());
    else
      std::filesystem::remove_all(path, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
};

inline std::vector<std::string> read_lines(const std::string& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace cli_test
