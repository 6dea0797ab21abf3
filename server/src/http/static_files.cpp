#include "static_files.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>

namespace waverley::server::http {
namespace {

std::string type_of(const std::filesystem::path& file) {
  static const std::pair<std::string_view, std::string_view> kTypes[] = {
      {".html", "text/html"},        {".js", "text/javascript"},
      {".mjs", "text/javascript"},   {".css", "text/css"},
      {".json", "application/json"}, {".geojson", "application/geo+json"},
      {".svg", "image/svg+xml"},     {".png", "image/png"},
      {".ico", "image/x-icon"},      {".map", "application/json"},
      {".woff2", "font/woff2"},      {".txt", "text/plain"}};
  const std::string ext = file.extension().string();
  for (const auto& [e, type] : kTypes) {
    if (ext == e) return std::string(type);
  }
  return "application/octet-stream";
}

}  // namespace

bool serve_static_file(const std::string& root, const std::string& path, httplib::Response& res) {
  if (root.empty() || path.empty() || path[0] != '/') return false;
  std::filesystem::path relative;
  for (const auto& segment : std::filesystem::path(path.substr(1))) {
    if (segment == ".." || segment == ".") return false;
    relative /= segment;
  }
  std::filesystem::path file = std::filesystem::path(root) / relative;
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) file /= "index.html";
  if (!std::filesystem::is_regular_file(file, ec)) return false;
  std::ifstream in(file, std::ios::binary);
  if (!in) return false;
  std::ostringstream content;
  content << in.rdbuf();
  res.status = 200;
  res.set_content(content.str(), type_of(file));
  // The page's own scripts and API only; images (map tiles) from wherever the operator points
  // the tile layer. Styles inline too: the map and plot libraries position elements that way.
  res.set_header("Content-Security-Policy",
                 "default-src 'self'; script-src 'self'; connect-src 'self'; "
                 "img-src 'self' data: blob: http: https:; style-src 'self' 'unsafe-inline'; "
                 "frame-ancestors 'none'");
  res.set_header("X-Content-Type-Options", "nosniff");
  // Revalidated on every load: an upgraded server never runs with yesterday's page.
  res.set_header("Cache-Control", "no-cache");
  return true;
}

}  // namespace waverley::server::http
