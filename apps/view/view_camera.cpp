// The view's orbit camera (apps/view/view_camera.h).
#include "apps/view/view_camera.h"

#include "engine/core/error.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace wc::app {

void OrbitCamera::reset(const Scene& scene, float aspect) {
    start_ = scene.camera.present ? scene.camera : frame_scene_bounds(scene, aspect);
    const Bounds b = scene.world_bounds();
    centre_ = b.empty() ? glm::vec3(0.0f) : 0.5f * (b.min + b.max);
    const glm::vec3 centre = centre_;
    radius_ = b.empty() ? 1.0f : std::max(0.5f * glm::length(b.max - b.min), 1e-3f);
    const glm::vec3 eye(start_.world[3]);
    const glm::vec3 forward = -glm::normalize(glm::vec3(start_.world[2]));
    // The pivot: the point of the view axis nearest the scene's centre (the centre itself for
    // the framed default view), at least a hundredth of the scene's size ahead.
    const float depth = std::max(glm::dot(centre - eye, forward), 0.01f * radius_);
    orbit_.pivot = eye + forward * depth;
    orbit_.distance = depth;
    const glm::vec3 back = -forward;
    orbit_.yaw = glm::degrees(std::atan2(back.x, back.z));
    orbit_.pitch = glm::degrees(std::asin(std::clamp(back.y, -1.0f, 1.0f)));
    moved_ = false;
}

void OrbitCamera::set(const Orbit& o) {
    orbit_ = o;
    orbit_.pitch = std::clamp(o.pitch, -kMaxPitchDegrees, kMaxPitchDegrees);
    moved_ = true;
}

void OrbitCamera::rotate(float yaw_degrees, float pitch_degrees) {
    orbit_.yaw = std::remainder(orbit_.yaw + yaw_degrees, 360.0f);
    orbit_.pitch = std::clamp(orbit_.pitch + pitch_degrees, -kMaxPitchDegrees, kMaxPitchDegrees);
    moved_ = true;
}

void OrbitCamera::pan(float dx, float dy, int height) {
    const Camera c = camera();
    const glm::vec3 right(c.world[0]), up(c.world[1]);
    const float units_per_pixel = 2.0f * orbit_.distance * std::tan(0.5f * c.yfov) / float(std::max(height, 1));
    orbit_.pivot += (-dx * glm::normalize(right) + dy * glm::normalize(up)) * units_per_pixel;
    moved_ = true;
}

void OrbitCamera::zoom(float notches) {
    orbit_.distance = std::max(orbit_.distance * std::pow(kZoomPerNotch, notches), 1e-4f * radius_);
    moved_ = true;
}

Camera OrbitCamera::camera() const {
    if (!moved_) return start_;
    Camera c = start_;
    const float yaw = glm::radians(orbit_.yaw), pitch = glm::radians(orbit_.pitch);
    const glm::vec3 back(std::cos(pitch) * std::sin(yaw), std::sin(pitch), std::cos(pitch) * std::cos(yaw));
    const glm::vec3 eye = orbit_.pivot + orbit_.distance * back;
    c.present = true;
    c.world = glm::inverse(glm::lookAt(eye, orbit_.pivot, glm::vec3(0.0f, 1.0f, 0.0f)));
    // Near and far planes around the scene's bounding sphere as seen from the new eye, as the
    // framed default view sets them (a file camera's own planes would clip a moved camera).
    const float to_centre = glm::length(eye - centre_);
    c.znear = std::max(0.5f * (to_centre - radius_), 1e-3f * orbit_.distance);
    c.zfar = to_centre + 2.0f * radius_;
    return c;
}

Orbit parse_orbit(const std::string& text) {
    Orbit o;
    char extra = 0;
    if (std::sscanf(text.c_str(), "%f,%f,%f,%f,%f,%f%c", &o.yaw, &o.pitch, &o.distance, &o.pivot.x, &o.pivot.y,
                    &o.pivot.z, &extra) != 6)
        fail("--orbit " + text + ": expected YAW,PITCH,DISTANCE,X,Y,Z (degrees, scene units)");
    for (float v : {o.yaw, o.pitch, o.distance, o.pivot.x, o.pivot.y, o.pivot.z})
        if (!std::isfinite(v)) fail("--orbit " + text + ": every number must be finite");
    if (!(o.distance > 0.0f)) fail("--orbit " + text + ": DISTANCE must be > 0");
    return o;
}

std::string format_orbit(const Orbit& o) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", double(o.yaw), double(o.pitch), double(o.distance),
                  double(o.pivot.x), double(o.pivot.y), double(o.pivot.z));
    return buf;
}

}  // namespace wc::app
