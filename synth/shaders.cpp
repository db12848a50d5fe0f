// SPDX-License-Identifier: MIT
#include "synth/shaders.h"

namespace gazebank::synth::shaders {

#define GB_GLSL_COMMON                                                                             \
  "#version 330 core\n"                                                                            \
  "uniform vec3 uCamPos;       // world (cm, frame U)\n"                                           \
  "uniform vec4 uMask;         // a > 0: flat label colour (segmentation renders)\n"               \
  "uniform vec3 uLightDir;     // towards the light\n"                                             \
  "uniform vec3 uLightColor;   // colour x intensity\n"                                            \
  "uniform sampler2DShadow uShadowMap;\n"                                                          \
  "uniform int uShadowTaps;    // 0 = no shadows\n"                                                \
  "uniform float uShadowTexel;\n"                                                                  \
  "uniform sampler2D uEnv;     // equirectangular, mip-mapped\n"                                   \
  "uniform float uEnvRotation; // radians about +y\n"                                              \
  "uniform float uEnvScale;    // tint x 2 x exposure\n"                                           \
  "uniform float uEnvMaxLod;\n"                                                                    \
  "uniform vec3 uSH[9];        // ambient irradiance / pi, scaled\n"                               \
  "const float PI = 3.14159265;\n"                                                                 \
  "const float kWorldPerMetre = 100.0; // synth/unity_frame.h\n"                                   \
  "vec3 rotY(vec3 d, float a) { float c = cos(a), s = sin(a);\n"                                   \
  "  return vec3(c * d.x + s * d.z, d.y, -s * d.x + c * d.z); }\n"                                 \
  "vec3 envLookup(vec3 d, float lod) { d = normalize(rotY(d, uEnvRotation));\n"                    \
  "  vec2 uv = vec2(0.5 + atan(d.x, d.z) / (2.0 * PI), 0.5 + asin(clamp(d.y, -1.0, 1.0)) / PI);\n" \
  "  return textureLod(uEnv, uv, lod).rgb * uEnvScale; }\n"                                        \
  "vec3 ambientSH(vec3 n) { n = normalize(rotY(n, uEnvRotation));\n"                               \
  "  return uSH[0] + uSH[1] * n.y + uSH[2] * n.z + uSH[3] * n.x + uSH[4] * n.x * n.y\n"            \
  "    + uSH[5] * n.y * n.z + uSH[6] * (3.0 * n.z * n.z - 1.0) + uSH[7] * n.x * n.z\n"             \
  "    + uSH[8] * (n.x * n.x - n.y * n.y); }\n"                                                    \
  "#ifndef GB_SHADOWS\n"                                                                           \
  "float shadowAt(vec4 sp) { return 1.0; }\n"                                                      \
  "#else\n"                                                                                        \
  "float shadowAt(vec4 sp) { if (uShadowTaps == 0) return 1.0;\n"                                  \
  "  vec3 p = sp.xyz / sp.w * 0.5 + 0.5;\n"                                                        \
  "  if (p.x < 0.0 || p.x > 1.0 || p.y < 0.0 || p.y > 1.0) return 1.0;\n"                          \
  "  if (uShadowTaps == 1) return texture(uShadowMap, p);\n"                                       \
  "  float o = 0.75 * uShadowTexel; float s = 0.0;\n"                                              \
  "  s += texture(uShadowMap, p + vec3(-o, -o, 0)); s += texture(uShadowMap, p + vec3(o, -o, "     \
  "0));\n"                                                                                         \
  "  s += texture(uShadowMap, p + vec3(-o, o, 0)); s += texture(uShadowMap, p + vec3(o, o, 0));\n" \
  "  return 0.25 * s; }\n"                                                                         \
  "#endif\n"                                                                                       \
  "float ggxD(float nh, float a) { float a2 = a * a; float d = nh * nh * (a2 - 1.0) + 1.0;\n"      \
  "  return a2 / (PI * d * d + 1e-7); }\n"                                                         \
  "vec3 perturb(vec3 N, vec3 p, vec2 uv, vec3 tn) {\n"                                             \
  "  vec3 dp1 = dFdx(p), dp2 = dFdy(p); vec2 du1 = dFdx(uv), du2 = dFdy(uv);\n"                    \
  "  vec3 dp2p = cross(dp2, N), dp1p = cross(N, dp1);\n"                                           \
  "  vec3 T = dp2p * du1.x + dp1p * du2.x, B = dp2p * du1.y + dp1p * du2.y;\n"                     \
  "  float m = max(dot(T, T), dot(B, B)); if (m < 1e-20) return N;\n"                              \
  "  float inv = inversesqrt(m);\n"                                                                \
  "  return normalize(T * inv * tn.x + B * inv * tn.y + N * tn.z); }\n"

const char* const kMeshVertex = R"(#version 330 core
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec2 aUv;
uniform mat4 uViewProj;
uniform mat4 uLightViewProj;
uniform float uNormalBias;
out vec3 vPos;
out vec3 vNormal;
out vec2 vUv;
out vec4 vShadowPos;
void main() {
  vPos = aPos;
  vNormal = aNormal;
  vUv = aUv;
  vShadowPos = uLightViewProj * vec4(aPos + uNormalBias * normalize(aNormal + vec3(1e-9)), 1.0);
  gl_Position = uViewProj * vec4(aPos, 1.0);
}
)";

