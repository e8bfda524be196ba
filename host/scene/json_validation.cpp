// General validation of JSON values (scene/json_validation.h): pointer escaping, messages, and parsing with the
// duplicate-key check.
#include "scene/json_validation.h"

#include <functional>
#include <set>

namespace phongcl::json {
namespace {

// The line and column (1-based) of a byte offset, for messages.
std::string line_column(const std::string& text, std::size_t offset) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') { ++line; column = 1; } else { ++column; }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

// nlohmann's messages start with "[json.exception.parse_error.101] ": drop that tag, keep the explanation.
std::string strip_json_tag(const std::string& what) {
  const std::size_t close = what.find("] ");
  return (what.rfind("[json.exception.", 0) == 0 && close != std::string::npos) ? what.substr(close + 2) : what;
}

// Rejects duplicate keys while parsing (nlohmann would silently keep the last one, and a typo must never silently
// render something else). Tracks the JSON pointer of the value being parsed for the message.
class DuplicateKeyCheck {
 public:
  explicit DuplicateKeyCheck(const Context& ctx) : ctx_(ctx) {}

  bool operator()(int /*depth*/, Json::parse_event_t event, Json& parsed) {
    using E = Json::parse_event_t;
    switch (event) {
      case E::object_start: frames_.push_back(Frame{true, {}, {}, 0}); break;
      case E::array_start: frames_.push_back(Frame{false, {}, {}, 0}); break;
      case E::key: {
        Frame& top = frames_.back();
        top.key = parsed.get<std::string>();
        if (!top.keys.insert(top.key).second) ctx_.fail(path(), "duplicate key");
        break;
      }
      case E::object_end:
      case E::array_end:
        frames_.pop_back();
        finished_value();
        break;
      case E::value: finished_value(); break;
    }
    return true;
  }

 private:
  struct Frame {
    bool object;
    std::set<std::string> keys;
    std::string key;    // object: the key of the value being parsed
    std::size_t index;  // array: the index of the value being parsed
  };
  void finished_value() {
    if (!frames_.empty() && !frames_.back().object) ++frames_.back().index;
  }
  std::string path() const {
    std::string p;
    for (const Frame& f : frames_) {
      p += '/';
      p += f.object ? escape_pointer_token(f.key) : std::to_string(f.index);
    }
    return p;
  }

  const Context& ctx_;
  std::vector<Frame> frames_;
};

}  // namespace

std::string escape_pointer_token(const std::string& key) {
  std::string out;
  for (char ch : key) {
    if (ch == '~') out += "~0";
    else if (ch == '/') out += "~1";
    else out += ch;
  }
  return out;
}

std::string describe(const Json& value) {
  std::string text = value.dump();
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return std::string(value.type_name()) + " " + text;
}

Json parse_json(const std::string& json_text, const Context& ctx) {
  Json root;
  try {
    DuplicateKeyCheck check(ctx);
    root = Json::parse(json_text, std::ref(check), /*allow_exceptions=*/true, /*ignore_comments=*/false);
  } catch (const Json::parse_error& e) {
    // nlohmann's own message already gives the line and column.
    ctx.fail_file("invalid JSON at byte " + std::to_string(e.byte) + ": " + strip_json_tag(e.what()));
  } catch (const Json::exception& e) {
    // e.g. a number literal too large for a double ("1e400"): name where that literal first occurs.
    std::string where;
    const std::string what = strip_json_tag(e.what());
    const std::size_t q0 = what.find('\''), q1 = what.rfind('\'');
    if (q0 != std::string::npos && q1 > q0 + 1) {
      const std::size_t at = json_text.find(what.substr(q0 + 1, q1 - q0 - 1));
      if (at != std::string::npos) where = " at byte " + std::to_string(at + 1) + " (" + line_column(json_text, at) + ")";
    }
    ctx.fail_file("invalid JSON" + where + ": " + what);
  }

  return root;
}

}  // namespace phongcl::json
