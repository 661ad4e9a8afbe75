#include "server/render/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <map>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "common/status/status_macros.h"
#include "server/render/gl_program.h"
#include "server/render/glyph_geometry.h"
#include "server/render/legend.h"
#include "server/render/prepared_scene.h"
#include "server/render/shaders.h"
#include "server/render/shading_rate.h"
#include "server/render/subpixel_cull.h"

namespace clearflow::render {

namespace {

// Offscreen targets for one (width, height, samples).
struct Targets {
  int width = 0, height = 0, samples = 0;
  GLuint ms_fbo = 0, ms_color = 0, ms_depth = 0;  // renderbuffers, only when samples > 1
  GLuint fbo = 0, color_tex = 0, depth_tex = 0;   // resolved colour + depth
  GLuint color_fbo = 0;                           // colour only (post passes sample depth_tex)
  GLuint oit_fbo = 0, accum_tex = 0, reveal_tex = 0;

  void Release() {
    glDeleteFramebuffers(1, &ms_fbo);
    glDeleteFramebuffers(1, &fbo);
    glDeleteFramebuffers(1, &color_fbo);
    glDeleteFramebuffers(1, &oit_fbo);
    glDeleteRenderbuffers(1, &ms_color);
    glDeleteRenderbuffers(1, &ms_depth);
    const GLuint tex[4] = {color_tex, depth_tex, accum_tex, reveal_tex};
    glDeleteTextures(4, tex);
    *this = Targets();
  }
};

GLuint Texture2D(GLenum format, int w, int h) {
  GLuint t = 0;
  glCreateTextures(GL_TEXTURE_2D, 1, &t);
  glTextureStorage2D(t, 1, format, w, h);
  glTextureParameteri(t, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTextureParameteri(t, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  return t;
}

absl::Status CheckFbo(GLuint fbo, const char* what) {
  const GLenum s = glCheckNamedFramebufferStatus(fbo, GL_FRAMEBUFFER);
  if (s == GL_FRAMEBUFFER_COMPLETE) return absl::OkStatus();
  return absl::ResourceExhaustedError(absl::StrFormat("framebuffer '%s' incomplete: %s", what, GlErrorName(s)));
}

}  // namespace

struct Renderer::Impl {
  std::unique_ptr<EglContext> context;
  int max_side = 0, max_samples = 0;
  // Scene programs, each built for the opaque pass [0] and the OIT pass [1] (the OIT builds are
  // linked on the first translucent frame: most sessions never need them).
  std::array<std::array<GLuint, 2>, 2> mesh_prog{};  // [vertex_lit][oit] (shading_rate.h)
  std::array<GLuint, 2> glyph_prog{};                // box plots (parts placed from the params)
  std::array<GLuint, 2> rigid_prog{};                // arrows, vorticity glyphs: scaled unit shapes
  std::array<GLuint, 2> hatch_prog{};                // strain ellipsoids (rigid + compression rings)
  std::array<std::array<GLuint, 2>, 2> impostor_prog{};  // ray-cast arrows [interpolated depth][oit]
  std::array<GLuint, 2> line_prog{};
  bool software = false;  // a CPU rasterizer (Mesa llvmpipe / softpipe): no early depth test with depth writes
  GLuint bg_prog = 0, composite_prog = 0, edge_prog = 0;
  GLuint empty_vao = 0;
  // Software rasterizers: impostor quads pulled from the instance buffer (shaders.h
  // kGlyphPulledInstance), drawn from this index buffer of kPulledChunk quads (vertices 4k..4k+3).
  static constexpr size_t kPulledChunk = 8192;
  GLuint pulled_vao = 0, pulled_ibo = 0;
  GLint storage_alignment = 256;  // GL_SHADER_STORAGE_BUFFER_OFFSET_ALIGNMENT
  std::array<GlyphUnit, kNumGlyphUnits> units{};
  std::map<MapKey, GLuint> map_buffers;  // colour maps as uniform blocks of 256 vec4
  std::vector<std::pair<float, unsigned>> cell_order;  // scratch: glyph cells by view depth
  Targets targets;
  // Last frame, for Pick.
  Eigen::Matrix4f last_view_proj_inv = Eigen::Matrix4f::Identity();
  bool has_frame = false;

  ~Impl() {
    if (!context) return;
    targets.Release();
    for (auto& [key, buffer] : map_buffers) glDeleteBuffers(1, &buffer);
    for (GlyphUnit& u : units) {
      glDeleteBuffers(1, &u.vbo);
      glDeleteBuffers(1, &u.ibo);
    }
    for (size_t oit = 0; oit < 2; ++oit) {
      for (GLuint p : {mesh_prog[0][oit], mesh_prog[1][oit], glyph_prog[oit], rigid_prog[oit], hatch_prog[oit],
                       impostor_prog[0][oit], impostor_prog[1][oit], line_prog[oit]}) {
        glDeleteProgram(p);
      }
    }
    for (GLuint p : {bg_prog, composite_prog, edge_prog}) glDeleteProgram(p);
    glDeleteVertexArrays(1, &empty_vao);
    glDeleteVertexArrays(1, &pulled_vao);
    glDeleteBuffers(1, &pulled_ibo);
  }

  // Links the scene programs of one pass: "#version" + defines + the shared lighting snippet + the
  // stage (shaders.h).
  absl::Status LinkScenePrograms(int oit) {
    auto source = [oit](const std::string& body, int vertex_lit, int rigid, int hatch, bool fragment) {
      std::string s = absl::StrFormat("%s#define VERTEX_LIT %d\n#define RIGID %d\n#define HATCH %d\n#define OIT %d\n",
                                      shaders::kVersion, vertex_lit, rigid, hatch, oit);
      s += shaders::kShading;
      if (fragment) s += shaders::kFragmentCommon;
      return s + body;
    };
    const size_t o = static_cast<size_t>(oit);
    const char* pass = oit ? ", OIT" : "";
    for (int lit = 0; lit < 2; ++lit) {
      ASSIGN_OR_RETURN(mesh_prog[static_cast<size_t>(lit)][o],
                       LinkProgram(absl::StrCat(lit ? "mesh (vertex lit" : "mesh (pixel lit", pass, ")"),
                                   source(shaders::kMeshVertex, lit, 0, 0, false), "",
                                   source(shaders::kMeshFragment, lit, 0, 0, true)));
    }
    auto glyph = [&](const char* label, int rigid, int hatch) {
      return LinkProgram(absl::StrCat(label, pass),
                         source(std::string(shaders::kGlyphInstance) + shaders::kGlyphVertex, 0, rigid, hatch, false),
                         "", source(shaders::kGlyphFragment, 0, rigid, hatch, true));
    };
    ASSIGN_OR_RETURN(glyph_prog[o], glyph("glyph (box plot)", 0, 0));
    ASSIGN_OR_RETURN(rigid_prog[o], glyph("glyph", 1, 0));
    // Strain ellipsoids: HATCH adds the varyings of the compression rings only where they are used.
    ASSIGN_OR_RETURN(hatch_prog[o], glyph("glyph (hatched)", 1, 1));
    const std::string arrow = absl::StrFormat("#define ARROW_SHAFT %.9g\n#define ARROW_HEAD %.9g\n#define ARROW_NECK %.9g\n",
                                              kArrowShaftRadius, kArrowHeadRadius, kArrowNeck);
    for (int interpolated = 0; interpolated < 2; ++interpolated) {
      const std::string defines =
          arrow + absl::StrFormat("#define INTERPOLATED_DEPTH %d\n#define PULLED %d\n#define INSTANCE_FLOATS %d\n",
                                  interpolated, software ? 1 : 0, kGlyphInstanceFloats);
      const char* instance = software ? shaders::kGlyphPulledInstance : shaders::kGlyphInstance;
      ASSIGN_OR_RETURN(impostor_prog[static_cast<size_t>(interpolated)][o],
                       LinkProgram(absl::StrCat("arrow impostor", interpolated ? " (interpolated depth" : " (ray-cast depth", pass, ")"),
                                   source(defines + instance + shaders::kImpostorVertex, 0, 1, 0, false),
                                   "", source(defines + shaders::kImpostorFragment, 0, 1, 0, true)));
    }
    ASSIGN_OR_RETURN(line_prog[o], LinkProgram(absl::StrCat("lit line", pass), source(shaders::kLineVertex, 0, 0, 0, false),
                                               std::string(shaders::kVersion) + shaders::kLineGeometry,
                                               source(shaders::kLineFragment, 0, 0, 0, true)));
    return absl::OkStatus();
  }

  absl::Status EnsureOitPrograms() {
    if (line_prog[1] != 0) return absl::OkStatus();
    return LinkScenePrograms(1);
  }

  absl::Status Init() {
    RETURN_IF_ERROR(LinkScenePrograms(0));
    ASSIGN_OR_RETURN(bg_prog, LinkProgram("background", shaders::kFullscreenVertex, "", shaders::kBackgroundFragment));
    ASSIGN_OR_RETURN(composite_prog,
                     LinkProgram("oit composite", shaders::kFullscreenVertex, "", shaders::kCompositeFragment));
    ASSIGN_OR_RETURN(edge_prog, LinkProgram("silhouette", shaders::kFullscreenVertex, "", shaders::kEdgeFragment));
    glCreateVertexArrays(1, &empty_vao);
    if (software) {
      std::vector<GLuint> quads(kPulledChunk * 6);
      for (GLuint k = 0; k < kPulledChunk; ++k) {
        const GLuint v = 4 * k, q[6] = {v, v + 1, v + 2, v + 2, v + 1, v + 3};  // BuildImpostorQuad's order
        std::copy(q, q + 6, quads.begin() + static_cast<std::ptrdiff_t>(6 * k));
      }
      glCreateBuffers(1, &pulled_ibo);
      glNamedBufferStorage(pulled_ibo, static_cast<GLsizeiptr>(quads.size() * sizeof(GLuint)), quads.data(), 0);
      glCreateVertexArrays(1, &pulled_vao);
      glVertexArrayElementBuffer(pulled_vao, pulled_ibo);
      glGetIntegerv(GL_SHADER_STORAGE_BUFFER_OFFSET_ALIGNMENT, &storage_alignment);
      storage_alignment = std::max(storage_alignment, 4);
    }
    for (int k = 0; k < kNumGlyphUnits; ++k) {
      const GlyphMesh mesh =
          k == kImpostorUnit ? BuildImpostorQuad() : BuildGlyphMesh(static_cast<GlyphKind>(k / 2), k % 2 == 1);
      GlyphUnit& u = units[static_cast<size_t>(k)];
      glCreateBuffers(1, &u.vbo);
      glCreateBuffers(1, &u.ibo);
      glNamedBufferStorage(u.vbo, static_cast<GLsizeiptr>(mesh.vertices.size() * sizeof(GlyphVertex)),
                           mesh.vertices.data(), 0);
      glNamedBufferStorage(u.ibo, static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(unsigned)),
                           mesh.indices.data(), 0);
      u.index_count = static_cast<GLsizei>(mesh.indices.size());
    }
    GLint rb = 0, tex = 0, samples = 0;
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &rb);
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &tex);
    glGetIntegerv(GL_MAX_SAMPLES, &samples);
    max_side = std::min({kMaxImageSide, static_cast<int>(rb), static_cast<int>(tex)});
    max_samples = samples;
    const GLenum err = glGetError();
    if (err != GL_NO_ERROR) return absl::InternalError("GL error during renderer setup: " + GlErrorName(err));
    return absl::OkStatus();
  }

