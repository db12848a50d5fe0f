// SPDX-License-Identifier: MIT
#include "synth/renderer.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat4x4.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/angles.h"
#include "core/geometry.h"
#include "core/log.h"
#include "synth/environment.h"
#include "synth/gl_resources.h"
#include "synth/shaders.h"
#include "synth/unity_frame.h"

namespace gazebank::synth {
namespace {

glm::mat4 ToMat4(const glm::dmat4& m) { return glm::mat4(m); }

}  // namespace

StatusOr<Preset> ParsePreset(const std::string& name) {
  if (name == "fast") return Preset::kFast;
  if (name == "balanced") return Preset::kBalanced;
  if (name == "full") return Preset::kFull;
  return Status::Error(fmt::format("'{}': expected fast, balanced or full", name));
}

const char* PresetName(Preset p) {
  switch (p) {
    case Preset::kFast:
      return "fast";
    case Preset::kBalanced:
      return "balanced";
    case Preset::kFull:
      return "full";
  }
  return "?";
}

RenderOptions RenderOptions::FromPreset(Preset preset) {
  RenderOptions o;
  switch (preset) {
    case Preset::kFast:
      o.msaa_samples = 1;
      o.shadow_map_size = 0;
      o.shadow_taps = 1;
      o.lashes = false;
      o.wetness = false;
      o.indirect_specular = false;
      o.max_texture_size = 512;
      break;
    case Preset::kBalanced:
      o.msaa_samples = 4;
      o.shadow_map_size = 1024;
      o.shadow_taps = 1;
      o.max_texture_size = 1024;
      break;
    case Preset::kFull:
      o.msaa_samples = 4;
      o.shadow_map_size = 2048;
      o.shadow_taps = 4;
      o.max_texture_size = 2048;
      break;
  }
  return o;
}

Status RenderOptions::Check() const {
  if (msaa_samples < 1 || msaa_samples > 16) return Status::Error("msaa samples must be in 1..16");
  if (shadow_map_size < 0 || shadow_map_size > 8192)
    return Status::Error("shadow map size must be in 0..8192");
  if (shadow_taps != 1 && shadow_taps != 4) return Status::Error("shadow taps must be 1 or 4");
  if (max_texture_size < 16) return Status::Error("max texture size must be at least 16");
  if (!(background >= 0 && background <= 1)) return Status::Error("background must be in [0, 1]");
  return Status::Ok();
}

namespace {

// Texture units. Each program's material textures take units 0..5 (named per program below); the
// environment and the shadow map, which every lit program samples, stay bound on 6 and 7.
enum TextureUnit : int {
  kUnitIris = 0,  // eyeball
  kUnitGloss = 1,
  kUnitEyeBump = 2,
  kUnitSkinColor = 0,  // skin
  kUnitSkinColorDown = 1,
  kUnitSkinBump = 2,
  kUnitSkinDetail = 3,
  kUnitMarginMask = 4,
  kUnitScatterLut = 5,
  kUnitLash = 0,  // lashes
  kUnitEnvironment = 6,
  kUnitShadowMap = 7,
};

void BindTexture(GLuint prog, const char* uniform, TextureUnit unit, GLuint tex) {
  glActiveTexture(GL_TEXTURE0 + unit);
  glBindTexture(GL_TEXTURE_2D, tex);
  glUniform1i(glGetUniformLocation(prog, uniform), unit);
}

}  // namespace

struct Renderer::Impl {
  const EyeModelPack* pack = nullptr;
  std::vector<Environment> envs;
  std::vector<GLuint> env_textures;
  // Program variants with the unused code compiled out (llvmpipe runs both sides of a branch on
  // a uniform): index [shadows] and, for the skin, [shadows][look-down albedo].
  std::array<std::array<GLuint, 2>, 2> skin_prog{};
  std::array<GLuint, 2> eye_prog{}, wet_prog{};
  GLuint lash_prog = 0, depth_prog = 0;
  GpuMesh region, eyeball, wetness, lash;
  std::vector<GLuint> iris_tex;
  std::array<GLuint, 4> lash_tex{};
  GLuint gloss_tex = 0, eye_bump_tex = 0, lut_tex = 0, detail_tex = 0, margin_tex = 0;
  struct Skin {
    GLuint color = 0, down = 0, bump = 0;
    glm::vec3 caruncle{0};
  };
  std::map<int, Skin> skins;
  GLuint neutral_env = 0;
  // Framebuffers.
  GLuint msaa_fbo = 0, msaa_color = 0, msaa_depth = 0, resolve_fbo = 0, resolve_color = 0;
  cv::Size fb_size{0, 0};
  GLuint shadow_fbo = 0, shadow_tex = 0;
  std::vector<glm::dvec2> eyeball_uvs;
  std::vector<std::array<uint32_t, 3>> lash_tris;
  std::vector<glm::dvec2> lash_uvs;

