// Output files are written under a temporary name beside their target and renamed into place,
// so a failure never leaves a partial file where the user asked for one (images, reports,
// probe folders).
#pragma once

#include <string>

namespace wc {

// A fresh name in the target's folder: ".<stem>.tmp<pid>-<serial><extension>" (the extension
// kept, so writers that choose a format by it, OpenImageIO's, still see it).
std::string staged_path(const std::string& path);

// Renames the staged file onto `path`; on failure removes it and throws
// wc::Error("<path>: cannot write file (<reason>)").
void rename_into_place(const std::string& staged, const std::string& path);

// Writes a text file through staged_path and rename_into_place. Throws wc::Error naming the path.
void write_text_file(const std::string& path, const std::string& text);

}  // namespace wc