  GLuint MapBuffer(const MapKey& key) {
    auto it = map_buffers.find(key);
    if (it != map_buffers.end()) return it->second;
    const auto table = ColorMapTable(key.id, 256, key.reverse);
    std::vector<float> rgba(256 * 4);
    for (size_t i = 0; i < 256; ++i) {
      for (size_t c = 0; c < 4; ++c) rgba[i * 4 + c] = static_cast<float>(table[i][c]) / 255.0f;
    }
    GLuint b = 0;
    glCreateBuffers(1, &b);
    glNamedBufferStorage(b, static_cast<GLsizeiptr>(rgba.size() * sizeof(float)), rgba.data(), 0);
    map_buffers[key] = b;
    return b;
  }

  absl::Status EnsureTargets(int w, int h, int samples) {
    if (targets.width == w && targets.height == h && targets.samples == samples) return absl::OkStatus();
    targets.Release();
    Targets& t = targets;
    t.width = w;
    t.height = h;
    t.samples = samples;
    t.color_tex = Texture2D(GL_RGBA8, w, h);
    t.depth_tex = Texture2D(GL_DEPTH_COMPONENT24, w, h);
    t.accum_tex = Texture2D(GL_RGBA16F, w, h);
    t.reveal_tex = Texture2D(GL_R16F, w, h);
    glCreateFramebuffers(1, &t.fbo);
    glNamedFramebufferTexture(t.fbo, GL_COLOR_ATTACHMENT0, t.color_tex, 0);
    glNamedFramebufferTexture(t.fbo, GL_DEPTH_ATTACHMENT, t.depth_tex, 0);
    glCreateFramebuffers(1, &t.color_fbo);
    glNamedFramebufferTexture(t.color_fbo, GL_COLOR_ATTACHMENT0, t.color_tex, 0);
    glCreateFramebuffers(1, &t.oit_fbo);
    glNamedFramebufferTexture(t.oit_fbo, GL_COLOR_ATTACHMENT0, t.accum_tex, 0);
    glNamedFramebufferTexture(t.oit_fbo, GL_COLOR_ATTACHMENT1, t.reveal_tex, 0);
    glNamedFramebufferTexture(t.oit_fbo, GL_DEPTH_ATTACHMENT, t.depth_tex, 0);
    const GLenum bufs[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glNamedFramebufferDrawBuffers(t.oit_fbo, 2, bufs);
    if (samples > 1) {
      glCreateRenderbuffers(1, &t.ms_color);
      glNamedRenderbufferStorageMultisample(t.ms_color, samples, GL_RGBA8, w, h);
      glCreateRenderbuffers(1, &t.ms_depth);
      glNamedRenderbufferStorageMultisample(t.ms_depth, samples, GL_DEPTH_COMPONENT24, w, h);
      glCreateFramebuffers(1, &t.ms_fbo);
      glNamedFramebufferRenderbuffer(t.ms_fbo, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, t.ms_color);
      glNamedFramebufferRenderbuffer(t.ms_fbo, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, t.ms_depth);
      RETURN_IF_ERROR(CheckFbo(t.ms_fbo, "msaa"));
    }
    const GLenum err = glGetError();
    if (err != GL_NO_ERROR) {
      targets.Release();
      return absl::ResourceExhaustedError(
          absl::StrFormat("allocating %dx%d render targets (%d samples) failed: %s", w, h, samples, GlErrorName(err)));
    }
    RETURN_IF_ERROR(CheckFbo(t.fbo, "main"));
    RETURN_IF_ERROR(CheckFbo(t.color_fbo, "colour"));
    return CheckFbo(t.oit_fbo, "oit");
  }

  void SetCommon(GLuint prog, const Eigen::Matrix4f& view, const Eigen::Matrix4f& proj, const Camera& cam,
                 const Eigen::Vector2f& depth_range, const RenderSettings& s) {
    SetUniform(prog, "u_view", view);
    SetUniform(prog, "u_proj", proj);
    SetUniform(prog, "u_ortho", cam.projection == Projection::kOrthographic ? 1 : 0);
    SetUniform(prog, "u_depth_range", depth_range);
    SetUniform(prog, "u_material", Eigen::Vector3f(s.ambient, s.specular, s.shininess));
    SetUniform(prog, "u_ndc_to_view", Eigen::Vector2f(1.0f / proj(0, 0), 1.0f / proj(1, 1)));
    SetUniform(prog, "u_depth_coeffs", Eigen::Vector2f(proj(2, 2), proj(2, 3)));
    SetUniform(prog, "u_viewport", Eigen::Vector2f(static_cast<float>(targets.width), static_cast<float>(targets.height)));
  }

  void SetPaint(GLuint prog, const Paint& p) {
    SetUniform(prog, "u_use_map", p.use_map ? 1 : 0);
    SetUniform(prog, "u_color", p.color);
    SetUniform(prog, "u_range", Eigen::Vector2f(p.lo, p.hi));
    SetUniform(prog, "u_opacity", p.opacity);
    if (p.use_map) glBindBufferBase(GL_UNIFORM_BUFFER, 1, MapBuffer(p.map));
  }

  // On a software rasterizer, draws go out in flushed chunks of about
  // RenderSettings::software_flush_triangles triangles: llvmpipe bins a draw into a scene on the
  // calling thread and rasterizes the scene on its own threads only at a flush, so a single large
  // draw left those threads idle while it was binned, and the binning thread idle while they
  // finished. With a glFlush after every ~16k triangles the threads rasterize one chunk while the
  // next is binned, in the same order, so the same bytes.
  // The anchor's 1M isosurface (230k triangles drawn after culling): 0.063-0.067 s per frame in one
  // draw, 0.048-0.051 s in chunks of 15-30k (chunks of 8k no better; 2-core VM, 2026-12-16).
  size_t flush_triangles = 0;  // this frame's chunk size; 0: no chunks
  size_t unflushed = 0;        // triangles drawn since the last flush

  // Calls draw(first, n) for the chunks of `step` items of [0, count); each returns the triangles
  // it drew, which count towards the next flush.
  template <class Draw>
  void ForEachChunk(size_t count, size_t step, Draw&& draw) {
    for (size_t at = 0; at < count; at += step) {
      unflushed += draw(at, std::min(step, count - at));
      if (flush_triangles > 0 && unflushed >= flush_triangles) {
        glFlush();
        unflushed = 0;
      }
    }
  }
  // glDrawElements of `count` indices from index `first` of the bound element buffer; GL_LINES
  // segments count as the two triangles the line geometry stage makes of each.
  void DrawElements(GLenum mode, size_t count, size_t first = 0) {
    const size_t per_primitive = mode == GL_LINES ? 2 : 3, triangles_per_primitive = mode == GL_LINES ? 2 : 1;
    const size_t step =
        flush_triangles > 0 ? std::max<size_t>(1, flush_triangles / triangles_per_primitive) * per_primitive : count;
    ForEachChunk(count, step, [&](size_t at, size_t n) {
      glDrawElements(mode, static_cast<GLsizei>(n), GL_UNSIGNED_INT, reinterpret_cast<const void*>((first + at) * sizeof(GLuint)));
      return n / per_primitive * triangles_per_primitive;
    });
  }
  // Impostor quads of instances [first, first + count) of `instance_vbo`, pulled by the vertex stage
  // (software rasterizers; `prog` is in use): per chunk of at most kPulledChunk, the chunk's part of
  // the buffer bound as storage from an aligned offset, and the chunk's start in it as u_inst_base.
  void DrawPulledImpostors(GLuint prog, GLuint instance_vbo, size_t first, size_t count) {
    glBindVertexArray(pulled_vao);
    const size_t step = flush_triangles > 0 ? std::clamp<size_t>(flush_triangles / 2, 1, kPulledChunk) : kPulledChunk;
    constexpr size_t kRecord = kGlyphInstanceFloats * sizeof(float);
    const size_t align = static_cast<size_t>(storage_alignment);
    ForEachChunk(count, step, [&](size_t at, size_t n) {
      const size_t byte = (first + at) * kRecord, from = byte / align * align;
      glBindBufferRange(GL_SHADER_STORAGE_BUFFER, 0, instance_vbo, static_cast<GLintptr>(from),
                        static_cast<GLsizeiptr>(byte - from + n * kRecord));
      SetUniform(prog, "u_inst_base", static_cast<int>((byte - from) / sizeof(float)));
      glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(n * 6), GL_UNSIGNED_INT, nullptr);
      return n * 2;
    });
  }
  // Instances [base, base + count) of a glyph unit of `index_count` triangle indices.
  void DrawInstances(GLsizei index_count, size_t count, size_t base) {
    const size_t triangles = static_cast<size_t>(index_count) / 3;
    const size_t step = flush_triangles > 0 ? std::max<size_t>(1, flush_triangles / std::max<size_t>(1, triangles)) : count;
    ForEachChunk(count, step, [&](size_t at, size_t n) {
      glDrawElementsInstancedBaseInstance(GL_TRIANGLES, index_count, GL_UNSIGNED_INT, nullptr, static_cast<GLsizei>(n),
                                          static_cast<GLuint>(base + at));
      return n * triangles;
    });
  }

