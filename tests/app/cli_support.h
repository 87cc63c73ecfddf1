#pragma once
// What the end-to-end tests share: running the built `hopper` (HOPPER_EXE)
// or a shell line, and the tiny test scene (tests/app/tiny.toml, TINY_SCENE).
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <fmt/core.h>

namespace hopperflow::test {

struct Result {
  int status = -1;
  std::string output;  // stdout + stderr
};

// Runs `cmd` with /bin/sh, collecting stdout and stderr.
inline Result shell(const std::string& cmd) {
  Result r;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) r.output.append(buf, n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

// Runs the built hopper with `args` (shell words).
inline Result hopper(const std::string& args) { return shell(std::string(HOPPER_EXE) + " " + args); }

// tests/app/tiny.toml with run.duration = `duration`.
inline std::string tiny_scene(double duration) {
  std::ifstream in(TINY_SCENE);
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  const std::string key = "duration = 5";
  const auto at = text.find(key);
  if (at != std::string::npos) text.replace(at, key.size(), fmt::format("duration = {}", duration));
  return text;
}

}  // namespace hopperflow::test