const char* const kDepthVertex = R"(#version 330 core
layout(location = 0) in vec3 aPos;
uniform mat4 uLightViewProj;
void main() { gl_Position = uLightViewProj * vec4(aPos, 1.0); }
)";

const char* const kDepthFragment = R"(#version 330 core
void main() {}
)";

const char* const kSkinFragment = GB_GLSL_COMMON R"(
in vec3 vPos; in vec3 vNormal; in vec2 vUv; in vec4 vShadowPos;
uniform sampler2D uColor, uColorDown, uBump, uDetail, uMargin, uLut;
uniform float uLookDown;     // w = clamp01(theta / 30)^2
uniform vec3 uCaruncleColor;
out vec4 fragColor;
void main() {
  vec3 Ng = normalize(vNormal);
  vec3 V = normalize(uCamPos - vPos);
  if (dot(Ng, V) < 0.0) Ng = -Ng;
#ifdef GB_LOOK_DOWN
  vec3 albedo = mix(texture(uColor, vUv).rgb, texture(uColorDown, vUv).rgb, uLookDown);
#else
  vec3 albedo = texture(uColor, vUv).rgb;  // uLookDown is 0: mix() would return this exactly
#endif
  float M = texture(uMargin, vUv).r;
  albedo = mix(albedo, uCaruncleColor, M);
  vec3 tb = texture(uBump, vUv).xyz * 2.0 - 1.0;
  vec3 td = texture(uDetail, vUv * 3.0).xyz * 2.0 - 1.0;
  vec3 N = perturb(Ng, vPos, vUv, normalize(tb + (1.0 - M) * td));
  float s = mix(0.3, 0.6, M);
  float g = mix(0.4, 0.5, M);
  vec3 L = normalize(uLightDir);
  vec3 H = normalize(L + V);
  float curvature = 0.2 * length(fwidth(Ng)) / max(length(fwidth(vPos)), 1e-6);
  float nlBlur = dot(Ng, L);
  float NL = max(0.0, nlBlur), NV = max(1e-4, dot(N, V)), NH = max(0.0, dot(N, H));
  float a = (1.0 - g) * (1.0 - g);
  float D = ggxD(NH, a);
  float G = 1.0 / ((NV + sqrt((NV - NV * a) * NV + a)) * (NL + sqrt((NL - NL * a) * NL + a)) + 1e-6);
  float F = s + (1.0 - s) * exp2(-8.65617 * NH);
  vec3 lut = texture(uLut, vec2(0.5 * nlBlur + 0.5,
                                clamp(curvature * dot(vec3(0.22, 0.707, 0.071), uLightColor), 0.0, 1.0))).rgb;
  float shadow = shadowAt(vShadowPos);
  vec3 diffuseAlbedo = albedo * (1.0 - s);
  vec3 color = diffuseAlbedo * uLightColor * lut * shadow + D * G * F * uLightColor * NL * shadow;
  color += diffuseAlbedo * ambientSH(Ng);
  // The original computed this indirect specular term and then dropped it (SPEC.md section 7);
  // it is added here.
#ifdef GB_INDIRECT_SPECULAR
  float fr = s + (1.0 - s) * pow(1.0 - NV, 5.0);
  color += 0.25 * fr * envLookup(reflect(-V, N), uEnvMaxLod * sqrt(a)) * (1.0 - a);
#endif
  fragColor = uMask.a > 0.0 ? vec4(uMask.rgb, 1.0) : vec4(color, 1.0);
}
)";

