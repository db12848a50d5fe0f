// SPDX-License-Identifier: MIT
#include "synth/gl_resources.h"

#include <glm/geometric.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "synth/unity_frame.h"

namespace gazebank::synth {
namespace {

StatusOr<GLuint> Compile(GLenum kind, const char* src, const char* name) {
  GLuint s = glCreateShader(kind);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetShaderInfoLog(s, sizeof(log), nullptr, log);
    return Status::Error(fmt::format("shader '{}' does not compile: {}", name, log));
  }
  return s;
}

}  // namespace

// ---- textures --------------------------------------------------------------------------------

StatusOr<cv::Mat> LoadImage(const std::filesystem::path& path, int flags, int max_size) {
  cv::Mat img = cv::imread(path.string(), flags);
  if (img.empty()) return Status::Error(fmt::format("{}: unreadable image", path.string()));
  if (max_size > 0 && (img.cols > max_size || img.rows > max_size)) {
    const double s = static_cast<double>(max_size) / std::max(img.cols, img.rows);
    cv::resize(img, img, cv::Size(), s, s, cv::INTER_AREA);
  }
  // Unity puts texture v = 0 at the bottom row of the file: flip so GL's row 0 is v = 0.
  cv::flip(img, img, 0);
  return img;
}

// Tangent-space normal map (RGB8, z up) from a grey height map (already flipped to v-up rows),
// by central differences scaled by the bumpiness (SPEC.md 2.4: the exact kernel of Unity's
// import is unknown).
cv::Mat NormalMapFromHeight(const cv::Mat& height_gray8, double bumpiness) {
  cv::Mat h;
  height_gray8.convertTo(h, CV_32F, 1.0 / 255.0);
  cv::Mat dx, dy;
  cv::Sobel(h, dx, CV_32F, 1, 0, 1, 0.5, 0, cv::BORDER_REFLECT);
  cv::Sobel(h, dy, CV_32F, 0, 1, 1, 0.5, 0, cv::BORDER_REFLECT);
  const double k = bumpiness * h.cols / 32.0;  // slope per texel scaled to the texture size
  cv::Mat out(h.size(), CV_8UC3);
  for (int y = 0; y < h.rows; ++y) {
    const float* px = dx.ptr<float>(y);
    const float* py = dy.ptr<float>(y);
    cv::Vec3b* o = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < h.cols; ++x) {
      glm::dvec3 n = glm::normalize(glm::dvec3(-k * px[x], -k * py[x], 1.0));
      // Stored as RGB for GL (uploaded as GL_RGB from this RGB-ordered buffer).
      o[x] = cv::Vec3b(cv::saturate_cast<uchar>((n.x * 0.5 + 0.5) * 255),
                       cv::saturate_cast<uchar>((n.y * 0.5 + 0.5) * 255),
                       cv::saturate_cast<uchar>((n.z * 0.5 + 0.5) * 255));
    }
  }
  return out;
}

GLuint UploadTexture(const cv::Mat& img, bool rgb_order, bool clamp, bool mipmaps) {
  GLuint tex;
  glGenTextures(1, &tex);
  glBindTexture(GL_TEXTURE_2D, tex);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  GLenum format = GL_RED, internal = GL_R8, type = GL_UNSIGNED_BYTE;
  cv::Mat data = img;
  if (img.depth() == CV_32F) {
    type = GL_FLOAT;
    internal = GL_RGB16F;
    format = GL_RGB;
  } else if (img.channels() == 3) {
    internal = GL_RGB8;
    format = rgb_order ? GL_RGB : GL_BGR;
  } else if (img.channels() == 4) {
    internal = GL_RGBA8;
    format = rgb_order ? GL_RGBA : GL_BGRA;
  }
  if (!data.isContinuous()) data = data.clone();
  glTexImage2D(GL_TEXTURE_2D, 0, internal, data.cols, data.rows, 0, format, type, data.data);
  if (mipmaps) glGenerateMipmap(GL_TEXTURE_2D);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER,
                  mipmaps ? GL_LINEAR_MIPMAP_LINEAR : GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  const GLint wrap = clamp ? GL_CLAMP_TO_EDGE : GL_REPEAT;
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, clamp ? GL_CLAMP_TO_EDGE : GL_REPEAT);
  return tex;
}

// ---- shaders ----------------------------------------------------------------------------------

StatusOr<GLuint> Program(const char* vs, const char* fs, const char* name) {
  GB_ASSIGN_OR_RETURN(auto v, Compile(GL_VERTEX_SHADER, vs, name));
  GB_ASSIGN_OR_RETURN(auto f, Compile(GL_FRAGMENT_SHADER, fs, name));
  GLuint p = glCreateProgram();
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetProgramInfoLog(p, sizeof(log), nullptr, log);
    return Status::Error(fmt::format("program '{}' does not link: {}", name, log));
  }
  return p;
}

std::string WithDefines(const char* src, const std::vector<std::string>& names) {
  std::string s(src);
  const size_t eol = s.find('\n');
  std::string defines;
  for (const std::string& n : names) defines += "#define " + n + "\n";
  s.insert(eol == std::string::npos ? s.size() : eol + 1, defines);
  return s;
}

std::vector<Vertex> MakeVertices(const std::vector<glm::dvec3>& pos_m,
                                 const std::vector<glm::dvec3>& normals,
                                 const std::vector<glm::dvec2>* uvs) {
  std::vector<Vertex> out(pos_m.size());
  for (size_t i = 0; i < pos_m.size(); ++i) {
    const glm::dvec3 p = kWorldPerMetre * pos_m[i];
    out[i] = {{float(p.x), float(p.y), float(p.z)},
              {float(normals[i].x), float(normals[i].y), float(normals[i].z)},
              {uvs ? float((*uvs)[i].x) : 0.f, uvs ? float((*uvs)[i].y) : 0.f}};
  }
  return out;
}

}  // namespace gazebank::synth
