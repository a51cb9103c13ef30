#pragma once
#include <cstddef>
#include <span>
#include <string_view>

// The page's files, embedded in the binary at build time (cmake/embed_files.cmake generates the
// table): web/app/*, the npm vendor files under /vendor/, the clinician's guide and its
// screenshots under /help/. Nothing is read from disk at run time.

namespace legtune::server {

struct EmbeddedFile {
  std::string_view path;          ///< URL path, e.g. "/index.html", "/vendor/uPlot.min.css"
  std::string_view content_type;  ///< e.g. "text/html; charset=utf-8"
  std::span<const unsigned char> bytes;
};

/// Every embedded file (generated).
std::span<const EmbeddedFile> embedded_files();
/// The file served at a URL path ("/" is "/index.html"); nullptr when there is none.
const EmbeddedFile* find_embedded_file(std::string_view url_path);

}  // namespace legtune::server