  std::vector<bool> subpixel_cull;  // per mesh, this frame: draw only the covering triangles
  std::vector<unsigned> covering;
  CullScratch cull_scratch;
  size_t culled_triangles = 0;  // this frame's

  // Draws only the triangles of `m` that can change the image (subpixel_cull.h: those that can
  // cover a pixel centre, and in the opaque pass, of those, the ones not hidden behind the mesh's
  // own), from its per-frame index buffer; the VAO is bound.
  void DrawCoveringTriangles(const MeshDraw& m, const Eigen::Matrix4f& view_proj, bool opaque) {
    const size_t kept = KeepCoveringTriangles(view_proj, targets.width, targets.height, m.cull_positions,
                                              m.cull_triangles, covering, cull_scratch, opaque);
    culled_triangles += m.cull_triangles.size() - kept;
    if (kept == 0) return;
    glNamedBufferSubData(m.cull_ibo, 0, static_cast<GLsizeiptr>(covering.size() * sizeof(unsigned)), covering.data());
    glVertexArrayElementBuffer(m.vao, m.cull_ibo);
    DrawElements(GL_TRIANGLES, covering.size());
    glVertexArrayElementBuffer(m.vao, m.ibo);
  }

  // Per glyph set, this frame: drawn as mesh arrows, or as ray-cast arrows with which depth.
  enum class ImpostorDepth : uint8_t { kNone, kRayCast, kInterpolated };
  std::vector<ImpostorDepth> impostors;

