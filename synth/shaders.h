// SPDX-License-Identifier: MIT
// GLSL 3.30 core sources of the renderer. Shading follows ../shared/unityeyes/SPEC.md sections 6-8
// (gamma-space lighting, as the original project). The count of texture fetches per pixel is what
// costs on llvmpipe; each shader states it.
#pragma once

namespace gazebank::synth::shaders {

extern const char* const kMeshVertex;   // position (world cm), normal, uv; shadow coordinates
extern const char* const kDepthVertex;  // shadow-map pass
extern const char* const kDepthFragment;
extern const char* const kSkinFragment;     // pre-integrated skin: 6 fetches + shadow + 1 env
extern const char* const kEyeballFragment;  // refracted iris: 3 fetches + shadow + 1 env
extern const char* const kWetnessFragment;  // specular-only tear film: 1 env
extern const char* const kLashFragment;     // alpha-blended lashes: 1 fetch

}  // namespace gazebank::synth::shaders
