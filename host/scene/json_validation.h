// General validation of JSON values for the scene reader: each value carries its JSON path (RFC 6901 pointer), and
// typed readers check type and range (finite numbers, integers, vec3, colours, non-zero directions, one of a table
// of spellings, objects with a closed set of keys) and throw InputError "<file>: <path>: <what>". parse_json rejects
// invalid JSON (naming the byte, line and column) and duplicate keys. Nothing here knows the scene schema
// (scene/scene_reader.cpp does); the JSON types stay inside scene/: only the scene reader includes this header.
#pragma once
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <iterator>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "core/error.h"

namespace phongcl::json {

// ordered_json keeps the file's key order, so materials get their indices in the order they are written.
using Json = nlohmann::ordered_json;
using glm::dvec3;
namespace fs = std::filesystem;

// RFC 6901: "~" and "/" inside a key are escaped in a JSON pointer.
std::string escape_pointer_token(const std::string& key);
// A value's type and (shortened) text, for messages.
std::string describe(const Json& value);

// The source being read: its name for messages (label) and its folder for relative paths. Throws InputError
// "<label>: <path>: <what>".
class Context {
 public:
  Context(std::string label, fs::path base_dir) : label_(std::move(label)), base_dir_(std::move(base_dir)) {}
  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw InputError(label_ + ": " + (path.empty() ? "/" : path) + ": " + what);
  }
  [[noreturn]] void fail_file(const std::string& what) const { throw InputError(label_ + ": " + what); }
  const fs::path& base_dir() const { return base_dir_; }
  const std::string& label() const { return label_; }

 private:
  std::string label_;
  fs::path base_dir_;
};

class JsonObject;

// One JSON value and its path; the typed readers check type and range and fail with the path.
class JsonValue {
 public:
  JsonValue(const Context& ctx, const Json& json, std::string path) : ctx_(ctx), json_(json), path_(std::move(path)) {}

  const std::string& path() const { return path_; }
  [[noreturn]] void fail(const std::string& what) const { ctx_.fail(path_, what); }
  [[noreturn]] void expected(const std::string& what) const { fail("expected " + what + ", got " + describe(json_)); }

  bool boolean() const {
    if (!json_.is_boolean()) expected("a boolean");
    return json_.get<bool>();
  }

  std::string string() const {
    if (!json_.is_string()) expected("a string");
    return json_.get<std::string>();
  }

  // A finite number (JSON cannot spell NaN or infinity; overflowing literals are rejected by the parser).
  double number() const {
    if (!json_.is_number()) expected("a number");
    const double x = json_.get<double>();
    if (!std::isfinite(x)) expected("a finite number");
    return x;
  }

  // A number with lo <= x <= hi (inclusive flags say which ends are allowed).
  double number_in(double lo, bool lo_inclusive, double hi, bool hi_inclusive) const {
    const double x = number();
    const bool ok = (lo_inclusive ? x >= lo : x > lo) && (hi_inclusive ? x <= hi : x < hi);
    if (!ok) fail("expected a number " + bound(lo, lo_inclusive ? ">=" : ">") + " and " +
                  bound(hi, hi_inclusive ? "<=" : "<") + ", got " + json_.dump());
    return x;
  }

  double positive_number() const {
    const double x = number();
    if (!(x > 0.0)) fail("expected a number > 0, got " + json_.dump());
    return x;
  }

  // An integer in [lo, hi]. A JSON number written with a fraction or exponent (512.0, 5e2) is accepted when its
  // value is integral: JSON has one number type, and generators often print integers as floats.
  std::int64_t integer(std::int64_t lo, std::int64_t hi) const {
    const std::string range = "an integer " + std::to_string(lo) + " .. " + std::to_string(hi);
    if (json_.is_number_unsigned()) {
      const std::uint64_t u = json_.get<std::uint64_t>();
      if (u > static_cast<std::uint64_t>(hi) || static_cast<std::int64_t>(u) < lo) expected(range);
      return static_cast<std::int64_t>(u);
    }
    if (json_.is_number_integer()) {
      const std::int64_t i = json_.get<std::int64_t>();
      if (i < lo || i > hi) expected(range);
      return i;
    }
    if (json_.is_number_float()) {
      const double x = json_.get<double>();
      // Bounds up to 2^53 are exact doubles, so comparing in double is exact.
      if (!std::isfinite(x) || x != std::floor(x) || x < static_cast<double>(lo) || x > static_cast<double>(hi))
        expected(range);
      return static_cast<std::int64_t>(x);
    }
    expected(range);
  }

  dvec3 vec3() const {
    if (!json_.is_array() || json_.size() != 3) expected("an array of 3 numbers");
    dvec3 v;
    for (int i = 0; i < 3; ++i) v[i] = element(i).number();
    return v;
  }

