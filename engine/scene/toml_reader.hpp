// Reads one TOML table of a scene against the declarations of its keys (key_spec.hpp): each
// key's type, finiteness and range, its default when absent, and at the end that the table
// held no key that is not declared. A mistake does not stop the reading: it is recorded in
// the shared SceneErrors (file:line, the dotted key, the value and what is allowed) and the
// read returns the default, so that one pass reports every mistake, as a compiler does.
// Every value read, given or defaulted, is written into the resolved table, from which
// scene.resolved.toml is printed.
#pragma once

#include <toml++/toml.h>

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/error.hpp"
#include "engine/scene/key_spec.hpp"

namespace iksph {

// A scene's mistakes, in the order found; raise() throws them as one InputError whose
// message has one line each.
class SceneErrors {
 public:
  void add(std::string message) { messages_.push_back(std::move(message)); }
  std::size_t size() const { return messages_.size(); }
  bool empty() const { return messages_.empty(); }
  const std::vector<std::string>& messages() const { return messages_; }
  void raise_if_any() const;

 private:
  std::vector<std::string> messages_;
};

class TomlReader {
 public:
  // `resolved` receives the values read; `errors` the mistakes.
  TomlReader(const toml::table& table, std::string path, std::string file, SceneErrors& errors,
             toml::table& resolved);
  // A reader whose reads are not recorded (an absent optional table).
  TomlReader(const toml::table& table, std::string path, std::string file, SceneErrors& errors);

  bool has(std::string_view key) const { return table_.contains(key); }
  bool has(const KeySpec& k) const { return has(k.name); }
  std::vector<std::string> keys() const;  // the keys the table holds, in its order

  double number(const KeySpec& k) const;
  long integer(const KeySpec& k) const;
  bool boolean(const KeySpec& k) const;
  std::string string(const KeySpec& k) const;  // string or choice
  std::vector<double> vector(const KeySpec& k, int size) const;
  std::vector<std::string> strings(const KeySpec& k) const;
  std::vector<std::vector<double>> points(const KeySpec& k, int size) const;
  // A box { lower, upper } with upper above lower in every component.
  std::pair<std::vector<double>, std::vector<double>> box(const KeySpec& k, int size) const;
  // An inline or header table: absent, an empty one (whose defaults the caller reads).
  TomlReader table(const KeySpec& k) const;
  std::vector<TomlReader> tables(const KeySpec& k) const;  // an array of tables

  // Records every key of the table that none of the groups declares.
  void reject_unknown_keys(std::initializer_list<KeySpecs> declared) const;
  // Records a mistake at the key (its line, its value) or at the table.
  void fail(std::string_view key, const std::string& message) const;
  void fail_here(const std::string& message) const;

  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }
  SceneErrors& errors() const { return errors_; }

 private:
  // The key's node, or its default, or null (recorded when required).
  const toml::node* lookup(const KeySpec& k) const;
  void record(const KeySpec& k, const toml::node& value) const;
  void check_range(const KeySpec& k, double value) const;
  std::string where(const toml::node* node) const;
  std::string dotted(std::string_view key) const;

  const toml::table& table_;
  std::string path_;
  std::string file_;
  SceneErrors& errors_;
  toml::table* resolved_;
  std::shared_ptr<toml::table> unrecorded_;  // where an absent optional table's reads go
  // Defaults parsed from their TOML text, kept alive while the reader lives.
  mutable std::vector<std::shared_ptr<toml::table>> defaults_;
};

}  // namespace iksph