  StatusOr<Skin*> GetSkin(int index, int max_size) {
    auto it = skins.find(index);
    if (it != skins.end()) return &it->second;
    const SkinTextureSet& set = pack->skins[index];
    GB_ASSIGN_OR_RETURN(auto color, LoadImage(set.color, cv::IMREAD_COLOR, max_size));
    GB_ASSIGN_OR_RETURN(auto down, LoadImage(set.color_look_down, cv::IMREAD_COLOR, max_size));
    GB_ASSIGN_OR_RETURN(auto height, LoadImage(set.height, cv::IMREAD_GRAYSCALE, max_size));
    Skin s;
    s.color = UploadTexture(color, false, false);
    s.down = UploadTexture(down, false, false);
    s.bump = UploadTexture(NormalMapFromHeight(height, set.bumpiness), true, false);
    // The corner texel holds the average skin colour (SPEC.md 2.4); caruncle = lerp(it, pink, 0.4).
    const cv::Vec3b c = color.at<cv::Vec3b>(0, 0);
    const glm::vec3 avg(c[2] / 255.f, c[1] / 255.f, c[0] / 255.f);
    s.caruncle = glm::mix(avg, glm::vec3(172, 89, 89) / 255.f, 0.4f);
    return &skins.emplace(index, s).first->second;
  }

  // ---- Create's stages ----

  Status CompilePrograms(const RenderOptions& o) {
    auto compile = [](const char* fs, const std::vector<std::string>& defines,
                      const char* name) -> StatusOr<GLuint> {
      return Program(shaders::kMeshVertex, WithDefines(fs, defines).c_str(), name);
    };
    for (int shadows = 0; shadows < 2; ++shadows) {
      std::vector<std::string> d;
      if (shadows) d.push_back("GB_SHADOWS");
      for (int down = 0; down < 2; ++down) {
        std::vector<std::string> ds = d;
        if (down) ds.push_back("GB_LOOK_DOWN");
        if (o.indirect_specular) ds.push_back("GB_INDIRECT_SPECULAR");
        GB_ASSIGN_OR_RETURN(skin_prog[shadows][down], compile(shaders::kSkinFragment, ds, "skin"));
      }
      GB_ASSIGN_OR_RETURN(eye_prog[shadows], compile(shaders::kEyeballFragment, d, "eyeball"));
      GB_ASSIGN_OR_RETURN(wet_prog[shadows], compile(shaders::kWetnessFragment, d, "wetness"));
    }
    GB_ASSIGN_OR_RETURN(lash_prog, compile(shaders::kLashFragment, {}, "lashes"));
    GB_ASSIGN_OR_RETURN(depth_prog,
                        Program(shaders::kDepthVertex, shaders::kDepthFragment, "depth"));
    return Status::Ok();
  }

  // Index buffers of the meshes (positions come per render) and the lash strips' grid.
  void CreateMeshes() {
    region.Create(pack->eye_region_subdivision.triangles);
    eyeball.Create(pack->eyeball.triangles);
    wetness.Create(pack->wetness_subdivision.triangles);
    // Lash strips: our own 13 x 6 grid (the template's node layout of SPEC.md section 8, drawn
    // two-sided with culling off instead of duplicated vertices).
    for (int row = 0; row + 1 < LashStrip::kRows; ++row)
      for (int x = 0; x + 1 < LashStrip::kColumns; ++x) {
        const uint32_t a = row * LashStrip::kColumns + x, b = a + 1, c = a + LashStrip::kColumns,
                       d = c + 1;
        lash_tris.push_back({a, b, d});
        lash_tris.push_back({a, d, c});
      }
    for (int row = 0; row < LashStrip::kRows; ++row)
      for (int x = 0; x < LashStrip::kColumns; ++x)
        lash_uvs.push_back({1.0 - x / 12.0, (5 - row) / 10.0});  // no multiply-add to fuse
    lash.Create(lash_tris);
    eyeball_uvs = pack->eyeball.uvs;
  }

