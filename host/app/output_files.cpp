// Outputs checked first and written all or nothing (app/output_files.h).
#include "app/output_files.h"

#include <unistd.h>

#include <fstream>
#include <system_error>

#include "core/error.h"
#include "core/interrupt.h"
#include "image/image_io.h"

namespace phongcl {
namespace fs = std::filesystem;

void check_output_path(const std::string& option, const fs::path& file) {
  const auto fail = [&](const std::string& why) { throw InputError(option + " " + file.string() + ": " + why); };
  if (file.filename().empty() || file.filename() == "." || file.filename() == "..") fail("names a folder, not a file");
  std::error_code ec;
  if (fs::is_directory(file, ec)) fail("is a folder, not a file");
  const fs::path dir = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  if (!fs::exists(dir, ec)) fail("the folder " + dir.string() + " does not exist");
  if (!fs::is_directory(dir, ec)) fail(dir.string() + " is not a folder");
  // The temporary is created in the same folder and renamed over the name: both need write access to the folder.
  if (::access(dir.c_str(), W_OK | X_OK) != 0) fail("the folder " + dir.string() + " is not writable");
}

OutputFiles::~OutputFiles() {
  if (committed_) return;
  for (const Entry& e : entries_) {
    std::error_code ec;
    if (e.staged) fs::remove(e.tmp, ec);
  }
}

void OutputFiles::add(const std::string& option, const fs::path& file, bool image) {
  if (file.empty()) return;
  check_output_path(option, file);
  if (image) check_image_format(file);
  for (const Entry& e : entries_) {
    std::error_code ec;
    if (e.file == file || fs::weakly_canonical(e.file, ec) == fs::weakly_canonical(file, ec))
      throw UsageError(option + " " + file.string() + ": the same file as " + e.option);
  }
  Entry e;
  e.option = option;
  e.file = file;
  e.image = image;
  // The real extension stays last, so OIIO would choose the same writer for the temporary.
  e.tmp =
      file.parent_path() / (file.stem().string() + ".tmp-" + std::to_string(::getpid()) + file.extension().string());
  entries_.push_back(std::move(e));
}

void OutputFiles::add_image(const std::string& option, const fs::path& file) {
  add(option, file, true);
}
void OutputFiles::add_text(const std::string& option, const fs::path& file) {
  add(option, file, false);
}

OutputFiles::Entry& OutputFiles::find(const fs::path& file) {
  for (Entry& e : entries_)
    if (e.file == file) return e;
  fail_invariant("registered", __FILE__, __LINE__, "output " + file.string() + " was not registered");
}

void OutputFiles::stage_image(const fs::path& file, const Image& image) {
  Entry& e = find(file);
  PHONGCL_CHECK(e.image, "stage_image on a text output");
  e.staged = true;  // write_image_as removes the temporary itself when it fails
  write_image_as(image, e.tmp, e.file);
}

void OutputFiles::stage_text(const fs::path& file, const std::string& text) {
  Entry& e = find(file);
  PHONGCL_CHECK(!e.image, "stage_text on an image output");
  e.staged = true;
  std::ofstream out(e.tmp, std::ios::binary);
  if (!out || !(out << text) || !out.flush()) throw InputError(e.option + " " + e.file.string() + ": cannot write");
}

void OutputFiles::commit() {
  throw_if_interrupted();
  for (const Entry& e : entries_) PHONGCL_CHECK(e.staged, "output " + e.file.string() + " was never written");
  for (const Entry& e : entries_) {
    std::error_code ec;
    fs::rename(e.tmp, e.file, ec);
    if (ec) throw InputError(e.option + " " + e.file.string() + ": cannot write: " + ec.message());
  }
  committed_ = true;
}

}  // namespace phongcl
