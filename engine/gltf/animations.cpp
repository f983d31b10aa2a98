// The glTF loader's animations section: each animation's samplers (key times strictly
// increasing and finite, key values finite, as many as the interpolation needs, rotations
// non-zero and unit) and its translation, rotation and scale channels (glTF 2.0, animations).
// Morph-target weights channels are skipped with a warning.
#include "engine/gltf/loader_internal.h"

namespace wc::gltf {

void Loader::load_animations() {
    for (size_t i = 0; i < model_.animations.size(); ++i) load_animation(i);
}

// One animation: its channels, and the samplers they use (each read once).
void Loader::load_animation(size_t index) {
    const tinygltf::Animation& a = model_.animations[index];
    const std::string where = "animation " + std::to_string(index);
    Animation out;
    out.name = a.name.empty() ? where : a.name;
    if (a.channels.empty()) fail(where + " has no channels");
    bool any = false;
    for (size_t c = 0; c < a.channels.size(); ++c) any = load_channel(a, c, out, where) || any;
    if (!any) out.start = out.end = 0.0;
    scene_.animations.push_back(std::move(out));
}

// Channel c: false when it is skipped (no target node, or a weights channel).
bool Loader::load_channel(const tinygltf::Animation& a, size_t c, Animation& out, const std::string& where) {
    const tinygltf::AnimationChannel& ch = a.channels[c];
    const std::string name = where + " channel " + std::to_string(c);
    if (ch.sampler < 0 || static_cast<size_t>(ch.sampler) >= a.samplers.size())
        fail(name + " refers to sampler " + std::to_string(ch.sampler) + ", which does not exist");
    if (ch.target_node < 0) return false;  // glTF: a channel without a node may be ignored
    if (static_cast<size_t>(ch.target_node) >= model_.nodes.size())
        fail(name + " targets node " + std::to_string(ch.target_node) + ", which does not exist");
    AnimationChannel out_channel;
    if (ch.target_path == "translation") {
        out_channel.path = AnimatedPath::Translation;
    } else if (ch.target_path == "rotation") {
        out_channel.path = AnimatedPath::Rotation;
    } else if (ch.target_path == "scale") {
        out_channel.path = AnimatedPath::Scale;
    } else if (ch.target_path == "weights") {
        warn("morph target weights channels are not applied; meshes keep their base shape");
        return false;
    } else {
        fail(name + " has target path " + quoted(ch.target_path) + " (expected translation, rotation, scale, weights)");
    }
    if (scene_.nodes[static_cast<size_t>(ch.target_node)].has_matrix)
        fail(name + " animates node " + std::to_string(ch.target_node) + ", which has a matrix (glTF: TRS only)");
    out_channel.node = ch.target_node;
    const std::string sampler_name = where + " sampler " + std::to_string(ch.sampler);
    out_channel.sampler = static_cast<int>(out.samplers.size());
    out.samplers.push_back(load_sampler(a.samplers[static_cast<size_t>(ch.sampler)], out_channel.path, sampler_name));
    const std::vector<float>& times = out.samplers.back().times;
    const bool first = out.channels.empty();
    out.start = first ? times.front() : std::min(out.start, double(times.front()));
    out.end = first ? times.back() : std::max(out.end, double(times.back()));
    out.channels.push_back(out_channel);
    return true;
}

// A sampler as `path` reads it: input float seconds, output VEC3 floats (translation, scale) or
// VEC4 floats or normalized integers (rotation), one key (three for CUBICSPLINE) per time.
AnimationSampler Loader::load_sampler(const tinygltf::AnimationSampler& s, AnimatedPath path,
                                      const std::string& where) {
    AnimationSampler out;
    if (s.interpolation.empty() || s.interpolation == "LINEAR") {
        out.interpolation = Interpolation::Linear;
    } else if (s.interpolation == "STEP") {
        out.interpolation = Interpolation::Step;
    } else if (s.interpolation == "CUBICSPLINE") {
        out.interpolation = Interpolation::CubicSpline;
    } else {
        fail(where + " has interpolation " + quoted(s.interpolation) + " (expected LINEAR, STEP or CUBICSPLINE)");
    }
    const Accessor in = accessor(s.input, where + " input", {TINYGLTF_TYPE_SCALAR, {TINYGLTF_COMPONENT_TYPE_FLOAT}, {}},
                                 kMaxAnimationKeys);
    const bool rotation = path == AnimatedPath::Rotation;
    const AttributeRule rule =
        rotation ? AttributeRule{TINYGLTF_TYPE_VEC4,
                                 {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE,
                                  TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_SHORT,
                                  TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
                                 {}}
                 : AttributeRule{TINYGLTF_TYPE_VEC3, {TINYGLTF_COMPONENT_TYPE_FLOAT}, {}};
    const Accessor values = accessor(s.output, where + " output", rule, kMaxAnimationKeys);
    const size_t per_time = out.interpolation == Interpolation::CubicSpline ? 3 : 1;
    if (values.count != in.count * per_time) {
        fail(where + " output has " + std::to_string(values.count) + " keys for " + std::to_string(in.count) +
             " times (" + (per_time == 3 ? "CUBICSPLINE needs 3 a time" : "one a time") + ")");
    }
    total_keys_ += values.count;
    if (total_keys_ > kMaxAnimationKeys)
        fail("the animations have more than " + std::to_string(kMaxAnimationKeys) + " keys in total");
    for (const glm::vec<1, float>& t : read_floats<1>(in)) out.times.push_back(t.x);
    out.components = rotation ? 4 : 3;
    if (rotation) {
        for (const glm::vec4& v : read_floats<4>(values)) out.values.insert(out.values.end(), {v.x, v.y, v.z, v.w});
    } else {
        for (const glm::vec3& v : read_floats<3>(values)) out.values.insert(out.values.end(), {v.x, v.y, v.z});
    }
    check_sampler_values(out, path, where);
    return out;
}

// Times finite and strictly increasing, values finite, rotation keys of length 1 (within 1%:
// exporters write float-rounded quaternions; the sampler normalizes what it interpolates).
void Loader::check_sampler_values(const AnimationSampler& out, AnimatedPath path, const std::string& where) const {
    for (size_t k = 0; k < out.times.size(); ++k) {
        if (!std::isfinite(out.times[k])) fail(where + " input time " + std::to_string(k) + " is not finite");
        if (k > 0 && !(out.times[k] > out.times[k - 1])) {
            fail(where + " input times are not strictly increasing (time " + std::to_string(k) + " = " +
                 std::to_string(out.times[k]) + " after " + std::to_string(out.times[k - 1]) + ")");
        }
    }
    for (size_t i = 0; i < out.values.size(); ++i)
        if (!std::isfinite(out.values[i]))
            fail(where + " output key " + std::to_string(i / size_t(out.components)) + " is not finite");
    if (path != AnimatedPath::Rotation) return;
    const bool cubic = out.interpolation == Interpolation::CubicSpline;
    for (size_t key = 0; key < out.values.size() / 4; ++key) {
        if (cubic && key % 3 != 1) continue;  // tangents need not be unit
        const float* q = &out.values[4 * key];
        const double len =
            std::sqrt(double(q[0]) * q[0] + double(q[1]) * q[1] + double(q[2]) * q[2] + double(q[3]) * q[3]);
        if (!(std::abs(len - 1.0) <= 0.01)) {
            fail(where + " rotation key " + std::to_string(cubic ? key / 3 : key) +
                 " is not a unit quaternion (length " + std::to_string(len) + ")");
        }
    }
}

}  // namespace wc::gltf
