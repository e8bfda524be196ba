// Shared pieces of the strict mesh readers (mesh/mesh_text.h): opening checks, messages naming the file and line or
// byte, strict number parsing, line and token splitting, the shared face rule.
#include "mesh/mesh_text.h"

#include <algorithm>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <system_error>

#include "core/error.h"

namespace phongcl::mesh_text {

void check_readable(const std::filesystem::path& file) {
  const auto fail_file = [&](const char* why) { throw InputError(file.string() + ": cannot open the mesh: " + why); };
  std::error_code ec;
  const auto st = std::filesystem::status(file, ec);
  if (ec || !std::filesystem::exists(st)) fail_file("no such file");
  if (std::filesystem::is_directory(st)) fail_file("it is a folder");
  std::ifstream in(file, std::ios::binary);
  if (!in) fail_file("not readable");
}

std::string lower_extension(const std::filesystem::path& file) {
  std::string s = file.extension().string();
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

void fail(const Source& src, const std::string& what) {
  throw InputError(src.name.string() + ": " + what);
}
void fail_line(const Source& src, std::size_t line, const std::string& what) {
  throw InputError(src.name.string() + ": line " + std::to_string(line) + ": " + what);
}
void fail_byte(const Source& src, std::size_t byte, const std::string& what) {
  throw InputError(src.name.string() + ": byte " + std::to_string(byte) + ": " + what);
}

std::string quoted(std::string_view s) {
  std::string out = "'";
  for (const char c : s.substr(0, 40)) out += (c >= 0x20 && c < 0x7f) ? c : '?';
  return out + (s.size() > 40 ? "...'" : "'");
}

bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

namespace {

// from_chars accepts "inf", "nan" and "infinity"; a number here starts with a digit or a '.' after its sign.
bool looks_decimal(std::string_view s) {
  if (!s.empty() && (s.front() == '-')) s.remove_prefix(1);
  return !s.empty() && ((s.front() >= '0' && s.front() <= '9') || s.front() == '.');
}

}  // namespace

bool parse_float(std::string_view s, float& out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);  // strtof and istream accept a '+', from_chars does not
  if (!looks_decimal(s)) return false;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  if (ptr != s.data() + s.size()) return false;
  if (ec == std::errc::result_out_of_range) {
    // Overflow is an error; underflow is what strtof makes of it (a subnormal or a signed zero). from_chars has
    // matched the whole token, so it is a well-formed decimal: strtod on a copy tells which of the two it is.
    if (s.size() > 400) return false;
    const std::string copy(s);
    const double d = std::strtod(copy.c_str(), nullptr);
    if (!(std::fabs(d) < 1.0)) return false;
    out = std::strtof(copy.c_str(), nullptr);
    return std::isfinite(out);
  }
  return ec == std::errc() && std::isfinite(out);
}

bool parse_double(std::string_view s, double& out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (!looks_decimal(s)) return false;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && ptr == s.data() + s.size() && std::isfinite(out);
}

bool parse_integer(std::string_view s, long long& out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && ptr == s.data() + s.size();
}

bool Lines::next() {
  if (pos_ > text_.size()) return false;  // a text ending in '\n' has an empty last line
  std::size_t end = text_.find('\n', pos_);
  if (end == std::string_view::npos) end = text_.size();
  cur_ = text_.substr(pos_, end - pos_);
  if (!cur_.empty() && cur_.back() == '\r') cur_.remove_suffix(1);
  pos_ = end + 1;
  ++line_;
  tokens_.clear();
  split_ = false;
  return true;
}

const std::vector<std::string_view>& Lines::tokens(char comment) {
  if (split_ && split_comment_ == comment) return tokens_;
  split_ = true;
  split_comment_ = comment;
  tokens_.clear();
  std::string_view l = cur_;
  if (comment != 0) {
    if (const auto c = l.find(comment); c != std::string_view::npos) l = l.substr(0, c);
  }
  std::size_t i = 0;
  while (i < l.size()) {
    while (i < l.size() && is_blank(l[i])) ++i;
    const std::size_t start = i;
    while (i < l.size() && !is_blank(l[i])) ++i;
    if (i > start) tokens_.push_back(l.substr(start, i - start));
  }
  return tokens_;
}

bool append_face(TriMesh& mesh, const std::vector<std::uint32_t>& face) {
  if (face.size() < 3) return false;
  if (face.size() <= 16) {
    for (std::size_t a = 0; a < face.size(); ++a)
      for (std::size_t b = a + 1; b < face.size(); ++b)
        if (face[a] == face[b]) return false;
  } else {  // a long face: sorted, not quadratic (a crafted file may list millions of vertices in one face)
    std::vector<std::uint32_t> sorted = face;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) return false;
  }
  for (std::size_t k = 1; k + 1 < face.size(); ++k) mesh.triangles.push_back({face[0], face[k], face[k + 1]});
  return true;
}

}  // namespace phongcl::mesh_text
