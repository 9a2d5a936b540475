#pragma once
// Parameter files as a list of fields: each key of the file (at the top, or
// in a section: "timing.hold_s") says how its value is read into a struct
// and how a value set by a program is checked, so that one list serves the
// file, the unknown-key message and the validation.

#include <vdr/yaml/yaml.hpp>

#include <algorithm>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace vdr::yaml {

template <typename T>
struct Field {
  std::string key;  // "name" at the top, or "section.name"
  // Reads the value at `path` (== key) into `out`; fails through the reader.
  std::function<void(const Reader& r, const YAML::Node& value, const std::string& path, T& out)>
      read;
  // Checks the field of a value that did not come from a file; empty: nothing to check.
  std::function<void(const Reader& r, const T& value)> check;
};

// A number whose field holds the file's value times `file_to_field` (e.g.
// degrees in the file, radians in the struct); range applies to the file's value.
template <typename T>
Field<T> number_field(std::string key, double T::*member, Range range, double file_to_field = 1.0) {
  const std::string name = key;
  return {std::move(key),
          [=](const Reader& r, const YAML::Node& value, const std::string& path, T& out) {
            out.*member = r.number(value, path, range) * file_to_field;
          },
          [=](const Reader& r, const T& value) {
            r.check_range(value.*member / file_to_field, range, name);
          }};
}

// The same within a physical range (of the file's value).
template <typename T>
Field<T> number_field(std::string key, double T::*member, Bounds bounds,
                      double file_to_field = 1.0) {
  const std::string name = key;
  return {std::move(key),
          [=](const Reader& r, const YAML::Node& value, const std::string& path, T& out) {
            out.*member = r.number(value, path, bounds) * file_to_field;
          },
          [=](const Reader& r, const T& value) {
            r.check_range(value.*member / file_to_field, bounds, name);
          }};
}

template <typename T>
Field<T> integer_field(std::string key, int T::*member) {
  return {std::move(key),
          [=](const Reader& r, const YAML::Node& value, const std::string& path, T& out) {
            out.*member = r.integer(value, path);
          },
          {}};
}

template <typename T>
Field<T> boolean_field(std::string key, bool T::*member) {
  return {std::move(key),
          [=](const Reader& r, const YAML::Node& value, const std::string& path, T& out) {
            out.*member = r.boolean(value, path);
          },
          {}};
}

// Reads `root`, nothing or a map of keys and sections, each section nothing
// or a map of keys; every key must be one of `fields`, each given at most
// once. Absent keys keep the value `out` has.
template <typename T>
void read_fields(const Reader& r, const YAML::Node& root, const std::vector<Field<T>>& fields,
                 T& out) {
  if (root.IsNull()) return;
  // The names allowed under `prefix` ("" or "section."), in the order of `fields`.
  const auto names_under = [&](std::string_view prefix) {
    std::vector<std::string_view> names;
    for (const Field<T>& f : fields) {
      std::string_view key = f.key;
      if (key.substr(0, prefix.size()) != prefix) continue;
      key.remove_prefix(prefix.size());
      key = key.substr(0, key.find('.'));
      if (std::find(names.begin(), names.end(), key) == names.end()) names.push_back(key);
    }
    return names;
  };
  const auto field_of = [&](const std::string& key) -> const Field<T>* {
    for (const Field<T>& f : fields) {
      if (f.key == key) return &f;
    }
    return nullptr;
  };
  const std::vector<std::string_view> top = names_under("");
  r.check_keys(root, "", top);
  for (const auto& entry : root) {
    const std::string key = entry.first.Scalar();
    if (const Field<T>* f = field_of(key)) {
      f->read(r, entry.second, key, out);
      continue;
    }
    const YAML::Node section = entry.second;
    if (section.IsNull()) continue;  // an empty section: nothing changes
    const std::string prefix = key + ".";
    r.check_keys(section, key, names_under(prefix));
    for (const auto& item : section) {
      const std::string path = prefix + item.first.Scalar();
      field_of(path)->read(r, item.second, path, out);
    }
  }
}

// Runs every field's check on `value`.
template <typename T>
void check_fields(const Reader& r, const std::vector<Field<T>>& fields, const T& value) {
  for (const Field<T>& f : fields) {
    if (f.check) f.check(r, value);
  }
}

// A parameter file's format: its fields, and E, the error type its problems
// are raised as. The three entry points every parameter library offers.
template <typename T, typename E>
class ParameterFile {
 public:
  // `fields` must outlive this.
  explicit ParameterFile(const std::vector<Field<T>>& fields) : fields_(fields) {}

  // Checks a value set by a program; problems name `source` and the key.
  void validate(const T& value, std::string_view source) const {
    check_fields(Reader(std::string{source}, &raise<E>), fields_, value);
  }

  // `base` (T's defaults unless given), the keys of `text` read over it, the
  // whole checked.
  T parse(std::string_view text, std::string_view source, T base = T{}) const {
    const Document document = parse_document(std::string{text}, std::string{source}, &raise<E>);
    read_fields(document.reader, document.root, fields_, base);
    check_fields(document.reader, fields_, base);
    return base;
  }

  T load(const std::string& path, T base = T{}) const {
    return parse(read_file(path, &raise<E>), path, std::move(base));
  }

 private:
  const std::vector<Field<T>>& fields_;
};

}  // namespace vdr::yaml