  // Draws the opaque (transparent_pass = false) or transparent items. `vertex_lit` holds the
  // shading-rate choice per mesh.
  void DrawItems(const PreparedSceneImpl& scene, bool transparent_pass, const Eigen::Matrix4f& view,
                 const Eigen::Matrix4f& proj, const Camera& cam, const Eigen::Vector2f& range,
                 const RenderSettings& s, const std::vector<bool>& vertex_lit) {
    const size_t oit = transparent_pass ? 1 : 0;
    for (size_t lit = 0; lit < 2; ++lit) {
      bool used = false;
      for (size_t i = 0; i < scene.meshes.size(); ++i) {
        const MeshDraw& m = scene.meshes[i];
        if (m.paint.Transparent() != transparent_pass || vertex_lit[i] != (lit == 1)) continue;
        if (!used) {
          glUseProgram(mesh_prog[lit][oit]);
          SetCommon(mesh_prog[lit][oit], view, proj, cam, range, s);
          used = true;
        }
        SetPaint(mesh_prog[lit][oit], m.paint);
        glBindVertexArray(m.vao);
        if (subpixel_cull[i]) {
          DrawCoveringTriangles(m, proj * view, !transparent_pass);
          continue;
        }
        DrawElements(GL_TRIANGLES, static_cast<size_t>(m.index_count));
      }
    }
    if (!scene.lines.empty()) {
      const GLuint line = line_prog[oit];
      glUseProgram(line);
      SetCommon(line, view, proj, cam, range, s);
      for (const LineDraw& l : scene.lines) {
        if (l.paint.Transparent() != transparent_pass) continue;
        SetPaint(line, l.paint);
        SetUniform(line, "u_width_px", 0.5f * l.width_px);
        glBindVertexArray(l.vao);
        DrawElements(GL_LINES, static_cast<size_t>(l.index_count));
      }
    }
    if (!scene.glyphs.empty()) {
      const size_t b = transparent_pass ? 1 : 0;
      for (const GLuint prog : {rigid_prog[oit], glyph_prog[oit], hatch_prog[oit], impostor_prog[0][oit], impostor_prog[1][oit]}) {
        bool used = false;
        for (size_t i = 0; i < scene.glyphs.size(); ++i) {
          const GlyphDraw& g = scene.glyphs[i];
          const bool impostor = impostors[i] != ImpostorDepth::kNone;
          const GLuint wanted = impostor ? impostor_prog[impostors[i] == ImpostorDepth::kInterpolated ? 1 : 0][oit]
                                : g.kind == GlyphKind::kStrainEllipsoid ? hatch_prog[oit]
                                : g.kind == GlyphKind::kBoxPlot       ? glyph_prog[oit]
                                                                      : rigid_prog[oit];
          if (g.count[b] == 0 || wanted != prog) continue;
          if (!used) {
            glUseProgram(prog);
            SetCommon(prog, view, proj, cam, range, s);
            used = true;
          }
          SetUniform(prog, "u_opacity", transparent_pass ? g.opacity : 1.0f);
          // Glyphs are closed, outward-wound shapes: culling back faces halves triangle setup (an
          // impostor's quad faces the camera whichever way it winds).
          if (g.cull && !impostor) glEnable(GL_CULL_FACE); else glDisable(GL_CULL_FACE);
          const bool pulled = impostor && software;
          glBindVertexArray(impostor ? g.impostor_vao[b] : g.vao[b]);
          const GLsizei index_count = units[static_cast<size_t>(impostor ? kImpostorUnit : g.unit)].index_count;
          auto draw = [&](size_t first, size_t count) {
            if (pulled) DrawPulledImpostors(prog, g.instance_vbo[b], first, count);
            else DrawInstances(index_count, count, first);
          };
          if (transparent_pass || g.cells.empty()) {
            draw(0, static_cast<size_t>(g.count[b]));
            continue;
          }
          // Front to back by cell centre depth (view space looks down -z: larger z is nearer).
          cell_order.resize(g.cells.size());
          for (size_t c = 0; c < g.cells.size(); ++c) {
            cell_order[c] = {view.row(2).head<3>().dot(g.cells[c].center), static_cast<unsigned>(c)};
          }
          std::sort(cell_order.begin(), cell_order.end(), std::greater<>());
          for (const auto& [z, c] : cell_order) {
            const GlyphDraw::Cell& cell = g.cells[c];
            draw(static_cast<size_t>(cell.first), static_cast<size_t>(cell.count));
          }
        }
      }
      glDisable(GL_CULL_FACE);
    }
  }
};

