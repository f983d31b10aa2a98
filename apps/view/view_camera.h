// The view's orbit camera: yaw and pitch of the eye around a pivot, its distance, and pans of
// the pivot in the view plane. It starts from the scene's camera (or the framed default view)
// and leaves the scene's camera untouched until the first move, so an unmoved view draws
// exactly what `wetcloth render` draws.
#pragma once

#include "engine/scene/scene.h"

#include <glm/vec3.hpp>

#include <string>

namespace wc::app {

inline constexpr float kOrbitDegreesPerPixel = 0.25f;  // left drag
inline constexpr float kOrbitDegreesPerKey = 5.0f;     // arrow keys
inline constexpr float kZoomPerNotch = 0.9f;           // distance x 0.9 per wheel notch towards the scene
inline constexpr float kMaxPitchDegrees = 89.0f;

struct Orbit {
    float yaw = 0.0f, pitch = 0.0f;  // degrees; yaw about +Y from +Z, pitch above the XZ plane
    float distance = 1.0f;
    glm::vec3 pivot{0.0f};
};

class OrbitCamera {
public:
    // The start camera: the scene's, else the framed default view at this aspect.
    void reset(const Scene& scene, float aspect);
    // Sets a moved orbit (from --orbit); fails on non-finite numbers or distance <= 0.
    void set(const Orbit& orbit);
    void rotate(float yaw_degrees, float pitch_degrees);
    // Moves the pivot by a drag of (dx, dy) pixels on a frame `height` pixels tall: the point
    // at the pivot's depth follows the cursor.
    void pan(float dx, float dy, int height);
    void zoom(float notches);  // positive: closer
    bool moved() const { return moved_; }
    const Orbit& orbit() const { return orbit_; }
    // The camera a frame is drawn with: the start camera while unmoved.
    Camera camera() const;

private:
    Camera start_;
    Orbit orbit_;
    glm::vec3 centre_{0.0f};  // the scene's bounding sphere, for the near and far planes
    float radius_ = 1.0f;
    bool moved_ = false;
};

// "YAW,PITCH,DISTANCE,X,Y,Z" (as the exit line prints it) -> an orbit; wc::Error naming --orbit.
Orbit parse_orbit(const std::string& text);
std::string format_orbit(const Orbit& orbit);

}  // namespace wc::app
