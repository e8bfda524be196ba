// The output files of one command (image, --stats JSON, CSV, heat map...), checked before any work starts and
// written all or nothing: each is written to a temporary name beside it ("<stem>.tmp-<pid><ext>") and only when all
// are written are they renamed to their names, so a failure, an interrupt or an unwritable --stats leaves none of
// them (README "Commands": exit codes). Messages name the user's path, never the temporary one.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "image/image.h"

namespace phongcl {

class OutputFiles {
 public:
  OutputFiles() = default;
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;
  ~OutputFiles();  // removes whatever was staged and not committed

  // Registers an output and checks it now: the folder exists and is writable, the path is not a folder, and for an
  // image OIIO can write its extension. `option` names it in messages ("-o", "--stats"). InputError otherwise.
  // An empty path registers nothing.
  void add_image(const std::string& option, const std::filesystem::path& file);
  void add_text(const std::string& option, const std::filesystem::path& file);

  // Writes the content of a registered output under its temporary name.
  void stage_image(const std::filesystem::path& file, const Image& image);
  void stage_text(const std::filesystem::path& file, const std::string& text);

  // Renames every staged temporary to its name (checking for an interrupt first). Everything registered must have
  // been staged.
  void commit();

 private:
  struct Entry {
    std::string option;
    std::filesystem::path file, tmp;
    bool image = false, staged = false;
  };
  Entry& find(const std::filesystem::path& file);
  void add(const std::string& option, const std::filesystem::path& file, bool image);
  std::vector<Entry> entries_;
  bool committed_ = false;
};

// The same checks as OutputFiles::add_text/add_image without registering (for outputs written by a library call).
void check_output_path(const std::string& option, const std::filesystem::path& file);

}  // namespace phongcl