  // The pack's shared textures (skins are loaded on first use, GetSkin).
  Status UploadPackTextures(int tmax) {
    for (const IrisTexture& t : pack->irises) {
      GB_ASSIGN_OR_RETURN(auto img, LoadImage(t.path, cv::IMREAD_COLOR, tmax));
      iris_tex.push_back(UploadTexture(img, false, false));
    }
    GB_ASSIGN_OR_RETURN(auto gloss, LoadImage(pack->eyeball_gloss, cv::IMREAD_GRAYSCALE, tmax));
    gloss_tex = UploadTexture(gloss, false, false);
    GB_ASSIGN_OR_RETURN(auto eh, LoadImage(pack->eyeball_height, cv::IMREAD_GRAYSCALE, tmax));
    eye_bump_tex = UploadTexture(NormalMapFromHeight(eh, pack->eyeball_bumpiness), true, false);
    GB_ASSIGN_OR_RETURN(auto lut, LoadImage(pack->skin_scatter_lut, cv::IMREAD_COLOR, 256));
    lut_tex = UploadTexture(lut, false, true, false);
    GB_ASSIGN_OR_RETURN(auto detail,
                        LoadImage(pack->skin_detail_height, cv::IMREAD_GRAYSCALE, 512));
    detail_tex =
        UploadTexture(NormalMapFromHeight(detail, pack->skin_detail_bumpiness), true, false);
    GB_ASSIGN_OR_RETURN(auto margin,
                        LoadImage(pack->margin_mask, cv::IMREAD_GRAYSCALE, std::min(tmax, 512)));
    margin_tex = UploadTexture(margin, false, false);
    for (int i = 0; i < 4; ++i) {
      GB_ASSIGN_OR_RETURN(cv::Mat l, LoadImage(pack->lashes[i], cv::IMREAD_UNCHANGED, 0));
      if (l.channels() == 2) {  // grey + alpha PNG
        std::vector<cv::Mat> ga;
        cv::split(l, ga);
        cv::merge(std::vector<cv::Mat>{ga[0], ga[0], ga[0], ga[1]}, l);
      } else if (l.channels() == 1) {
        cv::cvtColor(l, l, cv::COLOR_GRAY2BGRA);
      } else if (l.channels() == 3) {
        cv::cvtColor(l, l, cv::COLOR_BGR2BGRA);
      }
      cv::resize(l, l, cv::Size(std::min(tmax, 1024), std::min(tmax, 1024)), 0, 0, cv::INTER_AREA);
      lash_tex[i] = UploadTexture(l, false, true);
    }
    return Status::Ok();
  }

  // The panoramas, and a neutral grey one for scenes that name none.
  void UploadEnvironments() {
    for (const Environment& e : envs)
      env_textures.push_back(UploadTexture(e.panorama, true, false));
    {
      cv::Mat grey(8, 16, CV_32FC3, cv::Scalar(0.5, 0.5, 0.5));
      neutral_env = UploadTexture(grey, true, false);
    }
  }

