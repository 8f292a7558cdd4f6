// The numbers a scene gives the modules' keys, by their declarations: what a module reads of
// the scene without a field of its own in Scene or PhysicsParameters. The reader fills it
// from every numeric key of the [physics] tables; a key it holds no value for reads as its
// declared default. A new coefficient of a module is then its declaration and its use.
#pragma once

#include <cstdlib>
#include <map>
#include <string>

#include "engine/core/error.hpp"
#include "engine/core/types.hpp"
#include "engine/scene/key_spec.hpp"

namespace iksph {

class ModuleValues {
 public:
  Real get(const KeySpec& k) const {
    const auto it = values_.find(key_of(k));
    if (it != values_.end()) return it->second;
    if (k.required() || k.optional())
      throw InternalError("module key '" + key_of(k) + "' has no value and no default");
    return static_cast<Real>(std::strtod(std::string(k.fallback).c_str(), nullptr));
  }
  void set(const KeySpec& k, Real value) { values_[key_of(k)] = value; }
  bool operator==(const ModuleValues&) const = default;

 private:
  static std::string key_of(const KeySpec& k) {
    return std::string(k.table) + "." + std::string(k.name);
  }
  std::map<std::string, Real, std::less<>> values_;
};

}  // namespace iksph
