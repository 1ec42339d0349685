#pragma once
// Running dfnconvert (the DFNCONVERT define) as a user would, for the command-line tests:
// through the shell (so that tests can redirect and pipe), stdout and stderr captured.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace dfn::test_cli {

struct Run {
  int code;         // exit status; -1 when killed by a signal
  std::string out;  // stdout and stderr together, unless the command redirects them
};

// Runs `shell` (a command line for /bin/sh) and returns what it printed.
inline Run run_shell(const std::string& shell) {
  const std::string cmd = "{ " + shell + " ; } 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  std::string out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = ::pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// dfnconvert ARGS (ARGS may hold shell redirections).
inline Run run(const std::string& args) { return run_shell(std::string(DFNCONVERT) + " " + args); }

inline std::filesystem::path scratch(const std::string& name) {
  std::filesystem::path d = std::filesystem::path(DFNKIT_TEST_SCRATCH) / "dfnconvert" / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

inline void write_file(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

// Quotes a path for the shell.
inline std::string q(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

}  // namespace dfn::test_cli
