// The operator page's files from a directory, for GET and HEAD on paths no route serves.
#pragma once

#include <httplib.h>

#include <string>

namespace waverley::server::http {

// Fills `res` with the file under `root` that `path` names ("/" and directories: index.html),
// with its Content-Type; false when there is none. Paths with ".." segments name nothing.
bool serve_static_file(const std::string& root, const std::string& path, httplib::Response& res);

}  // namespace waverley::server::http
