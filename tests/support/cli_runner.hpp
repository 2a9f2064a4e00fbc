// Test helpers for end-to-end tests of the interceptsim command: run it, read a file, a fresh
// scratch folder.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace isim::testing {

struct CliOutcome {
  int code;            // exit status (-1: did not exit normally)
  std::string output;  // stdout and stderr
};

// Runs `cli args` through the shell, capturing stdout and stderr.
inline CliOutcome RunCommand(const std::string& cli, const std::string& args) {
  FILE* p = popen((cli + " " + args + " 2>&1").c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// The whole file (empty if it cannot be read).
inline std::string Slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// TempDir()/<prefix><name>, removed if it exists (not created).
inline std::string FreshPath(const std::string& prefix, const std::string& name) {
  const std::string d = ::testing::TempDir() + "/" + prefix + name;
  std::filesystem::remove_all(d);
  return d;
}

}  // namespace isim::testing
