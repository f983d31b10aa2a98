#include "engine/core/json_fields.h"

#include "engine/core/error.h"

#include <cmath>
#include <limits>
#include <sstream>

namespace wc {

namespace {

// A value as the file spelled it, cut to fit a message.
std::string value_text(const nlohmann::json& v) {
    std::string s = v.dump();
    return s.size() > 40 ? s.substr(0, 40) + "..." : s;
}

}  // namespace

void field_fail(const std::string& file, const std::string& field, const std::string& problem) {
    fail(file + ": field '" + field + "': " + problem);
}

const nlohmann::json& require_field(const nlohmann::json& object, const std::string& file, const char* field) {
    if (!object.is_object()) fail(file + ": expected a JSON object holding field '" + field + "'");
    auto it = object.find(field);
    if (it == object.end()) field_fail(file, field, "missing");
    return *it;
}

int int_field(const nlohmann::json& object, const std::string& file, const char* field, int lo, int hi) {
    const nlohmann::json& v = require_field(object, file, field);
    const std::string range = "an integer " + std::to_string(lo) + ".." + std::to_string(hi);
    if (!v.is_number()) field_fail(file, field, "expected " + range + ", got " + value_text(v));
    const double d = v.get<double>();
    if (!std::isfinite(d) || d != std::floor(d) || d < lo || d > hi)
        field_fail(file, field, "expected " + range + ", got " + value_text(v));
    return int(d);
}

double positive_real_field(const nlohmann::json& object, const std::string& file, const char* field, double hi) {
    const nlohmann::json& v = require_field(object, file, field);
    std::ostringstream range;
    range << "a finite number > 0 and <= " << hi;
    if (!v.is_number()) field_fail(file, field, "expected " + range.str() + ", got " + value_text(v));
    const double d = v.get<double>();
    if (!std::isfinite(d) || !(d > 0.0) || d > hi)
        field_fail(file, field, "expected " + range.str() + ", got " + value_text(v));
    return d;
}

float finite_float(const nlohmann::json& value, const std::string& file, const std::string& field) {
    if (!value.is_number()) field_fail(file, field, "expected a number, got " + value_text(value));
    const double x = value.get<double>();
    if (!std::isfinite(x) || std::fabs(x) > double(std::numeric_limits<float>::max()))
        field_fail(file, field, "expected a finite number, got " + value_text(value));
    return float(x);
}

}  // namespace wc
