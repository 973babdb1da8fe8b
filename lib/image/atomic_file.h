// Outputs are written to a temporary name beside the target and renamed into place, so an
// interrupted run leaves the previous file intact, never a truncated one.
#pragma once

#include <string>
#include <string_view>

namespace lightlab::image {

// A temporary name in the target's directory (rename is atomic within one file system); it
// keeps the extension, so that writers that choose a format by extension still work.
std::string temporaryPathFor(const std::string& path);
// Renames tmp onto path; on failure removes tmp. Empty string on success, else the reason.
std::string commitTemporary(const std::string& tmp, const std::string& path);
// Why `path` cannot be opened for writing, said for a person: "the folder D does not exist",
// "D is not a folder", else the system's reason (errno), e.g. "Permission denied".
std::string whyNotWritable(const std::string& path);
// Writes bytes atomically. Empty string on success, else "path: reason".
std::string writeFileAtomic(const std::string& path, std::string_view bytes);

}  // namespace lightlab::image
