// A fresh directory under the system's temporary directory for one test, removed after it.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <filesystem>
#include <iterator>
#include <string>

namespace lightlab::testutil {

class ScratchDir {
 public:
  // <temp>/lightlab-<name>-<pid>: two test processes running at once stay apart.
  explicit ScratchDir(const std::string& name)
      : dir_(std::filesystem::temp_directory_path() /
             ("lightlab-" + name + "-" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(dir_);
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  // How many entries the directory holds (an output and no temporary beside it: 1).
  std::size_t entries() const {
    return std::size_t(std::distance(std::filesystem::directory_iterator(dir_),
                                     std::filesystem::directory_iterator()));
  }

 private:
  std::filesystem::path dir_;
};

}  // namespace lightlab::testutil
