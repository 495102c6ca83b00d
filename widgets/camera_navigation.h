// The viewport's camera moves, as Blender and Maya make them by default:
// orbit about the target, pan the target and the eye together, dolly
// towards the target, and frame a box. Pure functions on the scene's
// camera; the camera tool (camera_tool.h) turns mouse deltas into their
// arguments. Moving the camera is not an undo step (as in Blender): the
// document applies these directly.
#pragma once

#include "math/aabb.h"
#include "scene/scene.h"

namespace hgrid::studio {

// Turns the eye about the target: `yaw` radians about the camera's up
// vector, `pitch` radians about its right vector, stopping short of the up
// vector so the view never flips.
Camera orbit(const Camera& camera, float yaw, float pitch);

// Moves eye and target together by (dx, dy) pixels of an image `height`
// pixels tall: the target's plane follows the mouse.
Camera pan(const Camera& camera, float dx, float dy, int height);

// Moves the eye towards the target by a factor per wheel step (positive:
// closer), never onto it.
Camera dolly(const Camera& camera, float steps);

// Looks at the box's centre from the current direction, from far enough that
// its bounding sphere fills the view.
Camera frameBox(const Camera& camera, const Aabb& box);

}  // namespace hgrid::studio
