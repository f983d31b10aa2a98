// Parameter names, parsing and validation of the wet-cloth material. One table holds every
// parameter's name, storage and documented range; set_wet_param and validate_wet_params both
// read it, so a range is written once.
//
// | parameter                      | kind    | range            |
// |--------------------------------|---------|------------------|
// | mask_frequency, anim_frequency | number  | (0, 1e4]         |
// | mask_octaves                   | integer | [1, 8]           |
// | mask_gain                      | number  | [0, 1]           |
// | drift                          | vec3    | [-1e4, 1e4] each |
// | f                              | number  | [0, 64]          |
// | dark_color                     | vec3    | [0, 1] each      |
// | beta, roughness_*, specular_*  | number  | [0, 1]           |
// | k_d, k_s                       | number  | [0, 10]          |
//
// Every value must also be finite. A refused value leaves the parameter unchanged.
#include "wetcloth/material/wet_params.h"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <system_error>

namespace wc {

namespace {

enum class Kind { kNumber, kInteger, kVec3 };

struct Field {
    std::string_view name;
    Kind kind;
    double lo;
    double hi;
    bool lo_open;  // (lo, hi] instead of [lo, hi]
    float WetParams::*number = nullptr;
    int WetParams::*integer = nullptr;
    glm::vec3 WetParams::*vec3 = nullptr;
};

constexpr Field number(std::string_view name, float WetParams::*member, double lo, double hi, bool lo_open = false) {
    return {name, Kind::kNumber, lo, hi, lo_open, member, nullptr, nullptr};
}
constexpr Field integer(std::string_view name, int WetParams::*member, double lo, double hi) {
    return {name, Kind::kInteger, lo, hi, false, nullptr, member, nullptr};
}
constexpr Field vec3(std::string_view name, glm::vec3 WetParams::*member, double lo, double hi) {
    return {name, Kind::kVec3, lo, hi, false, nullptr, nullptr, member};
}

// In the order of glTF material.extras.wet_cloth (shared/bench/drape.gltf), without "time".
constexpr double kMaxDrift = 1.0e4;
const std::array<Field, 14> kFields = {{
    number("mask_frequency", &WetParams::mask_frequency, 0.0, kMaxFrequency, true),
    integer("mask_octaves", &WetParams::mask_octaves, 1, kMaxMaskOctaves),
    number("mask_gain", &WetParams::mask_gain, 0.0, 1.0),
    number("anim_frequency", &WetParams::anim_frequency, 0.0, kMaxFrequency, true),
    vec3("drift", &WetParams::drift, -kMaxDrift, kMaxDrift),
    number("f", &WetParams::f, 0.0, 64.0),
    vec3("dark_color", &WetParams::dark_color, 0.0, 1.0),
    number("beta", &WetParams::beta, 0.0, 1.0),
    number("roughness_dry", &WetParams::roughness_dry, 0.0, 1.0),
    number("roughness_wet", &WetParams::roughness_wet, 0.0, 1.0),
    number("specular_dry", &WetParams::specular_dry, 0.0, 1.0),
    number("specular_wet", &WetParams::specular_wet, 0.0, 1.0),
    number("k_d", &WetParams::k_d, 0.0, 10.0),
    number("k_s", &WetParams::k_s, 0.0, 10.0),
}};

bool in_range(const Field& field, double x) {
    if (!std::isfinite(x)) return false;
    if (field.lo_open ? !(x > field.lo) : !(x >= field.lo)) return false;
    if (!(x <= field.hi)) return false;
    return field.kind != Kind::kInteger || x == std::floor(x);
}

std::string format_number(double x) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.9g", x);
    return buffer;
}

std::string format_float(float x) {
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);
    return std::string(buffer, result.ptr);
}

std::string problem(const Field& field, const std::string& got) {
    const char* what = field.kind == Kind::kInteger ? "an integer"
                       : field.kind == Kind::kVec3  ? "3 comma-separated numbers, each"
                                                    : "a number";
    std::string message(field.name);
    message.append(": expected ").append(what).append(" in ").append(field.lo_open ? "(" : "[");
    message.append(format_number(field.lo)).append(", ").append(format_number(field.hi));
    message.append("], got ").append(got);
    return message;
}

const Field* find_field(std::string_view name) {
    for (const Field& field : kFields)
        if (field.name == name) return &field;
    return nullptr;
}

std::string_view trim(std::string_view s) {
    const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
    while (!s.empty() && space(s.front())) s.remove_prefix(1);
    while (!s.empty() && space(s.back())) s.remove_suffix(1);
    return s;
}

// One decimal number, nothing after it; surrounding blanks are allowed. NaN, infinity and
// values beyond float's range are refused.
std::optional<float> parse_component(std::string_view text) {
    text = trim(text);
    if (text.empty()) return std::nullopt;
    double x = 0.0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), x, std::chars_format::general);
    if (error != std::errc() || end != text.data() + text.size()) return std::nullopt;
    if (!(std::fabs(x) <= std::numeric_limits<float>::max())) return std::nullopt;
    return static_cast<float>(x);
}

}  // namespace

const std::vector<std::string_view>& wet_param_names() {
    static const std::vector<std::string_view> names = [] {
        std::vector<std::string_view> list;
        list.reserve(std::size(kFields));
        for (const Field& field : kFields) list.push_back(field.name);
        return list;
    }();
    return names;
}

std::string set_wet_param(WetParams& params, std::string_view name, std::string_view value) {
    const Field* field = find_field(name);
    if (!field) {
        std::string message = "unknown wet_cloth parameter '";
        message.append(name).append("' (known:");
        for (const Field& f : kFields) message.append(" ").append(f.name);
        return message.append(")");
    }
    std::string got = "'";
    got.append(value).append("'");
    const size_t arity = field->kind == Kind::kVec3 ? 3 : 1;
    float parsed[3] = {0.0f, 0.0f, 0.0f};
    std::string_view rest = value;
    for (size_t c = 0; c < arity; ++c) {
        const size_t comma = c + 1 < arity ? rest.find(',') : std::string_view::npos;
        if (c + 1 < arity && comma == std::string_view::npos) return problem(*field, got);
        const std::optional<float> x = parse_component(rest.substr(0, comma));
        if (!x || !in_range(*field, *x)) return problem(*field, got);
        parsed[c] = *x;
        rest = comma == std::string_view::npos ? std::string_view() : rest.substr(comma + 1);
    }
    switch (field->kind) {
        case Kind::kNumber: params.*(field->number) = parsed[0]; break;
        case Kind::kInteger: params.*(field->integer) = static_cast<int>(parsed[0]); break;
        case Kind::kVec3: params.*(field->vec3) = glm::vec3(parsed[0], parsed[1], parsed[2]); break;
    }
    return "";
}

std::string validate_wet_params(const WetParams& params) {
    for (const Field& field : kFields) {
        switch (field.kind) {
            case Kind::kNumber: {
                const float x = params.*(field.number);
                if (!in_range(field, x)) return problem(field, format_float(x));
                break;
            }
            case Kind::kInteger: {
                const int x = params.*(field.integer);
                if (!in_range(field, x)) return problem(field, std::to_string(x));
                break;
            }
            case Kind::kVec3: {
                const glm::vec3 x = params.*(field.vec3);
                if (!in_range(field, x.x) || !in_range(field, x.y) || !in_range(field, x.z)) {
                    std::string got = "(";
                    got.append(format_float(x.x)).append(", ").append(format_float(x.y));
                    got.append(", ").append(format_float(x.z)).append(")");
                    return problem(field, got);
                }
                break;
            }
        }
    }
    return "";
}

}  // namespace wc