Renderer::Renderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Renderer::~Renderer() = default;

absl::StatusOr<std::unique_ptr<Renderer>> Renderer::Create() {
  auto impl = std::make_unique<Impl>();
  ASSIGN_OR_RETURN(impl->context, EglContext::Create());
  const RendererInfo& info = impl->context->info();
  impl->software = info.platform == "device (software)" || absl::StrContains(info.gl_renderer, "llvmpipe") ||
                   absl::StrContains(info.gl_renderer, "softpipe");
  RETURN_IF_ERROR(impl->Init());
  return std::unique_ptr<Renderer>(new Renderer(std::move(impl)));
}

const RendererInfo& Renderer::info() const { return impl_->context->info(); }
int Renderer::max_image_side() const { return impl_->max_side; }

absl::StatusOr<std::unique_ptr<PreparedScene>> Renderer::Prepare(const Scene& scene) {
  ASSIGN_OR_RETURN(auto prepared, UploadScene(scene, impl_->units));
  const GLenum err = glGetError();
  if (err != GL_NO_ERROR) return absl::ResourceExhaustedError("uploading the scene failed: " + GlErrorName(err));
  return std::unique_ptr<PreparedScene>(std::move(prepared));
}

absl::StatusOr<Frame> Renderer::Render(const Scene& scene, const Camera& camera, const RenderSettings& settings) {
  // Check the size before uploading anything.
  if (settings.width < 1 || settings.height < 1 || settings.width > impl_->max_side || settings.height > impl_->max_side) {
    return absl::InvalidArgumentError(absl::StrFormat("image size %dx%d is out of range: each side must be in [1, %d]",
                                                      settings.width, settings.height, impl_->max_side));
  }
  ASSIGN_OR_RETURN(auto prepared, Prepare(scene));
  return Render(*prepared, camera, settings);
}

