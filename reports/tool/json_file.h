// Reading the report's JSON inputs (budgets, figures, bench output) so that
// every error names the file and the field, as the gate's user must fix it.
#pragma once
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace instinct::report {

using json = nlohmann::ordered_json;

// What every bad input becomes: "FILE: field 'a.b[2].c': expected a number".
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The whole file parsed; InputError when it is missing or not JSON.
json readJsonFile(const std::string& path);
// Text written through a temporary file, so a reader never sees half of it.
void writeTextFile(const std::string& path, const std::string& text);
std::string readTextFile(const std::string& path);

// One value inside a parsed file, with the file's name and the value's path.
class Field {
 public:
  Field(const json& j, std::string file, std::string path = "") : j_(&j), file_(std::move(file)), path_(std::move(path)) {}

  bool has(const char* key) const { return j_->is_object() && j_->contains(key); }
  bool isNull() const { return j_->is_null(); }
  Field operator[](const char* key) const;  // a required member of an object
  Field at(size_t i) const;                 // an element of an array
  size_t size() const;                      // of an array
  double number() const;
  int64_t integer() const;  // a whole number
  std::string string() const;
  bool boolean() const;
  const json& raw() const { return *j_; }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  [[noreturn]] void fail(const std::string& what) const;

 private:
  const json* j_;
  std::string file_, path_;
};

}  // namespace instinct::report