  void CreateShadowMap(int size) {
    {
      glGenTextures(1, &shadow_tex);
      glBindTexture(GL_TEXTURE_2D, shadow_tex);
      glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, size, size, 0, GL_DEPTH_COMPONENT,
                   GL_FLOAT, nullptr);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
      glGenFramebuffers(1, &shadow_fbo);
      glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo);
      glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, shadow_tex, 0);
      glDrawBuffer(GL_NONE);
      glReadBuffer(GL_NONE);
    }
  }

  // ---- Render's stages ----

  // The deformed region (subdivided), the eyeball and the wetness strip into vertex buffers
  // (world units, cm).
  void UploadGeometry(const EyeGeometry& geo, bool with_wetness) {
    const Subdivision& sub = pack->eye_region_subdivision;
    const auto ctrl_normals = VertexNormals(geo.region, pack->eye_region.triangles, {0, 0, 1});
    const auto pos = sub.Apply(geo.region);
    const auto nrm = sub.Apply(ctrl_normals);
    const auto uvs = sub.Apply(pack->eye_region.uvs);
    region.Upload(MakeVertices(pos, nrm, &uvs));
    const auto eye_normals = VertexNormals(geo.eyeball, pack->eyeball.triangles, {}, true);
    eyeball.Upload(MakeVertices(geo.eyeball, eye_normals, &eyeball_uvs));
    if (with_wetness) {
      const auto wn = VertexNormals(geo.wetness, pack->wetness.triangles, {0, 0, 1});
      wetness.Upload(MakeVertices(pack->wetness_subdivision.Apply(geo.wetness),
                                  pack->wetness_subdivision.Apply(wn), nullptr));
    }
  }

  // Depth from the directional light into the shadow map; returns the light's view-projection.
  glm::mat4 ShadowPass(const LightingParams& l, int shadow_map_size) {
    const glm::dvec3 ld = glm::normalize(l.light_dir_u);
    const glm::dvec3 up = std::abs(ld.y) > 0.99 ? glm::dvec3(0, 0, 1) : glm::dvec3(0, 1, 0);
    const glm::mat4 light_vp = ToMat4(glm::ortho(-5.0, 5.0, -5.0, 5.0, 1.0, 40.0) *
                                      glm::lookAt(ld * 20.0, glm::dvec3(0.0), up));
    glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo);
    glViewport(0, 0, shadow_map_size, shadow_map_size);
    glClear(GL_DEPTH_BUFFER_BIT);
    glUseProgram(depth_prog);
    glUniformMatrix4fv(glGetUniformLocation(depth_prog, "uLightViewProj"), 1, GL_FALSE,
                       glm::value_ptr(light_vp));
    region.Draw();
    eyeball.Draw();
    return light_vp;
  }

  // The multisampled target cleared to the background; the shadow map and the environment bound
  // on their shared units.
  void BeginColourPass(cv::Size size, const RenderOptions& o, const LightingParams& l,
                       bool shadows) {
    EnsureFramebuffer(size, o.msaa_samples);
    glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo);
    glViewport(0, 0, size.width, size.height);
    const float bg = static_cast<float>(o.background);
    glClearColor(bg, bg, bg, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glActiveTexture(GL_TEXTURE0 + kUnitShadowMap);
    glBindTexture(GL_TEXTURE_2D, shadows ? shadow_tex : 0);
    glActiveTexture(GL_TEXTURE0 + kUnitEnvironment);
    const bool has_env =
        l.environment >= 0 && l.environment < static_cast<int>(env_textures.size());
    glBindTexture(GL_TEXTURE_2D, has_env ? env_textures[l.environment] : neutral_env);
  }

  // What every colour program's common uniforms are set from.
  struct Pass {
    const glm::mat4& view_proj;
    const glm::mat4& light_vp;
    const SceneParams& scene;
    const EyeCamera& cam;
    int shadow_taps;  // 0: no shadows
    int shadow_map_size;
  };
  void SetCommon(GLuint prog, const Pass& p, int shadow_taps) {
    SetCommonUniforms(prog, p.view_proj, p.light_vp, p.scene, p.cam, shadow_taps,
                      p.shadow_map_size);
  }

  void DrawEyeball(const Pass& p, const EyeGeometry& geo, bool segmentation) {
    const GLuint prog = eye_prog[p.shadow_taps > 0];
    SetCommon(prog, p, p.shadow_taps);
    BindTexture(prog, "uIris", kUnitIris, iris_tex[p.scene.iris]);
    BindTexture(prog, "uGloss", kUnitGloss, gloss_tex);
    BindTexture(prog, "uEyeBump", kUnitEyeBump, eye_bump_tex);
    const glm::mat3 eye_rot(geo.eye_rotation);
    glUniformMatrix3fv(glGetUniformLocation(prog, "uEyeRotation"), 1, GL_FALSE,
                       glm::value_ptr(eye_rot));
    // The index of refraction of the iris look-up (paper eq. 1-2), lower than a real cornea's
    // 1.376. It dates from the renderer's first commit (34b6e7c), which records no source for it;
    // it has not been fitted.
    constexpr float kIrisLookupRefractiveIndex = 1.2f;
    glUniform1f(glGetUniformLocation(prog, "uRefractiveIndex"), kIrisLookupRefractiveIndex);
    glUniform1f(glGetUniformLocation(prog, "uPupil"), float(p.scene.pupil));
    glUniform1f(glGetUniformLocation(prog, "uIrisPlane"),
                float(pack->iris_plane_m * kWorldPerMetre));
    glUniform4f(glGetUniformLocation(prog, "uMask"), 0, 1, 0, segmentation ? 1 : 0);
    eyeball.Draw();
  }

  void DrawSkin(const Pass& p, const Skin& skin, const RenderOptions& o) {
    // The look-down albedo fades in with downward gaze, fully at 30 degrees.
    const double theta = WrapAngleDeg(p.scene.eye_euler_x_deg);
    const double w = std::pow(std::clamp(theta / 30.0, 0.0, 1.0), 2.0);
    const GLuint prog = skin_prog[p.shadow_taps > 0][w > 0.0];
    SetCommon(prog, p, p.shadow_taps);
    BindTexture(prog, "uColor", kUnitSkinColor, skin.color);
    BindTexture(prog, "uColorDown", kUnitSkinColorDown, skin.down);
    BindTexture(prog, "uBump", kUnitSkinBump, skin.bump);
    BindTexture(prog, "uDetail", kUnitSkinDetail, detail_tex);
    BindTexture(prog, "uMargin", kUnitMarginMask, margin_tex);
    BindTexture(prog, "uLut", kUnitScatterLut, lut_tex);
    glUniform1f(glGetUniformLocation(prog, "uLookDown"), float(w));
    glUniform3fv(glGetUniformLocation(prog, "uCaruncleColor"), 1, glm::value_ptr(skin.caruncle));
    glUniform4f(glGetUniformLocation(prog, "uMask"), 1, 0, 0, o.segmentation ? 1 : 0);
    region.Draw();
  }

  void DrawWetness(const Pass& p) {
    glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    SetCommon(wet_prog[p.shadow_taps > 0], p, p.shadow_taps);
    wetness.Draw();
  }

  // The lash strips that can show; false when none could (all wholly outside the frame). Strip
  // points are in metres, the view in world units (as MakeVertices converts them for drawing).
  bool DrawLashes(const Pass& p, const EyeGeometry& geo, RenderStats* stats) {
    auto outside = [&](const LashStrip& strip) {
      glm::vec2 lo(1e30f), hi(-1e30f);
      for (const auto& pt : strip.points) {
        const glm::vec4 c = p.view_proj * glm::vec4(glm::vec3(kWorldPerMetre * pt), 1.0f);
        const glm::vec2 ndc = glm::vec2(c) / c.w;
        lo = glm::min(lo, ndc), hi = glm::max(hi, ndc);
      }
      return hi.x < -1.0f || lo.x > 1.0f || hi.y < -1.0f || lo.y > 1.0f;
    };
    std::vector<const LashStrip*> visible;
    for (const LashStrip& strip : geo.lashes) {
      if (outside(strip))
        ++stats->lash_strips_culled;
      else
        visible.push_back(&strip);
    }
    if (visible.empty()) return false;
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    SetCommon(lash_prog, p, /*shadow_taps=*/0);
    for (const LashStrip* strip : visible) {
      std::vector<glm::dvec3> pts(strip->points.begin(), strip->points.end());
      const auto n = VertexNormals(pts, lash_tris, {0, 0, 1});
      lash.Upload(MakeVertices(pts, n, &lash_uvs));
      BindTexture(lash_prog, "uLash", kUnitLash, lash_tex[strip->texture]);
      lash.Draw();
    }
    return true;
  }

  // Resolves the multisampled target and reads it back as 8-bit BGR (GL's bottom-up rows).
  StatusOr<cv::Mat> ReadBack(cv::Size size) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, msaa_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo);
    glBlitFramebuffer(0, 0, size.width, size.height, 0, 0, size.width, size.height,
                      GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo);
    cv::Mat rgba(size, CV_8UC4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, size.width, size.height, GL_BGRA, GL_UNSIGNED_BYTE, rgba.data);
    if (GLenum err = glGetError(); err != GL_NO_ERROR)
      return Status::Error(fmt::format("OpenGL error 0x{:04X} while rendering", err));
    cv::Mat bgr;
    cv::cvtColor(rgba, bgr, cv::COLOR_BGRA2BGR);
    return bgr;
  }

  void EnsureFramebuffer(cv::Size size, int samples) {
    if (size == fb_size) return;
    if (msaa_fbo) {
      glDeleteFramebuffers(1, &msaa_fbo);
      glDeleteRenderbuffers(1, &msaa_color);
      glDeleteRenderbuffers(1, &msaa_depth);
      glDeleteFramebuffers(1, &resolve_fbo);
      glDeleteRenderbuffers(1, &resolve_color);
    }
    fb_size = size;
    glGenFramebuffers(1, &msaa_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo);
    glGenRenderbuffers(1, &msaa_color);
    glBindRenderbuffer(GL_RENDERBUFFER, msaa_color);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples > 1 ? samples : 0, GL_RGBA8,
                                     size.width, size.height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msaa_color);
    glGenRenderbuffers(1, &msaa_depth);
    glBindRenderbuffer(GL_RENDERBUFFER, msaa_depth);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples > 1 ? samples : 0,
                                     GL_DEPTH_COMPONENT24, size.width, size.height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, msaa_depth);
    glGenFramebuffers(1, &resolve_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo);
    glGenRenderbuffers(1, &resolve_color);
    glBindRenderbuffer(GL_RENDERBUFFER, resolve_color);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, size.width, size.height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolve_color);
  }

  void SetCommonUniforms(GLuint prog, const glm::mat4& view_proj, const glm::mat4& light_vp,
                         const SceneParams& scene, const EyeCamera& cam, int shadow_taps,
                         int shadow_size) {
    glUseProgram(prog);
    glUniformMatrix4fv(glGetUniformLocation(prog, "uViewProj"), 1, GL_FALSE,
                       glm::value_ptr(view_proj));
    glUniformMatrix4fv(glGetUniformLocation(prog, "uLightViewProj"), 1, GL_FALSE,
                       glm::value_ptr(light_vp));
    glUniform1f(glGetUniformLocation(prog, "uNormalBias"), 0.02f);
    const glm::vec3 cam_pos(cam.position_world);
    glUniform3fv(glGetUniformLocation(prog, "uCamPos"), 1, glm::value_ptr(cam_pos));
    const LightingParams& l = scene.lighting;
    const glm::vec3 ld(l.light_dir_u);
    const glm::vec3 lc(l.light_color * l.light_intensity);
    glUniform3fv(glGetUniformLocation(prog, "uLightDir"), 1, glm::value_ptr(ld));
    glUniform3fv(glGetUniformLocation(prog, "uLightColor"), 1, glm::value_ptr(lc));
    glUniform1i(glGetUniformLocation(prog, "uShadowTaps"), shadow_taps);
    glUniform1f(glGetUniformLocation(prog, "uShadowTexel"),
                shadow_size > 0 ? 1.0f / shadow_size : 0.f);
    glUniform1i(glGetUniformLocation(prog, "uShadowMap"), kUnitShadowMap);
    glUniform1i(glGetUniformLocation(prog, "uEnv"), kUnitEnvironment);
    glUniform1f(glGetUniformLocation(prog, "uEnvRotation"), float(DegToRad(l.rotation_deg)));
    // Unity's cubemap skybox shader (unityeyes/SPEC.md, lighting): HDR colour x the material's
    // tint 0.6627 x 2 (its gamma-space doubling) x exposure.
    constexpr double kSkyboxTint = 0.6627, kSkyboxGammaDoubling = 2.0;
    const float env_scale = float(kSkyboxTint * kSkyboxGammaDoubling * l.exposure);
    glUniform1f(glGetUniformLocation(prog, "uEnvScale"), env_scale);
    glUniform1f(glGetUniformLocation(prog, "uEnvMaxLod"), 6.0f);
    std::array<glm::vec3, 9> sh{};
    if (l.environment >= 0 && l.environment < static_cast<int>(envs.size())) {
      // Ambient diffuse = irradiance / pi; the basis constants are folded in here.
      const auto& c = envs[l.environment].irradiance_sh;
      for (int i = 0; i < 9; ++i)
        sh[i] = glm::vec3(c[i] * (kShConstants[i] / kPi * env_scale * l.ambient_intensity));
    } else {
      sh[0] = glm::vec3(float(0.5 * l.ambient_intensity));
    }
    glUniform3fv(glGetUniformLocation(prog, "uSH"), 9, glm::value_ptr(sh[0]));
  }
};

