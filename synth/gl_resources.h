// SPDX-License-Identifier: MIT
// The OpenGL objects the renderer makes from CPU data: images read and capped in size, normal maps
// from height maps, textures, shader programs, and meshes with a fixed vertex layout. Every
// function needs a current GL context (synth/gl_context.h). Internal to synth/.
#pragma once

#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <opencv2/core/mat.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/status.h"

namespace gazebank::synth {

struct Vertex {
  float pos[3];
  float normal[3];
  float uv[2];
};

// Positions (metres, frame U) in world units, with normals and optional UVs, as vertices.
std::vector<Vertex> MakeVertices(const std::vector<glm::dvec3>& pos_m,
                                 const std::vector<glm::dvec3>& normals,
                                 const std::vector<glm::dvec2>* uvs);

// Reads an image (cv::imread flags), area-downscaled so neither side passes max_size (0: any),
// flipped so that row 0 is texture v = 0 (Unity's convention).
StatusOr<cv::Mat> LoadImage(const std::filesystem::path& path, int flags, int max_size);
// A tangent-space normal map (8-bit BGR) from an 8-bit height map.
cv::Mat NormalMapFromHeight(const cv::Mat& height_gray8, double bumpiness);
// Uploads an 8-bit or float image as a 2-D texture; rgb_order: the image is RGB, not BGR.
GLuint UploadTexture(const cv::Mat& img, bool rgb_order, bool clamp, bool mipmaps = true);
// Compiles and links a vertex + fragment program; errors carry the driver's log.
StatusOr<GLuint> Program(const char* vs, const char* fs, const char* name);
// `src` with "#define NAME" lines inserted after its first line (the #version line): a variant of
// a shader with the code behind other #ifdefs compiled out.
std::string WithDefines(const char* src, const std::vector<std::string>& names);

// A triangle mesh on the GPU: the index buffer made once, vertices streamed per render.
struct GpuMesh {
  GLuint vao = 0, vbo = 0, ebo = 0;
  GLsizei index_count = 0;
  void Create(const std::vector<std::array<uint32_t, 3>>& tris) {
    glGenVertexArrays(1, &vao);
    glGenBuffers(1, &vbo);
    glGenBuffers(1, &ebo);
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, tris.size() * sizeof(tris[0]), tris.data(),
                 GL_STATIC_DRAW);
    index_count = static_cast<GLsizei>(tris.size() * 3);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                          reinterpret_cast<void*>(offsetof(Vertex, pos)));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                          reinterpret_cast<void*>(offsetof(Vertex, normal)));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                          reinterpret_cast<void*>(offsetof(Vertex, uv)));
    glBindVertexArray(0);
  }
  void Upload(const std::vector<Vertex>& v) const {
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBufferData(GL_ARRAY_BUFFER, v.size() * sizeof(Vertex), v.data(), GL_STREAM_DRAW);
  }
  void Draw() const {
    glBindVertexArray(vao);
    glDrawElements(GL_TRIANGLES, index_count, GL_UNSIGNED_INT, nullptr);
  }
  void Destroy() {
    if (vao) glDeleteVertexArrays(1, &vao);
    if (vbo) glDeleteBuffers(1, &vbo);
    if (ebo) glDeleteBuffers(1, &ebo);
  }
};

}  // namespace gazebank::synth
