// How a parameter struct declares its settings: once, beside its fields, for every way a
// setting comes in or goes out (config files, a scene's task sections, --set, schedules,
// live changes, the TUI's panel, --list-settings and docs/settings.md).
//
//   struct RewardParams {
//     double delta1 = 100.0;
//     template <class V> void for_each_field(V& v) { fields(*this, v); }
//     template <class V> void for_each_field(V& v) const { fields(*this, v); }
//    private:
//     template <class Self, class V> static void fields(Self& s, V& v) {
//       v.field("delta1", s.delta1).min(0.0).max(1e4).live().doc("weight of d_t (Eq. 2)");
//     }
//   };
//
// The struct's header needs no include for it: V is whoever visits (input::Settings binds
// the fields, the scene writer writes them), and v.field(name, field) returns that visitor's
// Declaration, whose setters below each return it again. A struct that gathers sections (one
// per concern) names them with v.section(name, params) and states rules between settings of
// different sections with v.rule({keys...}, check), where check() returns "" when the rule
// holds or what is expected otherwise; a struct's fields may state a rule between its own
// settings the same way, naming them without the section.
#pragma once

#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace fragaria::input {

enum class ValueType { Real, Integer, Boolean, Text };

// Everything a declaration says about one setting.
struct SettingInfo {
  std::string section;  // "reward"
  std::string name;     // "delta1", within the section
  std::string key;      // "reward.delta1"
  ValueType type = ValueType::Real;
  std::string label;  // short, for the TUI's panel; the name when not declared
  std::string unit;   // "m", "rad", "N", "s", "steps", ""
  std::string doc;    // one line
  // Range of a number: [min, max], each end open when *_open; no end: unbounded (an integer
  // is always within its type's range).
  std::optional<double> min, max;
  bool min_open = false, max_open = false;
  std::string max_reason;  // why max is where it is ("memory")
  bool whole = false;      // a real that holds a whole number (T in steps)
  std::vector<std::string> choices;  // text: the values allowed (empty: any text)
  bool live = false;                 // may change while a run trains
  // Applies only while the boolean setting `applies_if` (a key) is `applies_if_value`.
  std::string applies_if;
  bool applies_if_value = true;
  std::vector<std::string> variants;  // applies only to these variants (empty: to every one)
  bool set_by_variant = false;        // follows the variant (gfwn.enabled), not set by hand
  bool selects_variant = false;       // this text setting names the run's variant
};

// One setting given by hand, with where it came from: "--set", "--scene", "--grid", "the
// TUI", "FILE:LINE".
struct Assignment {
  std::string key, value, origin;
};

// What v.field(...) returns: setters for the declaration, each returning itself.
class Declaration {
 public:
  Declaration(SettingInfo& info, const void*& flag) : info_(&info), flag_(&flag) {}

  Declaration& label(std::string_view s) { info_->label = s; return *this; }
  Declaration& unit(std::string_view s) { info_->unit = s; return *this; }
  Declaration& doc(std::string_view s) { info_->doc = s; return *this; }
  Declaration& min(double v) { info_->min = v; info_->min_open = false; return *this; }
  // Strictly above v (a rate, a size).
  Declaration& above(double v) { info_->min = v; info_->min_open = true; return *this; }
  Declaration& max(double v) { info_->max = v; info_->max_open = false; return *this; }
  // The largest value this machine can hold, and why ("a wider layer would not fit in
  // memory").
  Declaration& max(double v, std::string_view reason) {
    max(v);
    info_->max_reason = reason;
    return *this;
  }
  Declaration& range(double lo, double hi) { return min(lo).max(hi); }
  Declaration& range(double lo, double hi, std::string_view reason) {
    return min(lo).max(hi, reason);
  }
  Declaration& whole() { info_->whole = true; return *this; }
  Declaration& one_of(std::initializer_list<const char*> values) {
    info_->choices.assign(values.begin(), values.end());
    return *this;
  }
  Declaration& one_of(const std::vector<std::string>& values) {
    info_->choices = values;
    return *this;
  }
  Declaration& live() { info_->live = true; return *this; }
  // Applies only while `flag` (another field of the same struct, or of one visited beside it)
  // is true, or with applies_unless, false.
  Declaration& applies_if(const bool& flag) {
    *flag_ = &flag;
    info_->applies_if_value = true;
    return *this;
  }
  Declaration& applies_unless(const bool& flag) {
    *flag_ = &flag;
    info_->applies_if_value = false;
    return *this;
  }
  Declaration& variants(std::initializer_list<const char*> names) {
    info_->variants.assign(names.begin(), names.end());
    return *this;
  }
  // Follows from the run's variant, not set by hand: a value given for it must agree.
  Declaration& set_by_variant() { info_->set_by_variant = true; return *this; }
  Declaration& selects_variant() { info_->selects_variant = true; return *this; }

 private:
  SettingInfo* info_;
  const void** flag_;
};

// What v.section(...) returns: declarations for every setting of the section.
class SectionDeclaration {
 public:
  explicit SectionDeclaration(std::vector<SettingInfo*> infos) : infos_(std::move(infos)) {}
  // The whole section applies only to these variants (a field's own list wins).
  SectionDeclaration& variants(std::initializer_list<const char*> names) {
    for (SettingInfo* i : infos_) {
      if (i->variants.empty()) i->variants.assign(names.begin(), names.end());
    }
    return *this;
  }

 private:
  std::vector<SettingInfo*> infos_;
};

// For a visitor that reads or writes values and needs none of the metadata: a declaration
// that goes nowhere.
class Scratch {
 public:
  Declaration declaration() {
    info_ = SettingInfo{};
    return Declaration(info_, flag_);
  }

 private:
  SettingInfo info_;
  const void* flag_ = nullptr;
};

// One setting as a run has it, for the TUI's panel and the watch mode: what its declaration
// says and the value now.
struct SettingState {
  std::string key, label, unit, doc;
  std::string range;           // "0 to 10000", "true or false", "one of none, gaussian, ou"
  std::string value;           // now, live changes included
  std::string default_value;   // the default for the run's variant ("" when not given)
  bool live = false;
  std::string not_applicable;  // "" when it applies to the run, else why not
  // The values it may take now when they are few (a whole number with at most 4096 possible
  // values, a boolean, text with choices): each one a live change would be accepted with.
  std::vector<std::string> choices;
};

// The range as a phrase: "0 to 10000 m", "at least 1", "above 0 and at most 1", "a whole
// number from 1 to 1e9"; "any number" when unbounded. Numbers in their shortest form.
std::string range_text(const SettingInfo& info);

}  // namespace fragaria::input
