// The fuzzers' input as a file for loaders that read one: an anonymous memory file
// (memfd_create), read through /proc/self/fd, so that no file is left behind.
#pragma once

#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

namespace quell::fuzz {

// Replaces the file's contents with DATA and returns its path.
inline const std::string& input_file(const uint8_t* data, std::size_t size) {
  static const int fd = ::memfd_create("quell-fuzz-input", 0);
  static const std::string path = "/proc/self/fd/" + std::to_string(fd);
  // Without /proc every input would be "cannot read": a fuzzer exploring nothing.
  static const bool readable = fd >= 0 && ::access(path.c_str(), R_OK) == 0;
  if (!readable || ::ftruncate(fd, 0) != 0 || (size > 0 && ::pwrite(fd, data, size, 0) != static_cast<ssize_t>(size)))
    std::abort();  // the harness, not the code under test
  return path;
}

}  // namespace quell::fuzz
