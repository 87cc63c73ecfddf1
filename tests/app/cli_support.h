#pragma once
// What the end-to-end tests share: running the built `hopper` (HOPPER_EXE)
// or a shell line, and the tiny test scene (tests/app/tiny.toml, TINY_SCENE).
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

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

// What Debian's ffprobe (package ffmpeg, from scripts/install-deps.sh) reads
// from a movie's first video stream, counting the decoded frames.
struct Probe {
  bool ok = false;
  std::string error;  // ffprobe's output when !ok
  std::string codec, pix_fmt;
  int width = 0, height = 0;
  long frames = -1;
  double duration = -1, fps = -1;  // seconds (container), frames per second (stream)
};

inline Probe ffprobe(const std::string& movie) {
  Probe p;
  Result r = shell(fmt::format("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                               "stream=codec_name,pix_fmt,width,height,nb_read_frames,avg_frame_rate "
                               "-show_entries format=duration -of json '{}'",
                               movie));
  if (r.status != 0) {
    p.error = r.status == 127 ? "ffprobe not found: install Debian's ffmpeg (scripts/install-deps.sh)" : r.output;
    return p;
  }
  try {
    const auto j = nlohmann::json::parse(r.output);
    const auto& s = j.at("streams").at(0);
    p.codec = s.at("codec_name").get<std::string>();
    p.pix_fmt = s.value("pix_fmt", "");
    p.width = s.at("width").get<int>();
    p.height = s.at("height").get<int>();
    p.frames = std::stol(s.at("nb_read_frames").get<std::string>());
    int num = 0, den = 1;
    if (std::sscanf(s.at("avg_frame_rate").get<std::string>().c_str(), "%d/%d", &num, &den) == 2 && den > 0)
      p.fps = static_cast<double>(num) / den;
    p.duration = std::stod(j.at("format").at("duration").get<std::string>());
    p.ok = true;
  } catch (const std::exception& e) {
    p.error = fmt::format("{}: {}", e.what(), r.output);
  }
  return p;
}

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
