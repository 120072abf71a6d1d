// scenario::load: base chains (with cycle detection), overrides, effective TOML.
#include "netrec/scenario/effective_config.h"

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "netrec/config/toml_reader.h"

namespace netrec::scenario {
namespace {

namespace fs = std::filesystem;

constexpr int kMaxChain = 16;  // a longer chain is a mistake, not a design

std::string canonical_or_same(const std::string& p) {
  std::error_code ec;
  const fs::path c = fs::weakly_canonical(p, ec);
  return ec ? p : c.string();
}

std::string chain_text(const std::vector<std::string>& chain, const std::string& next) {
  std::string s;
  for (const auto& c : chain) s += c + " -> ";
  return s + next;
}

// The `[scenario] base` of `root` (resolved relative to `source`) and removes it; "" when none.
std::string take_base(toml::table& root, const std::string& source) {
  toml::table* sc = root["scenario"].as_table();
  if (sc == nullptr) {
    if (root.contains("scenario")) throw ConfigError(config::where(*root.get("scenario")) + "scenario: expected a table");
    return {};
  }
  const toml::node* b = sc->get("base");
  if (b == nullptr) return {};
  if (!b->is_string() || b->as_string()->get().empty()) {
    throw ConfigError(config::where(*b) + "scenario.base: expected a file name (a string)");
  }
  const fs::path rel(b->as_string()->get());
  const std::string base = (rel.is_absolute() ? rel : fs::path(source).parent_path() / rel).lexically_normal().string();
  sc->erase("base");
  if (sc->empty()) root.erase("scenario");
  return base;
}

// Merges the chain under `root` (already parsed from `source`).
void resolve_bases(toml::table& root, const std::string& source, std::vector<std::string>& chain) {
  std::vector<std::string> seen = {canonical_or_same(source)};
  std::string base = take_base(root, source);
  std::string from = source;
  std::vector<toml::table> layers;  // layers[0] = root's base, layers[1] = its base, ...
  while (!base.empty()) {
    const std::string canon = canonical_or_same(base);
    if (std::find(seen.begin(), seen.end(), canon) != seen.end()) {
      throw ConfigError(from + ": scenario.base: cycle " + chain_text(chain, base));
    }
    if (static_cast<int>(chain.size()) >= kMaxChain) {
      throw ConfigError(from + ": scenario.base: chain longer than " + std::to_string(kMaxChain) + " files");
    }
    if (!fs::exists(base)) throw ConfigError(from + ": scenario.base: " + base + ": no such file");
    seen.push_back(canon);
    chain.push_back(base);
    layers.push_back(config::parse_toml_file(base));
    from = base;
    base = take_base(layers.back(), from);
  }
  if (layers.empty()) return;
  // Bottom-most first: each layer over the one below, then the file asked for on top.
  toml::table merged = std::move(layers.back());
  for (std::size_t i = layers.size() - 1; i-- > 0;) merge_into(merged, std::move(layers[i]));
  merge_into(merged, std::move(root));
  root = std::move(merged);
}

Effective finish(toml::table root, const std::string& source, const std::vector<std::string>& overrides) {
  Effective e;
  e.path = source;
  if (!source.empty()) {
    e.chain.push_back(source);
    resolve_bases(root, source, e.chain);
  }
  for (const auto& ov : overrides) apply_override(root, ov);
  e.root = std::move(root);
  return e;
}

}  // namespace

void merge_into(toml::table& base, toml::table&& over) {
  for (auto&& [k, v] : over) {
    toml::node* b = base.get(k.str());
    if (b != nullptr && b->is_table() && v.is_table()) {
      merge_into(*b->as_table(), std::move(*v.as_table()));
    } else {
      base.insert_or_assign(k, std::move(v));
    }
  }
}

std::string to_toml(const toml::table& t) {
  // Basic one-line strings only, every control character escaped. toml++ writes a string holding a
  // newline as a multi-line literal '''...''', and TOML trims a newline right after the opening
  // quotes, so "\nx" read back as "x" (found by fuzz_scenario_override); without multi-line
  // strings it writes a one-line literal '...' with the raw newline in it, which is not TOML.
  constexpr auto kNoRawStrings = toml::format_flags::allow_multi_line_strings | toml::format_flags::allow_literal_strings;
  std::ostringstream os;
  os << toml::toml_formatter(t, toml::toml_formatter::default_flags & ~kNoRawStrings);
  return os.str() + "\n";
}

std::string Effective::to_toml() const { return scenario::to_toml(root); }

ConfigError Effective::locate(const ConfigError& e) const {
  const std::string m = e.what();
  for (const auto& f : chain)
    if (m.rfind(f + ":", 0) == 0) return e;
  if (path.empty() || m.rfind("--set ", 0) == 0 || m.rfind("line ", 0) == 0) return e;
  return ConfigError(path + ": " + m);
}

Effective load(const std::string& path, const std::vector<std::string>& overrides) {
  if (path.empty()) return finish(toml::table{}, "", overrides);
  return finish(config::parse_toml_file(path), path, overrides);
}

Effective load_text(const std::string& text, const std::string& source, const std::vector<std::string>& overrides) {
  return finish(config::parse_toml(text, source), source, overrides);
}

}  // namespace netrec::scenario