const char* const kEyeballFragment = GB_GLSL_COMMON R"(
in vec3 vPos; in vec3 vNormal; in vec2 vUv; in vec4 vShadowPos;
uniform sampler2D uIris, uGloss, uEyeBump;
uniform mat3 uEyeRotation;   // eyeball local -> world
uniform float uRefractiveIndex;
uniform float uPupil;        // rho: > 0 dilates
uniform float uIrisPlane;    // world units in front of the centre
out vec4 fragColor;
void main() {
  vec3 Ng = normalize(vNormal);
  vec3 F = uEyeRotation[2];
  // Refraction through the cornea (paper eq. 1-2): offset the iris look-up along the refracted
  // ray by the height above the iris plane.
  float h = clamp(dot(vPos - uIrisPlane * F, F), 0.0, 1.0);
  vec3 V = normalize(uCamPos - vPos);
  vec3 r = refract(-V, Ng, 1.0 / uRefractiveIndex);
  vec3 offsetWorld = (h / max(dot(F, -r), 1e-3)) * r;
  vec3 off = clamp(transpose(uEyeRotation) * offsetWorld / kWorldPerMetre, vec3(-0.006), vec3(0.006));
  vec2 uv1 = vUv + 24.0 * vec2(-off.x, off.y);
  vec2 uv2 = uv1 + 3.0 * uPupil * h * (vec2(0.5) - uv1);
  vec3 albedo = 0.85 * texture(uIris, uv2).rgb;
  float smoothness = clamp(1.2 * texture(uGloss, uv2).r, 0.0, 1.0);
  vec3 N = perturb(Ng, vPos, vUv, texture(uEyeBump, vUv).xyz * 2.0 - 1.0);
  vec3 L = normalize(uLightDir);
  vec3 H = normalize(L + V);
  float NL = max(0.0, dot(N, L)), NV = max(1e-4, dot(N, V)), NH = max(0.0, dot(N, H));
  float a = max((1.0 - smoothness) * (1.0 - smoothness), 0.002);
  const float f0 = 0.22;  // Unity's dielectric reflectance in gamma space
  float k = a / 2.0;
  float vis = 1.0 / ((NL * (1.0 - k) + k) * (NV * (1.0 - k) + k) + 1e-6) * 0.25;
  float fr = f0 + (1.0 - f0) * pow(1.0 - max(dot(L, H), 0.0), 5.0);
  float shadow = shadowAt(vShadowPos);
  vec3 diffuse = albedo * (1.0 - f0);
  vec3 color = diffuse * (uLightColor * NL * shadow + ambientSH(N));
  color += ggxD(NH, a) * vis * fr * NL * uLightColor * shadow * PI;
  // The wet eye reflects its environment.
  float grazing = clamp(smoothness + (1.0 - f0), 0.0, 1.0);
  float fe = mix(f0, grazing, pow(1.0 - NV, 5.0));
  color += fe * envLookup(reflect(-V, N), uEnvMaxLod * sqrt(a)) / (1.0 + a * a);
  fragColor = uMask.a > 0.0 ? vec4(uMask.rgb, 1.0) : vec4(color, 1.0);
}
)";

const char* const kWetnessFragment = GB_GLSL_COMMON R"(
in vec3 vPos; in vec3 vNormal; in vec2 vUv; in vec4 vShadowPos;
out vec4 fragColor;
void main() {
  // Unity's Standard shader, premultiplied transparency with alpha 0 and smoothness 0: only the
  // specular terms are added and what lies behind is darkened by the reflectance (0.22).
  vec3 N = normalize(vNormal);
  vec3 V = normalize(uCamPos - vPos);
  if (dot(N, V) < 0.0) N = -N;
  vec3 L = normalize(uLightDir);
  vec3 H = normalize(L + V);
  float NL = max(0.0, dot(N, L)), NV = max(1e-4, dot(N, V)), NH = max(0.0, dot(N, H));
  const float f0 = 0.22;
  float a = 1.0;
  float vis = 0.25 / ((NL * 0.5 + 0.5) * (NV * 0.5 + 0.5));
  vec3 spec = ggxD(NH, a) * vis * f0 * NL * uLightColor * PI * shadowAt(vShadowPos);
  spec += f0 * envLookup(reflect(-V, N), uEnvMaxLod) * 0.5;
  fragColor = vec4(spec, f0);
}
)";

const char* const kLashFragment = GB_GLSL_COMMON R"(
in vec3 vPos; in vec3 vNormal; in vec2 vUv; in vec4 vShadowPos;
uniform sampler2D uLash;
out vec4 fragColor;
void main() {
  // Strands are a few texels wide: bias towards finer mips and sharpen alpha so that minified
  // lashes keep their coverage instead of fading to nothing.
  vec4 t = texture(uLash, vUv, -1.5);
  t.a = smoothstep(0.0, 0.45, t.a);
  if (t.a < 0.02) discard;
  vec3 N = normalize(vNormal);
  vec3 V = normalize(uCamPos - vPos);
  if (dot(N, V) < 0.0) N = -N;
  float NL = max(0.0, dot(N, normalize(uLightDir)));
  vec3 color = t.rgb * 0.78 * (uLightColor * NL + ambientSH(N));
  fragColor = vec4(color, t.a);
}
)";

#undef GB_GLSL_COMMON

}  // namespace gazebank::synth::shaders
