#include "image/atomic_file.h"

#include <unistd.h>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

namespace lightlab::image {

namespace fs = std::filesystem;

std::string temporaryPathFor(const std::string& path) {
  const fs::path p(path);
  std::string name = ".";  // appended piecewise: GCC 12 warns falsely on "." + string (PR105329)
  name += p.stem().string();
  name += ".tmp";
  name += std::to_string(::getpid());  // two processes writing one target stay apart
  name += p.extension().string();
  return (p.parent_path() / name).string();
}

std::string commitTemporary(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    return path + ": cannot rename the finished file into place (" + ec.message() + ")";
  }
  return {};
}

std::string whyNotWritable(const std::string& path) {
  const int error = errno;  // of the failed open, before anything else can change it
  fs::path folder = fs::path(path).parent_path();
  if (folder.empty()) folder = ".";
  std::error_code ec;
  const fs::file_status status = fs::status(folder, ec);
  if (status.type() == fs::file_type::not_found)
    return "the folder " + folder.string() + " does not exist";
  if (!ec && status.type() != fs::file_type::directory) return folder.string() + " is not a folder";
  return error ? std::string(std::strerror(error)) : std::string("reason unknown");
}

std::string writeFileAtomic(const std::string& path, std::string_view bytes) {
  const std::string tmp = temporaryPathFor(path);
  {
    errno = 0;
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return path + ": cannot open for writing (" + whyNotWritable(path) + ")";
    out.write(bytes.data(), std::streamsize(bytes.size()));
    out.flush();
    if (!out) {
      out.close();
      std::remove(tmp.c_str());
      return path + ": write failed (disk full?)";
    }
  }
  return commitTemporary(tmp, path);
}

}  // namespace lightlab::image
