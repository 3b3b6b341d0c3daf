#include "json_file.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace instinct::report {

std::string readTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot be read (missing?)");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

json readJsonFile(const std::string& path) {
  const std::string text = readTextFile(path);
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(path + ": not valid JSON: " + e.what());
  }
}

void writeTextFile(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) throw InputError(path + ": cannot be written");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw InputError(path + ": cannot be written");
}

void Field::fail(const std::string& what) const {
  throw InputError(file_ + ": " + (path_.empty() ? std::string("the top level") : "field '" + path_ + "'") + ": " +
                   what);
}

Field Field::operator[](const char* key) const {
  const std::string sub = path_.empty() ? key : path_ + "." + key;
  if (!j_->is_object()) fail("expected an object with '" + std::string(key) + "'");
  if (!j_->contains(key)) Field(*j_, file_, sub).fail("missing");
  return Field((*j_)[key], file_, sub);
}

Field Field::at(size_t i) const {
  if (!j_->is_array()) fail("expected an array");
  if (i >= j_->size()) fail("has no element " + std::to_string(i));
  return Field((*j_)[i], file_, path_ + "[" + std::to_string(i) + "]");
}

size_t Field::size() const {
  if (!j_->is_array()) fail("expected an array");
  return j_->size();
}

double Field::number() const {
  if (!j_->is_number()) fail("expected a number, got " + j_->dump());
  return j_->get<double>();
}

int64_t Field::integer() const {
  const double x = number();
  if (std::floor(x) != x) fail("expected a whole number, got " + j_->dump());
  return static_cast<int64_t>(x);
}

std::string Field::string() const {
  if (!j_->is_string()) fail("expected a string, got " + j_->dump());
  return j_->get<std::string>();
}

bool Field::boolean() const {
  if (!j_->is_boolean()) fail("expected true or false, got " + j_->dump());
  return j_->get<bool>();
}

}  // namespace instinct::report
