// The glTF loader's accessors section: an accessor checked against the attribute that reads it
// and against its bufferView and buffer, then read as floats or unsigned integers.
#include "engine/gltf/loader_internal.h"

namespace wc::gltf {

namespace {

const char* component_name(int type) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: return "BYTE";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return "UNSIGNED_BYTE";
        case TINYGLTF_COMPONENT_TYPE_SHORT: return "SHORT";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return "UNSIGNED_SHORT";
        case TINYGLTF_COMPONENT_TYPE_INT: return "INT";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return "UNSIGNED_INT";
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return "FLOAT";
        default: return "unknown component type";
    }
}

const char* type_name(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR: return "SCALAR";
        case TINYGLTF_TYPE_VEC2: return "VEC2";
        case TINYGLTF_TYPE_VEC3: return "VEC3";
        case TINYGLTF_TYPE_VEC4: return "VEC4";
        case TINYGLTF_TYPE_MAT2: return "MAT2";
        case TINYGLTF_TYPE_MAT3: return "MAT3";
        case TINYGLTF_TYPE_MAT4: return "MAT4";
        default: return "unknown type";
    }
}

}  // namespace

// The accessor as `what` uses it: its type and component type as `rule` accepts, at most `limit`
// elements, every byte inside its bufferView and buffer (glTF 2.0, accessors).
Accessor Loader::accessor(int index, const std::string& what, const AttributeRule& rule, uint64_t limit) const {
    if (index < 0 || static_cast<size_t>(index) >= model_.accessors.size()) {
        fail(what + " refers to accessor " + std::to_string(index) + ", which does not exist");
    }
    const tinygltf::Accessor& a = model_.accessors[static_cast<size_t>(index)];
    const std::string name = "accessor " + std::to_string(index) + " (" + what + ")";
    if (a.sparse.isSparse) fail(name + " is sparse, which is not supported");
    if (a.count == 0) fail(name + " has count 0");
    if (a.count > limit)
        fail(name + " declares " + std::to_string(a.count) + " elements, over the limit of " + std::to_string(limit));
    if (a.type != rule.type) fail(name + " has type " + type_name(a.type) + ", expected " + type_name(rule.type));
    const bool as_float = std::find(rule.float_like.begin(), rule.float_like.end(), a.componentType) !=
                          rule.float_like.end();
    const bool as_uint = std::find(rule.integer_like.begin(), rule.integer_like.end(), a.componentType) !=
                         rule.integer_like.end();
    if (!as_float && !as_uint)
        fail(name + " has component type " + component_name(a.componentType) + ", which is not accepted here");
    if (as_float && a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT && !a.normalized) {
        fail(name + " has " + component_name(a.componentType) + " components that are not normalized");
    }
    Accessor out;
    out.count = a.count;
    out.component = a.componentType;
    out.components = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
    out.normalized = a.normalized;
    if (a.bufferView < 0) return out;  // glTF: no bufferView means zeros
    if (static_cast<size_t>(a.bufferView) >= model_.bufferViews.size()) {
        fail(name + " refers to bufferView " + std::to_string(a.bufferView) + ", which does not exist");
    }
    const tinygltf::BufferView& view = model_.bufferViews[static_cast<size_t>(a.bufferView)];
    if (view.buffer < 0 || static_cast<size_t>(view.buffer) >= model_.buffers.size()) {
        fail("bufferView " + std::to_string(a.bufferView) + " refers to a buffer that does not exist");
    }
    const tinygltf::Buffer& buffer = model_.buffers[static_cast<size_t>(view.buffer)];
    const uint64_t have = buffer.data.size();
    if (view.byteOffset > have || view.byteLength > have - view.byteOffset) {
        fail("bufferView " + std::to_string(a.bufferView) + " lies outside buffer " + std::to_string(view.buffer) +
             " (" + std::to_string(have) + " bytes loaded)");
    }
    const uint64_t element =
        uint64_t(tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(a.componentType))) * out.components;
    const uint64_t stride = view.byteStride ? view.byteStride : element;
    if (view.byteStride && (view.byteStride < element || view.byteStride > 252)) {
        fail(name + " has byteStride " + std::to_string(view.byteStride) + " for elements of " +
             std::to_string(element) + " bytes");
    }
    // count <= 2^27 and stride <= 252, so this cannot overflow.
    const uint64_t need = (a.count - 1) * stride + element;
    if (a.byteOffset > view.byteLength || need > view.byteLength - a.byteOffset) {
        fail(name + " reads past the end of bufferView " + std::to_string(a.bufferView) + " (needs " +
             std::to_string(a.byteOffset + need) + " bytes, the view has " + std::to_string(view.byteLength) + ")");
    }
    out.data = buffer.data.data() + view.byteOffset + a.byteOffset;
    out.stride = static_cast<size_t>(stride);
    return out;
}

// Each element as N floats, normalized integers mapped to [0, 1] or [-1, 1].
template <int N>
std::vector<glm::vec<N, float>> Loader::read_floats(const Accessor& a) {
    std::vector<glm::vec<N, float>> out(a.count, glm::vec<N, float>(0.0f));
    if (!a.data) return out;
    const size_t size = static_cast<size_t>(tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(a.component)));
    for (size_t i = 0; i < a.count; ++i) {
        const unsigned char* p = a.data + i * a.stride;
        for (int k = 0; k < N; ++k) out[i][k] = component_as_float(p + k * size, a.component, a.normalized);
    }
    return out;
}

std::vector<glm::uvec4> Loader::read_uvec4(const Accessor& a) {
    std::vector<glm::uvec4> out(a.count, glm::uvec4(0));
    if (!a.data) return out;
    const size_t size = static_cast<size_t>(tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(a.component)));
    for (size_t i = 0; i < a.count; ++i) {
        const unsigned char* p = a.data + i * a.stride;
        for (int k = 0; k < 4; ++k) out[i][k] = component_as_uint(p + k * size, a.component);
    }
    return out;
}

// Running totals over the whole scene against kMaxVertices and kMaxIndices.
void Loader::count_vertices(uint64_t n) {
    total_vertices_ += n;
    if (total_vertices_ > kMaxVertices)
        fail("the scene has more than " + std::to_string(kMaxVertices) + " vertices in total");
}

void Loader::count_indices(uint64_t n) {
    total_indices_ += n;
    if (total_indices_ > kMaxIndices)
        fail("the scene has more than " + std::to_string(kMaxIndices) + " indices in total");
}

template std::vector<glm::vec<1, float>> Loader::read_floats<1>(const Accessor& a);
template std::vector<glm::vec<2, float>> Loader::read_floats<2>(const Accessor& a);
template std::vector<glm::vec<3, float>> Loader::read_floats<3>(const Accessor& a);
template std::vector<glm::vec<4, float>> Loader::read_floats<4>(const Accessor& a);

}  // namespace wc::gltf
