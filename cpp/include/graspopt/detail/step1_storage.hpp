// graspopt internals: the inline capacity of step 1's per-pose storage
// (installed because graspopt/step1.hpp's FingerPose is sized by it).
#pragma once

namespace graspopt {
namespace detail {

/// Most links a finger may have in step 1. Its geometry is kept inline
/// with this capacity: a search keeps thousands of finger tracks, and each
/// heap block in them costs time to make and again to free
/// (docs/decisions.md, "Speed").
constexpr int kMaxStepLinks = 4;

}  // namespace detail
}  // namespace graspopt
