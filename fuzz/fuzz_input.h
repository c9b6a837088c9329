#pragma once
// Helpers shared by the fuzz targets (fuzz/targets/*.cpp). Every semloc parser of outside input
// reads a path, so a target writes its input to a per-process scratch file and calls the parser;
// the contract checked is the CLI's: bad input raises InputError or OptionError (one message,
// exit 2) and nothing else — any other exception escapes and is reported as a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "semloc/util/error.h"

namespace semloc::fuzz {

// The scratch folder of this process (created once, under TMPDIR or /tmp).
inline const std::filesystem::path& scratchDir() {
  static const std::filesystem::path dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::filesystem::path d = std::filesystem::path(tmp && *tmp ? tmp : "/tmp") /
                              ("semloc-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

// Writes the input to scratchDir()/name and returns that path.
inline std::filesystem::path writeInput(const uint8_t* data, size_t size, const std::string& name) {
  const auto path = scratchDir() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

// Runs fn(); an InputError or OptionError is the expected answer to bad input.
template <typename Fn>
void expectCleanErrors(Fn fn) {
  try {
    fn();
  } catch (const InputError&) {
  } catch (const OptionError&) {
  }
}

inline std::string_view asText(const uint8_t* data, size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace semloc::fuzz