Renderer::~Renderer() {
  if (!impl_ || !context_) return;
  context_->MakeCurrent();
  impl_->region.Destroy();
  impl_->eyeball.Destroy();
  impl_->wetness.Destroy();
  impl_->lash.Destroy();
}

std::vector<std::string> Renderer::environment_names() const {
  std::vector<std::string> names;
  for (const auto& e : impl_->envs) names.push_back(e.name);
  return names;
}

StatusOr<std::unique_ptr<Renderer>> Renderer::Create(const EyeModelPack& pack,
                                                     std::vector<Environment> environments,
                                                     const RenderOptions& options) {
  GB_RETURN_IF_ERROR(options.Check());
  GB_ASSIGN_OR_RETURN(auto ctx, GlContext::Create());
  std::unique_ptr<Renderer> r(new Renderer());
  r->context_ = std::move(ctx);
  r->options_ = options;
  r->impl_ = std::make_unique<Impl>();
  Impl& m = *r->impl_;
  m.pack = &pack;
  m.envs = std::move(environments);
  GB_RETURN_IF_ERROR(m.CompilePrograms(options));
  m.CreateMeshes();
  GB_RETURN_IF_ERROR(m.UploadPackTextures(options.max_texture_size));
  m.UploadEnvironments();
  if (options.shadow_map_size > 0) m.CreateShadowMap(options.shadow_map_size);
  if (GLenum err = glGetError(); err != GL_NO_ERROR)
    return Status::Error(fmt::format("OpenGL error 0x{:04X} while setting up the renderer", err));
  return r;
}

