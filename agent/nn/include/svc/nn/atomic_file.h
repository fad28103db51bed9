// Replacing a file so that a reader, a crash or a SIGKILL at any moment sees either the old
// file or the whole new one: the bytes go to `path`.tmp in the same folder, are fsync'ed,
// renamed over `path`, and the folder is fsync'ed so the rename itself survives a crash.
#pragma once

#include <initializer_list>
#include <string>
#include <string_view>

namespace svc::nn {

// Writes the pieces one after the other. Throws std::runtime_error naming the path and the
// system's reason; the temporary file is removed and `path` left as it was.
void write_file_atomically(const std::string& path, std::initializer_list<std::string_view> pieces);

}  // namespace svc::nn
