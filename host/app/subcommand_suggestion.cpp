// "phongcl rendr": name the unknown word and suggest the nearest subcommand (app/commands.h).
#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "app/commands.h"

namespace phongcl {
namespace {

// Levenshtein distance (insertions, deletions, substitutions of one character each cost 1).
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

}  // namespace

// CLI11 reports a first word that names no subcommand as "A subcommand is required"; name the word instead, with
// the nearest subcommand when one is close (at most half its length away).
std::optional<std::string> unknown_subcommand_message(const CLI::App& app, const std::string& word) {
  std::string best;
  std::size_t best_d = std::string::npos;
  std::string names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    const std::string& name = sub->get_name();
    if (name == word) return std::nullopt;
    names += (names.empty() ? "" : ", ") + name;
    const std::size_t d = edit_distance(word, name);
    if (d < best_d) best_d = d, best = name;
  }
  std::string msg = "phongcl: unknown command '" + word + "'";
  if (best_d <= std::max<std::size_t>(1, best.size() / 2)) msg += "; did you mean '" + best + "'?";
  return msg + "\nCommands: " + names + " (phongcl --help, phongcl COMMAND --help)";
}

}  // namespace phongcl
