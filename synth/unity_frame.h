// SPDX-License-Identifier: MIT
// The world frame the eye model lives in, as the original UnityEyes used it (unityeyes/SPEC.md):
// Unity's left-handed, y-up frame, in Unity world units of centimetres. The pack files (the .3ds
// meshes and the PCA model) store positions in metres along their own axes; FileToUnity turns
// them into frame U, and kWorldPerMetre turns metres into world units. Both the loader
// (model_pack.cpp) and the built-in pack's writer (builtin_pack*.cpp) use these, so a pack written
// by one reads back the same through the other. Header-only: the built-in pack library links
// nothing of synth/.
#pragma once

#include <glm/vec3.hpp>

namespace gazebank::synth {

inline constexpr double kWorldPerMetre = 100.0;  // Unity world units (cm) per metre

// Pack file axes to frame U: x_U = -x_file, y_U = z_file, z_U = -y_file.
inline glm::dvec3 FileToUnity(const glm::dvec3& p) { return {-p.x, p.z, -p.y}; }
// Its inverse, for writing packs.
inline glm::dvec3 UnityToFile(const glm::dvec3& u) { return {-u.x, -u.z, u.y}; }

}  // namespace gazebank::synth
