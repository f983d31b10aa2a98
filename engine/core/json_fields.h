// Fields of the project's own small JSON files (device profiles, probe folders). Every problem
// is one wc::Error line: "FILE: field 'NAME': PROBLEM".
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace wc {

[[noreturn]] void field_fail(const std::string& file, const std::string& field, const std::string& problem);

// object[field]; fails when object is not a JSON object or has no such field.
const nlohmann::json& require_field(const nlohmann::json& object, const std::string& file, const char* field);

// An integral number in lo..hi (2.0 counts; 2.5, NaN and strings do not).
int int_field(const nlohmann::json& object, const std::string& file, const char* field, int lo, int hi);

// A finite number > 0 and <= hi.
double positive_real_field(const nlohmann::json& object, const std::string& file, const char* field, double hi);

// A finite number within float's range (value is the field itself, e.g. an array element).
float finite_float(const nlohmann::json& value, const std::string& file, const std::string& field);

}  // namespace wc