namespace {
// Clip-space transform that maps the full image's normalised device coordinates onto a window's:
// ndc -> image pixels -> (mirror for a right eye) -> window pixels -> window ndc.
glm::dmat4 WindowTransform(const EyeCamera& cam, Eye eye) {
  const double w = cam.image_size.width, h = cam.image_size.height;
  const double wo = cam.window_size.width, ho = cam.window_size.height;
  const cv::Matx33d image_from_ndc(w / 2, 0, w / 2 - 0.5, 0, -h / 2, h / 2 - 0.5, 0, 0, 1);
  const cv::Matx33d mirror =
      eye == Eye::kRight ? cv::Matx33d(-1, 0, w - 1, 0, 1, 0, 0, 0, 1) : cv::Matx33d::eye();
  const cv::Matx23d& m = *cam.window_from_image;
  const cv::Matx33d window_from_image(m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), 0, 0,
                                      1);
  const cv::Matx33d ndc_from_window(2 / wo, 0, 1 / wo - 1, 0, -2 / ho, 1 - 1 / ho, 0, 0, 1);
  const cv::Matx33d t = ndc_from_window * window_from_image * mirror * image_from_ndc;
  glm::dmat4 a(1.0);  // column-major: a[column][row]
  a[0][0] = t(0, 0), a[1][0] = t(0, 1), a[3][0] = t(0, 2);
  a[0][1] = t(1, 0), a[1][1] = t(1, 1), a[3][1] = t(1, 2);
  return a;
}