absl::StatusOr<Frame> Renderer::Render(const PreparedScene& base, const Camera& cam, const RenderSettings& s) {
  Impl& im = *impl_;
  const auto& scene = static_cast<const PreparedSceneImpl&>(base);
  const int w = s.width, h = s.height;
  if (w < 1 || h < 1 || w > im.max_side || h > im.max_side) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "image size %dx%d is out of range: each side must be in [1, %d] (min of %d and the GL limits)", w, h,
        im.max_side, kMaxImageSide));
  }
  if (!std::isfinite(cam.distance) || !cam.pivot.allFinite() || !std::isfinite(cam.azimuth_deg) ||
      !std::isfinite(cam.elevation_deg) || !std::isfinite(cam.fov_y_deg) || cam.fov_y_deg <= 0 ||
      cam.fov_y_deg >= 180 || !(cam.ortho_height > 0) || !cam.up.allFinite() || cam.up.squaredNorm() == 0) {
    return absl::InvalidArgumentError("camera has a non-finite or out-of-range field (fov_y_deg must be in (0, 180), "
                                      "ortho_height > 0, up non-zero)");
  }
  const int samples = s.msaa_samples > 1 ? std::min(s.msaa_samples, im.max_samples) : 0;
  RETURN_IF_ERROR(im.EnsureTargets(w, h, samples));
  const Targets& t = im.targets;

  // Near / far from the scene box in view space, so depth precision follows the scene.
  // (common/view: the visibility rays clip to the same range.)
  const view::DepthRange depth = view::FitDepthRange(cam, scene.bounds_min(), scene.bounds_max());
  const float z_near = depth.z_near, z_far = depth.z_far;
  const float aspect = static_cast<float>(w) / static_cast<float>(h);
  const Eigen::Matrix4f view = cam.ViewMatrix();
  const Eigen::Matrix4f proj = cam.ProjectionMatrix(aspect, z_near, z_far);
  const Eigen::Vector2f range(z_near, z_far);

  glViewport(0, 0, w, h);
  glDisable(GL_CULL_FACE);  // two-sided lighting: back faces are shaded, not culled
  glBindFramebuffer(GL_FRAMEBUFFER, samples > 1 ? t.ms_fbo : t.fbo);
  glDisable(GL_BLEND);
  glDisable(GL_DEPTH_TEST);
  glDepthMask(GL_TRUE);
  if (s.background_top == s.background_bottom) {  // a plain clear is cheaper than a full-screen pass
    glClearColor(s.background_top[0], s.background_top[1], s.background_top[2], 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  } else {
    glClear(GL_DEPTH_BUFFER_BIT);
    glUseProgram(im.bg_prog);
    SetUniform(im.bg_prog, "u_top", s.background_top);
    SetUniform(im.bg_prog, "u_bottom", s.background_bottom);
    glBindVertexArray(im.empty_vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
  }

  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  if (samples > 1) glEnable(GL_MULTISAMPLE);
  // Shading rate per object (shading_rate.h): per-vertex lighting where triangles are tiny on screen.
  std::vector<bool> vertex_lit;
  vertex_lit.reserve(scene.meshes.size() + scene.glyphs.size());
  im.subpixel_cull.clear();
  for (const MeshDraw& m : scene.meshes) {
    const Extent& e = m.extent;
    const Lighting mode = e.vertex_lighting_ok || s.lighting == Lighting::kPerVertex ? s.lighting : Lighting::kPerPixel;
    const double ppu = PixelsPerUnit(e.lo, e.hi, view, proj, h);
    vertex_lit.push_back(UseVertexLighting(mode, e.mean_triangle_area, ppu));
    im.subpixel_cull.push_back(s.subpixel_culling && samples <= 1 && m.cull_ibo != 0 &&
                               e.mean_triangle_area * ppu * ppu <= kSubpixelCullMaxPixels);
  }
  im.culled_triangles = 0;
  im.unflushed = 0;
  im.flush_triangles = im.software ? s.software_flush_triangles : 0;
  im.impostors.clear();
  for (const GlyphDraw& g : scene.glyphs) {
    using Impostors = RenderSettings::Impostors;
    const bool can = g.impostor_vao[0] != 0 || g.impostor_vao[1] != 0;
    const bool dense = static_cast<size_t>(g.count[0]) + static_cast<size_t>(g.count[1]) >= kLowDetailInstances;
    const double length_px = g.mean_length * PixelsPerUnit(g.lo, g.hi, view, proj, h);
    // On a software rasterizer, dense sets of short arrows take the interpolated depth and with it
    // the early depth test (renderer.h); others, and every set on a GPU (which tests depth early
    // whatever the shader writes, given depth_greater), keep the exact ray-cast depth.
    const bool short_dense = dense && length_px <= kImpostorMaxPixels;
    const bool interpolated = short_dense && !s.exact_impostor_depth && im.software;
    const bool use = can && (s.glyph_impostors == Impostors::kAlways || (s.glyph_impostors == Impostors::kAuto && short_dense));
    using Depth = Impl::ImpostorDepth;
    im.impostors.push_back(!use ? Depth::kNone : interpolated ? Depth::kInterpolated : Depth::kRayCast);
  }
  im.DrawItems(scene, false, view, proj, cam, range, s, vertex_lit);
  if (samples > 1) {
    glBlitNamedFramebuffer(t.ms_fbo, t.fbo, 0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT, GL_NEAREST);
  }

  glBindVertexArray(im.empty_vao);
  if (s.silhouettes) {
    glBindFramebuffer(GL_FRAMEBUFFER, t.color_fbo);
    glDisable(GL_DEPTH_TEST);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glUseProgram(im.edge_prog);
    SetUniform(im.edge_prog, "u_depth_range", range);
    SetUniform(im.edge_prog, "u_ortho", cam.projection == Projection::kOrthographic ? 1 : 0);
    SetUniform(im.edge_prog, "u_offset", std::max(1, s.silhouette_px));
    SetUniform(im.edge_prog, "u_threshold", std::max(s.silhouette_threshold, 1e-5f));
    SetUniform(im.edge_prog, "u_edge_color", s.silhouette_color);
    glBindTextureUnit(0, t.depth_tex);
    glBindVertexArray(im.empty_vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
  }

  if (scene.has_transparent) {
    RETURN_IF_ERROR(im.EnsureOitPrograms());
    // Weighted blended OIT: one unsorted pass into accum (sum of w*premultiplied colour) and
    // revealage (product of 1 - alpha), depth-tested against the opaque depth, then one resolve.
    glBindFramebuffer(GL_FRAMEBUFFER, t.oit_fbo);
    const float zero[4] = {0, 0, 0, 0}, one[4] = {1, 1, 1, 1};
    glClearBufferfv(GL_COLOR, 0, zero);
    glClearBufferfv(GL_COLOR, 1, one);
    glEnable(GL_DEPTH_TEST);
    glDepthMask(GL_FALSE);
    glEnable(GL_BLEND);
    glBlendFunci(0, GL_ONE, GL_ONE);
    glBlendFunci(1, GL_ZERO, GL_ONE_MINUS_SRC_COLOR);
    im.DrawItems(scene, true, view, proj, cam, range, s, vertex_lit);
    glDepthMask(GL_TRUE);
    glDisable(GL_DEPTH_TEST);
    glBindFramebuffer(GL_FRAMEBUFFER, t.color_fbo);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glUseProgram(im.composite_prog);
    glBindTextureUnit(0, t.accum_tex);
    glBindTextureUnit(1, t.reveal_tex);
    glBindVertexArray(im.empty_vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
  }
  glDisable(GL_BLEND);

  Frame frame;
  frame.culled_triangles = im.culled_triangles;
  frame.view = view;
  frame.projection = proj;
  frame.image.width = w;
  frame.image.height = h;
  frame.image.rgba.resize(static_cast<size_t>(w) * static_cast<size_t>(h) * 4);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, t.fbo);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, frame.image.rgba.data());
  // GL rows are bottom-up: flip in place to top row first.
  const size_t row = static_cast<size_t>(w) * 4;
  std::vector<std::uint8_t> tmp(row);
  for (int y = 0; y < h / 2; ++y) {
    std::uint8_t* a = &frame.image.rgba[static_cast<size_t>(y) * row];
    std::uint8_t* b = &frame.image.rgba[static_cast<size_t>(h - 1 - y) * row];
    std::memcpy(tmp.data(), a, row);
    std::memcpy(a, b, row);
    std::memcpy(b, tmp.data(), row);
  }
  if (s.read_depth) {
    std::vector<float> depth_rows(static_cast<size_t>(w) * static_cast<size_t>(h));
    glReadPixels(0, 0, w, h, GL_DEPTH_COMPONENT, GL_FLOAT, depth_rows.data());
    frame.depth.resize(depth_rows.size());
    for (int y = 0; y < h; ++y) {
      std::memcpy(&frame.depth[static_cast<size_t>(y) * w], &depth_rows[static_cast<size_t>(h - 1 - y) * w],
                  static_cast<size_t>(w) * sizeof(float));
    }
  }
  const GLenum err = glGetError();
  if (err != GL_NO_ERROR) return absl::InternalError("GL error while rendering: " + GlErrorName(err));
  im.last_view_proj_inv = (proj * view).inverse();
  im.has_frame = true;
  if (!scene.legends.empty()) {
    const Rgba bg = 0.5f * (s.background_top + s.background_bottom);
    const float luminance = 0.2126f * bg[0] + 0.7152f * bg[1] + 0.0722f * bg[2];
    DrawLegends(frame.image, scene.legends, luminance < 0.45f);
  }
  return frame;
}

std::optional<Eigen::Vector3f> Renderer::Pick(int x, int y) {
  Impl& im = *impl_;
  const Targets& t = im.targets;
  if (!im.has_frame || x < 0 || y < 0 || x >= t.width || y >= t.height) return std::nullopt;
  const int gl_y = t.height - 1 - y;
  float d = 1.0f;
  glBindFramebuffer(GL_READ_FRAMEBUFFER, t.fbo);
  glReadPixels(x, gl_y, 1, 1, GL_DEPTH_COMPONENT, GL_FLOAT, &d);
  if (glGetError() != GL_NO_ERROR || !(d < 1.0f)) return std::nullopt;
  const Eigen::Vector4f ndc(2.0f * (static_cast<float>(x) + 0.5f) / static_cast<float>(t.width) - 1.0f,
                            2.0f * (static_cast<float>(gl_y) + 0.5f) / static_cast<float>(t.height) - 1.0f,
                            2.0f * d - 1.0f, 1.0f);
  const Eigen::Vector4f p = im.last_view_proj_inv * ndc;
  if (!(std::abs(p.w()) > 0)) return std::nullopt;
  return Eigen::Vector3f(p.head<3>() / p.w());
}

std::pair<Vec3f, Vec3f> SceneBounds(const Scene& scene) {
  Vec3f lo = Vec3f::Constant(std::numeric_limits<float>::max());
  Vec3f hi = Vec3f::Constant(std::numeric_limits<float>::lowest());
  auto add = [&](const Vec3f& p, float pad) {
    if (!p.allFinite()) return;
    lo = lo.cwiseMin(p - Vec3f::Constant(pad));
    hi = hi.cwiseMax(p + Vec3f::Constant(pad));
  };
  for (const auto& m : scene.meshes) for (const auto& p : m.positions) add(p, 0);
  for (const auto& pl : scene.polylines) {
    const float pad = pl.style == LineStyle::kLitLine ? 0.0f : 0.5f * pl.width;
    for (const auto& l : pl.lines) for (const auto& p : l) add(p, pad);
  }
  for (const auto& g : scene.glyphs) {
    for (const auto& i : g.instances) {
      float e = i.scale.cwiseAbs().maxCoeff();
      if (g.kind == GlyphKind::kBoxPlot) e = std::max({e, std::abs(i.params[0]), std::abs(i.params[2]), std::abs(i.params[3])});
      add(i.position, (g.kind == GlyphKind::kArrow || g.kind == GlyphKind::kStrainEllipsoid) ? e : 0.5f * e);
    }
  }
  if (lo.x() > hi.x()) return {Vec3f::Constant(-1), Vec3f::Constant(1)};
  return {lo, hi};
}

}  // namespace clearflow::render
