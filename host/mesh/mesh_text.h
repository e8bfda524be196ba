// Shared pieces of phongcl's strict mesh readers (docs/FORMAT.md "Objects"): the file's bytes and name, errors that
// name the file and the line or byte offset (InputError, exit code 3), number parsing that accepts only what the
// whole token spells as a finite number, lines split into whitespace tokens, and the face rules every reader shares
// (fan triangulation from the first vertex; faces OpenMesh's importer drops are dropped). Internal to host/mesh/.
#pragma once
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "mesh/tri_mesh.h"

namespace phongcl::mesh_text {

// What a reader reads: the whole file in memory and the name its messages use.
struct Source {
  std::string_view bytes;
  std::filesystem::path name;
};

[[noreturn]] void fail(const Source& src, const std::string& what);                         // "NAME: what"
[[noreturn]] void fail_line(const Source& src, std::size_t line, const std::string& what);  // "NAME: line N: what"
[[noreturn]] void fail_byte(const Source& src, std::size_t byte, const std::string& what);  // "NAME: byte N: what"

// A missing file, a folder or an unreadable file: InputError "FILE: cannot open the mesh: ..." (OpenMesh would
// return false without saying why).
void check_readable(const std::filesystem::path& file);
// The file's extension in lower case, with its dot (".off").
std::string lower_extension(const std::filesystem::path& file);

// At most 40 characters of s in single quotes, non-printable bytes as '?', for messages.
std::string quoted(std::string_view s);

// The whole token as a finite float, rounded from its decimal value once (as OpenMesh's `stream >> float` and
// strtof do). A leading '+' is accepted; hex, "inf", "nan", trailing characters and values beyond FLT_MAX are not.
// Values below the smallest float round to a subnormal or zero, as strtof gives them.
bool parse_float(std::string_view s, float& out);
// The whole token as a finite double (the OFF reader's coordinates, rounded to float by the caller).
bool parse_double(std::string_view s, double& out);
// The whole token as a decimal integer (optional sign).
bool parse_integer(std::string_view s, long long& out);

// Splits text into lines (LF, with a CR before it dropped) and each line into tokens separated by blanks.
class Lines {
 public:
  explicit Lines(std::string_view text, std::size_t first_line = 1) : text_(text), line_(first_line - 1) {}
  // Moves to the next line; false at the end of the text. The line keeps its number (1-based).
  bool next();
  std::string_view line() const { return cur_; }
  std::size_t number() const { return line_; }
  // The current line's tokens, with everything from `comment` on dropped when comment != 0.
  const std::vector<std::string_view>& tokens(char comment = 0);
  // Bytes of the text not yet consumed (after the current line).
  std::size_t offset() const { return pos_ < text_.size() ? pos_ : text_.size(); }

 private:
  std::string_view text_, cur_;
  std::size_t pos_ = 0, line_ = 0;
  std::vector<std::string_view> tokens_;
  bool split_ = false;  // tokens_ holds the current line's tokens for comment character split_comment_
  char split_comment_ = 0;
};

bool is_blank(char c);

// Appends the face's fan (v0, v1, v2), (v0, v2, v3), ... when the face has at least three vertices and no vertex
// twice (OpenMesh's importer drops such faces; so does every phongcl reader); returns whether it did.
bool append_face(TriMesh& mesh, const std::vector<std::uint32_t>& face);

// How many elements of at least `min_bytes` each fit in `bytes_left`: a header's count is checked against this
// before anything is reserved for it.
inline bool fits(std::uint64_t count, std::uint64_t min_bytes, std::uint64_t bytes_left) {
  return min_bytes == 0 || count <= bytes_left / min_bytes;
}

}  // namespace phongcl::mesh_text