// The camera's view-projection: Unity camera space (x right, y up, z forward) -> GL eye space
// (z backward), orthographic over the image, then onto the window when the camera renders one.
glm::mat4 ViewProjection(const EyeCamera& cam, Eye eye) {
  glm::dmat4 view(1.0);
  const glm::dmat3 rt = glm::transpose(cam.rotation);
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) view[c][r] = rt[c][r] * (r == 2 ? -1.0 : 1.0);
  const glm::dvec3 t = -(rt * cam.position_world);
  view[3] = glm::dvec4(t.x, t.y, -t.z, 1.0);
  const double hh = cam.ortho_half_height_cm;
  const double hw_image = hh * cam.image_size.width / cam.image_size.height;
  glm::dmat4 proj = glm::ortho(-hw_image, hw_image, -hh, hh, 1.0, 30.0);
  if (cam.window_from_image) proj = WindowTransform(cam, eye) * proj;
  return ToMat4(proj * view);
}
}  // namespace

StatusOr<cv::Mat> Renderer::Render(const SceneParams& scene, const EyeGeometry& geo,
                                   const EyeCamera& cam) {
  Impl& m = *impl_;
  const EyeModelPack& pack = *m.pack;
  const cv::Size size = cam.window_from_image ? cam.window_size : cam.image_size;
  if (size.width <= 0 || size.height <= 0 || size.width > kMaxImageSidePx ||
      size.height > kMaxImageSidePx)
    return Status::Error(
        fmt::format("image size {}x{} is not in 1..{}", size.width, size.height, kMaxImageSidePx));
  if (scene.skin < 0 || scene.skin >= static_cast<int>(pack.skins.size()) || scene.iris < 0 ||
      scene.iris >= static_cast<int>(pack.irises.size()))
    return Status::Error("scene names a skin or iris texture the pack does not have");
  context_->MakeCurrent();
  GB_ASSIGN_OR_RETURN(auto skin, m.GetSkin(scene.skin, options_.max_texture_size));

  // Stages: geometry, shadow map, skin, eyeball, transparent layers (wetness, lashes), read-back.
  const bool draw_wetness = options_.wetness && !options_.segmentation;
  m.UploadGeometry(geo, draw_wetness);
  const glm::mat4 view_proj = ViewProjection(cam, scene.eye);
  // The shadow pass is skipped when the light cannot be seen.
  const bool shadows = options_.shadow_map_size > 0 && scene.lighting.light_intensity > 0.0;
  glm::mat4 light_vp(1.0f);
  glEnable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  if (shadows) {
    light_vp = m.ShadowPass(scene.lighting, options_.shadow_map_size);
    ++stats_.shadow_passes;
  } else {
    ++stats_.shadow_skipped;
  }
  m.BeginColourPass(size, options_, scene.lighting, shadows);
  const Impl::Pass pass{view_proj,
                        light_vp,
                        scene,
                        cam,
                        shadows ? options_.shadow_taps : 0,
                        options_.shadow_map_size};
  // The skin first: the eyeball behind it then fails the depth test before it is shaded (most of
  // the eyeball is). LEQUAL keeps the eyeball where the two are at the same depth (the lid margin
  // shrinkwrapped onto it), as drawing the eyeball first with LESS did: the same pixels.
  m.DrawSkin(pass, *skin, options_);
  glDepthFunc(GL_LEQUAL);
  m.DrawEyeball(pass, geo, options_.segmentation);
  glDepthFunc(GL_LESS);
  // Transparent layers: no depth writes.
  glEnable(GL_BLEND);
  glDepthMask(GL_FALSE);
  if (draw_wetness) {
    m.DrawWetness(pass);
    ++stats_.wetness_draws;
  }
  const bool lashes = options_.lashes && !options_.segmentation;
  if (lashes && m.DrawLashes(pass, geo, &stats_))
    ++stats_.lash_draws;
  else
    ++stats_.lash_skipped;
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  GB_ASSIGN_OR_RETURN(cv::Mat bgr, m.ReadBack(size));
  // GL rows are bottom-up; right eyes are mirrored (a window's transform already includes it).
  cv::flip(bgr, bgr, scene.eye == Eye::kRight && !cam.window_from_image ? -1 : 0);
  return bgr;
}

}  // namespace gazebank::synth