  dvec3 colour() const {
    if (!json_.is_array() || json_.size() != 3) expected("a colour (an array of 3 non-negative numbers)");
    dvec3 v;
    for (int i = 0; i < 3; ++i) {
      const JsonValue e = element(i);
      v[i] = e.number();
      if (!(v[i] >= 0.0)) e.expected("a non-negative number");
    }
    return v;
  }

  // A vec3 whose length is positive and finite, so that normalising it gives a unit vector (no NaN later).
  dvec3 direction() const {
    const dvec3 v = vec3();
    const double len = glm::length(v);
    if (!(len > 0.0) || !std::isfinite(len)) fail("expected a non-zero vector, got " + json_.dump());
    return v;
  }

  // One of the spellings of a table (scene/spellings.h: entries with .name and .value).
  template <typename Table>
  auto choice(const Table& options) const -> decltype(std::begin(options)->value) {
    std::string list;
    for (const auto& option : options) list += std::string(list.empty() ? "" : ", ") + "\"" + option.name + "\"";
    if (!json_.is_string()) expected("one of " + list);
    const std::string s = json_.get<std::string>();
    for (const auto& option : options)
      if (s == option.name) return option.value;
    fail("expected one of " + list + ", got " + json_.dump());
  }

  // A path inside the scene, resolved against the scene file's folder. Existence is the mesh loader's business.
  fs::path file_path() const {
    const std::string s = string();
    if (s.empty()) fail("expected a non-empty path");
    return ctx_.base_dir() / fs::path(s);
  }

  // An object whose keys must all be in `allowed` (a key of another type or shape is unknown too).
  JsonObject object(std::initializer_list<const char*> allowed) const;

  std::vector<JsonValue> array() const {
    if (!json_.is_array()) expected("an array");
    std::vector<JsonValue> out;
    for (std::size_t i = 0; i < json_.size(); ++i) out.push_back(element(i));
    return out;
  }

  const Json& json() const { return json_; }
  const Context& context() const { return ctx_; }

 private:
  JsonValue element(std::size_t i) const { return JsonValue(ctx_, json_[i], path_ + "/" + std::to_string(i)); }
  static std::string bound(double x, const char* op) {
    std::ostringstream os;
    os << op << " " << x;
    return os.str();
  }

  const Context& ctx_;
  const Json& json_;
  std::string path_;
};

class JsonObject {
 public:
  JsonObject(const JsonValue& value, std::initializer_list<const char*> allowed) : value_(value) {
    if (!value.json().is_object()) value.expected("an object");
    for (const auto& item : value.json().items()) {
      bool known = false;
      for (const char* key : allowed) known = known || item.key() == key;
      if (!known) {
        std::string list;
        for (const char* key : allowed) list += std::string(list.empty() ? "" : ", ") + key;
        value.context().fail(child_path(item.key()), "unknown key (allowed here: " + list + ")");
      }
    }
  }

  bool has(const char* key) const { return value_.json().contains(key); }
  std::size_t size() const { return value_.json().size(); }
  const std::string& path() const { return value_.path(); }
  [[noreturn]] void fail(const std::string& what) const { value_.fail(what); }

  // A required key.
  JsonValue at(const char* key) const {
    if (!has(key)) value_.context().fail(child_path(key), "required key is missing");
    return JsonValue(value_.context(), value_.json()[key], child_path(key));
  }

  std::vector<std::pair<std::string, JsonValue>> items() const {
    std::vector<std::pair<std::string, JsonValue>> out;
    for (const auto& item : value_.json().items())
      out.emplace_back(item.key(), JsonValue(value_.context(), item.value(), child_path(item.key())));
    return out;
  }

  // Optional keys with their defaults (docs/FORMAT.md "Keys", column "default").
  bool boolean_or(const char* key, bool fallback) const { return has(key) ? at(key).boolean() : fallback; }
  dvec3 colour_or(const char* key, dvec3 fallback) const { return has(key) ? at(key).colour() : fallback; }
  dvec3 vec3_or(const char* key, dvec3 fallback) const { return has(key) ? at(key).vec3() : fallback; }

 private:
  std::string child_path(const std::string& key) const { return value_.path() + "/" + escape_pointer_token(key); }
  JsonValue value_;
};

inline JsonObject JsonValue::object(std::initializer_list<const char*> allowed) const {
  return JsonObject(*this, allowed);
}


// Parses JSON text, rejecting invalid JSON (the message names the byte, line and column) and duplicate keys (the
// message names the key's path): nlohmann would silently keep the last one, and a typo must never silently render
// something else.
Json parse_json(const std::string& text, const Context& ctx);

}  // namespace phongcl::json
