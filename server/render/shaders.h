// GLSL 4.50 sources. Lighting: Blinn-Phong, two-sided (the normal is turned towards the viewer), a
// key light near the view direction plus a weak fill; all in view space. Transparent fragments go to
// weighted blended OIT targets (McGuire & Bavoil 2013) in the OIT builds.
//
// Programs are assembled as "#version 450 core" + defines + snippets + body (renderer.cc); every
// program that draws scene objects has an OIT 0 (opaque pass) and OIT 1 (translucent pass) build.
// kShading (lighting + colour map, used by vertex and fragment stages alike, so per-vertex and
// per-pixel lighting are the same formula), kFragmentCommon (OIT output), then the stage body.
// Mesh programs come in two variants: VERTEX_LIT 0 lights every fragment, VERTEX_LIT 1 lights the
// vertices and interpolates the colour. The renderer picks the latter only where the triangles are
// about a pixel or smaller on screen (shading_rate.h), where both give the same image. Glyph
// programs: RIGID 1 (arrows, vorticity rings, strain ellipsoids) skips the box-plot part placement.
#pragma once

namespace clearflow::render::shaders {

inline constexpr const char* kVersion = "#version 450 core\n";

// Lighting and colour mapping shared by all stages.
inline constexpr const char* kShading = R"(
uniform int u_ortho;
uniform vec3 u_material;      // ambient, specular, shininess
uniform int u_use_map;
uniform vec4 u_color;
uniform vec2 u_range;
// The colour map as 256 RGBA entries in a uniform block: one constant-buffer gather per lookup in
// any stage (a texture fetch costs far more on llvmpipe, and the vertex-lit path maps per vertex).
layout(std140, binding = 1) uniform ColorMapTable { vec4 u_map_table[256]; };

const vec3 kKeyLight = normalize(vec3(-0.35, 0.45, 1.0));
const vec3 kFillLight = normalize(vec3(0.6, -0.3, 0.5));

vec3 ViewDir(vec3 pos) { return u_ortho != 0 ? vec3(0, 0, 1) : normalize(-pos); }

// Flat colour, or the scalar through the colour map: linear between the 256 entries (what a linear
// 1D texture sampled at (t * 255 + 0.5) / 256 returns).
vec3 BaseColor(float scalar) {
  if (u_use_map == 0) return u_color.rgb;
  float span = u_range.y - u_range.x;
  float t = span > 0.0 ? clamp((scalar - u_range.x) / span, 0.0, 1.0) : 0.5;
  float x = t * 255.0;
  int i = min(int(x), 254);
  return mix(u_map_table[i].rgb, u_map_table[i + 1].rgb, x - float(i));
}

// Two-sided Blinn-Phong with unit view direction v (towards the eye): the normal is turned towards
// the viewer, which lights the back side of a surface like its front and also fixes interpolated
// normals that face away at silhouettes.
vec3 Shade(vec3 base, vec3 normal, vec3 v) {
  vec3 n = normalize(normal);
  if (dot(n, v) < 0.0) n = -n;
  float kd = max(dot(n, kKeyLight), 0.0);
  float kf = max(dot(n, kFillLight), 0.0);
  vec3 h = normalize(kKeyLight + v);
  float ks = kd > 0.0 ? pow(max(dot(n, h), 0.0), u_material.z) : 0.0;
  return base * (u_material.x + 0.75 * kd + 0.2 * kf) + u_material.y * ks;
}
)";

// Fragment output: opaque colour, or (OIT 1) OIT accumulation + revealage. A compile-time switch:
// llvmpipe evaluates both sides of a branch on a uniform, so the opaque pass would pay the OIT math.
inline constexpr const char* kFragmentCommon = R"(
uniform vec2 u_depth_range;   // near, far (view-space distances)
uniform vec2 u_viewport;
uniform vec2 u_ndc_to_view;   // (1 / P00, 1 / P11) of the projection P
uniform vec2 u_depth_coeffs;  // (P22, P23)
layout(location = 0) out vec4 o_color;
layout(location = 1) out vec4 o_reveal;

// View direction and depth of this fragment from its window coordinates, with no position varying
// (a software rasterizer sets up every varying per triangle) and no matrix product. Perspective:
// the view-space point is -z (ndc.x / P00, ndc.y / P11, -1), so the direction to the eye does not
// depend on the depth; z = -P23 / (ndc.z + P22). Orthographic: z = (ndc.z - P23) / P22.
vec3 FragViewDir() {
  if (u_ortho != 0) return vec3(0, 0, 1);
  vec2 ndc = gl_FragCoord.xy / u_viewport * 2.0 - 1.0;
  return normalize(vec3(-ndc * u_ndc_to_view, 1.0));
}
float FragViewZ() {
  float zn = gl_FragCoord.z * 2.0 - 1.0;
  return u_ortho != 0 ? (zn - u_depth_coeffs.y) / u_depth_coeffs.x : -u_depth_coeffs.y / (zn + u_depth_coeffs.x);
}

#if !OIT
void Emit(vec3 rgb, float alpha) { o_color = vec4(rgb, 1.0); }
void Emit(vec3 rgb, float alpha, float view_z) { o_color = vec4(rgb, 1.0); }
#else
void Emit(vec3 rgb, float alpha, float view_z) {
  // Weight: McGuire & Bavoil 2013 eq. (10) on a normalized linear depth in [0, 1]; the 3e2 cap
  // keeps the RGBA16F accumulation far from overflow for hundreds of layers.
  float zn = clamp((-view_z - u_depth_range.x) / max(u_depth_range.y - u_depth_range.x, 1e-6), 0.0, 1.0);
  float w = alpha * clamp(3e2 * pow(1.0 - zn, 3.0), 1e-2, 3e2);
  o_color = vec4(rgb * alpha, alpha) * w;
  o_reveal = vec4(alpha);
}
void Emit(vec3 rgb, float alpha) { Emit(rgb, alpha, FragViewZ()); }
#endif
)";

inline constexpr const char* kMeshVertex = R"(
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in float a_scalar;
layout(location = 3) in float a_alpha;  // per-vertex opacity (1 for most meshes)
uniform mat4 u_view;
uniform mat4 u_proj;
out float v_alpha;
#if VERTEX_LIT
out vec3 v_rgb;
#else
out vec3 v_normal;
out float v_scalar;
#endif
void main() {
  vec4 p = u_view * vec4(a_pos, 1.0);
  v_alpha = a_alpha;
#if VERTEX_LIT
  v_rgb = Shade(BaseColor(a_scalar), mat3(u_view) * a_normal, ViewDir(p.xyz));
#else
  v_normal = mat3(u_view) * a_normal;
  v_scalar = a_scalar;
#endif
  gl_Position = u_proj * p;
}
)";

inline constexpr const char* kMeshFragment = R"(
in float v_alpha;
#if VERTEX_LIT
in vec3 v_rgb;
#else
in vec3 v_normal;
in float v_scalar;
#endif
uniform float u_opacity;
void main() {
#if VERTEX_LIT
  Emit(v_rgb, u_opacity * u_color.a * v_alpha);
#else
  Emit(Shade(BaseColor(v_scalar), v_normal, FragViewDir()), u_opacity * u_color.a * v_alpha);
#endif
}
)";

// Per-instance inputs of every glyph vertex stage (prepared_scene.cc GlyphVao, binding 1), and
// the scale guard against zero (the normal transform divides by it). Prepended to the stage.
inline constexpr const char* kGlyphInstance = R"(
layout(location = 3) in vec3 i_pos;
layout(location = 4) in vec3 i_rot0;
layout(location = 5) in vec3 i_rot1;
layout(location = 6) in vec3 i_rot2;
layout(location = 7) in vec3 i_scale;
layout(location = 8) in vec4 i_color;
layout(location = 9) in vec4 i_params;
uniform mat4 u_view;
uniform mat4 u_proj;
vec3 SafeScale(vec3 s) { return sign(s + 1e-30) * max(abs(s), vec3(1e-6)); }
void LoadInstance() {}
)";

// The same inputs pulled from the instance buffer (bound as a storage buffer, renderer.cc
// DrawPulledImpostors) by gl_VertexID: 4 vertices per instance, the quad corner in the low two bits
// (the order of BuildImpostorQuad). Why: llvmpipe's instanced draws run its whole vertex pipeline
// once per instance (a few vertices, an allocation and a setup pass each); a plain indexed draw of
// all the quads shades them in wide batches.
inline constexpr const char* kGlyphPulledInstance = R"(
layout(std430, binding = 0) readonly buffer Instances { float u_inst[]; };
uniform int u_inst_base;  // float index of the chunk's first instance in the bound range
vec3 i_pos, i_rot0, i_rot1, i_rot2, i_scale, a_pos;
vec4 i_color, i_params;
uniform mat4 u_view;
uniform mat4 u_proj;
vec3 SafeScale(vec3 s) { return sign(s + 1e-30) * max(abs(s), vec3(1e-6)); }
vec3 InstVec3(int o) { return vec3(u_inst[o], u_inst[o + 1], u_inst[o + 2]); }
void LoadInstance() {
  int o = u_inst_base + (gl_VertexID >> 2) * INSTANCE_FLOATS;
  i_pos = InstVec3(o);
  i_rot0 = InstVec3(o + 3);
  i_rot1 = InstVec3(o + 6);
  i_rot2 = InstVec3(o + 9);
  i_scale = InstVec3(o + 12);
  i_color = vec4(InstVec3(o + 15), u_inst[o + 18]);
  i_params = vec4(InstVec3(o + 19), u_inst[o + 22]);
  a_pos = vec3((gl_VertexID & 1) != 0 ? 1.0 : -1.0, (gl_VertexID & 2) != 0 ? 1.0 : -1.0, 0.0);
}
)";

inline constexpr const char* kGlyphVertex = R"(
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_part_tint;
out vec3 v_normal;
flat out vec4 v_color;  // tint applied; constant per triangle (one part), so flat: no interpolation setup
#if HATCH
out vec3 v_local;
flat out vec4 v_params;
#endif
void main() {
  vec3 s = SafeScale(i_scale);
#if RIGID                     // plain anisotropic scale
  vec3 p = a_pos * s;
  vec3 ns = 1.0 / s;
#else
  int part = int(a_part_tint.x + 0.5);
  vec3 p = a_pos;
  vec3 ns;
  if (part == 0) {            // rigid: plain anisotropic scale
    p *= s;
    ns = 1.0 / s;
  } else {                    // box-plot parts: lateral scale, heights from params
    vec3 lateral = vec3(s.x, s.y, s.x);
    ns = 1.0 / lateral;
    if (part == 4) {          // IQR cylinder: z in [0, 1] -> [q1, q3]
      p.xy *= s.xy;
      p.z = mix(i_params.z, i_params.w, a_pos.z);
      ns.z = 1.0;
    } else {
      p *= lateral;
      if (part == 1) p.z += i_params.x;
      if (part == 2) p.z -= i_params.x;
      if (part == 3) p.z += i_params.y;
    }
  }
#endif
  mat3 r = mat3(i_rot0, i_rot1, i_rot2);
  vec3 world = r * p + i_pos;
  vec4 pv = u_view * vec4(world, 1.0);
  v_normal = mat3(u_view) * (r * (a_normal * ns));
  v_color = vec4(mix(vec3(0.06), i_color.rgb, a_part_tint.y), i_color.a);
#if HATCH
  v_local = a_pos;
  v_params = i_params;
#endif
  gl_Position = u_proj * pv;
}
)";

inline constexpr const char* kGlyphFragment = R"(
in vec3 v_normal;
flat in vec4 v_color;
#if HATCH
in vec3 v_local;
flat in vec4 v_params;
#endif
uniform float u_opacity;
void main() {
  vec3 base = v_color.rgb;
#if HATCH  // strain ellipsoids: rings around compressive axes (a variant: fewer varyings otherwise)
  {
    vec3 p = normalize(v_local);
    for (int i = 0; i < 3; ++i) {
      // Near an axis with lambda < 0 (within ~40 degrees), alternate dark rings every 1/5 of the
      // axis coordinate, so compression reads as a banded cap and expansion stays smooth.
      if (v_params[i] < 0.0 && p[i] * p[i] > 0.5 && fract(abs(p[i]) * 5.0) < 0.5) base *= 0.5;
    }
  }
#endif
  Emit(Shade(base, v_normal, FragViewDir()), v_color.a * u_opacity);
}
)";

// Arrow impostors (kImpostorUnit): the unit arrow of glyph_geometry.h (shaft radius ARROW_SHAFT over
// z in [0, ARROW_NECK], head radius ARROW_HEAD over [ARROW_NECK, 1], both capped at their base),
// ray-cast per pixel. The renderer defines the three from glyph_geometry.h.
// Vertex stage: a quad perpendicular to the direction to the eye that touches the glyph's
// bounding sphere in front and holds the glyph's orthographic shadow on that plane. Every point of
// the glyph lies behind the plane inside the sphere, so it projects onto the plane nearer the sphere
// centre's projection than its own shadow, and the quad is convex: it covers the glyph.
inline constexpr const char* kImpostorVertex = R"(
#if !PULLED
layout(location = 0) in vec3 a_pos;  // quad corner (+-1, +-1, 0)
#endif
uniform vec2 u_viewport;
flat out vec3 v_base;          // view-space arrow base
flat out vec3 v_ax0, v_ax1, v_ax2;  // rows of view -> unit-arrow coordinates
flat out vec4 v_color;
void main() {
  LoadInstance();
  vec3 s = SafeScale(i_scale);
  mat3 vr = mat3(u_view) * mat3(i_rot0, i_rot1, i_rot2);  // unit-arrow axes in view space
  vec3 base = (u_view * vec4(i_pos, 1.0)).xyz;
  vec3 axis = vr[2] * s.z;
  float radius = ARROW_HEAD * max(abs(s.x), abs(s.y));
  vec3 mid = base + 0.5 * axis;
  vec3 e = u_ortho != 0 ? vec3(0.0, 0.0, 1.0) : normalize(-mid);  // towards the eye
  vec3 ap = axis - e * dot(axis, e);
  float lap = length(ap);
  vec3 u = lap > 1e-6 * (abs(s.z) + radius) ? ap / lap
                                           : normalize(cross(e, abs(e.x) < 0.9 ? vec3(1, 0, 0) : vec3(0, 1, 0)));
  vec3 w = cross(e, u);
  float bound = sqrt(0.25 * dot(axis, axis) + radius * radius);
  // In plane coordinates (u along the projected axis, w across) the shadow lies in the shadows of
  // the base disc (shaft radius) and of the head's disc at the neck, and the apex. A disc of radius
  // r about the axis casts an ellipse r wide (along w) and r * k deep (along u), k = |axis . e|
  // (the rotation is orthonormal), so within boxes of those sizes. A trapezoid holds them: the
  // shaft's half-width at the base end, widening linearly to the head radius where the neck's box
  // begins (a rectangle of the head radius when that is no smaller): ~25% fewer fragments than the
  // rectangle for an arrow seen from the side, ~10% fewer again than with square boxes (k = 1).
  float shaft = radius * (ARROW_SHAFT / ARROW_HEAD);
  float k = abs(dot(vr[2], e));
  float ub = -0.5 * lap, un = ub + ARROW_NECK * lap;
  float ul = min(ub - shaft * k, un - radius * k), ur = max(0.5 * lap, un + radius * k);
  float run = (un - radius * k) - ul;
  float wb = shaft, wt = run > 0.0 ? shaft + (radius - shaft) * (ur - ul) / run : 2.0 * radius;
  if (wb + wt >= 2.0 * radius) wb = wt = radius;
  // A quarter pixel of slack against rounding where the quad's edge meets the shadow's.
  float px = 0.25 * 2.0 * (u_ortho != 0 ? 1.0 : length(mid)) / (u_proj[1][1] * u_viewport.y);
  ul -= px; ur += px; wb += px; wt += px;
  bool tip_end = a_pos.x > 0.0;
  vec3 p = mid + e * bound + (tip_end ? ur : ul) * u + a_pos.y * (tip_end ? wt : wb) * w;
  v_base = base;
  v_ax0 = vr[0] / s.x;
  v_ax1 = vr[1] / s.y;
  v_ax2 = vr[2] / s.z;
  v_color = i_color;
  gl_Position = u_proj * vec4(p, 1.0);
#if INTERPOLATED_DEPTH
  // The depth the rasterizer interpolates (the fragment stage writes none, so the depth test runs
  // before it): at each corner, that of the axis, moved towards the eye by the shaft radius, where
  // the corner projects onto the axis on screen (window depth is affine along a line's image),
  // clamped to the base..apex span. Seen end-on (the axis projects shorter than the head is wide)
  // it blends to the nearer end's depth.
  vec3 fb = base + (u_ortho != 0 ? vec3(0.0, 0.0, 1.0) : normalize(-base)) * shaft;
  vec3 apex = base + axis;
  vec3 fa = apex + (u_ortho != 0 ? vec3(0.0, 0.0, 1.0) : normalize(-apex)) * shaft;
  vec4 cb = u_proj * vec4(fb, 1.0), ca = u_proj * vec4(fa, 1.0);
  vec2 sb = cb.xy / cb.w, sd = ca.xy / ca.w - sb;
  float zb = cb.z / cb.w, za = ca.z / ca.w;
  float dd = dot(sd, sd);
  float along = dd > 0.0 ? clamp(dot(gl_Position.xy / gl_Position.w - sb, sd) / dd, 0.0, 1.0) : 0.5;
  float z = mix(min(zb, za), mix(zb, za, along), clamp(lap / (2.0 * radius), 0.0, 1.0));
  gl_Position.z = z * gl_Position.w;
#endif
}
)";

// Fragment stage: the eye ray in unit-arrow coordinates (an affine map keeps the ray parameter),
// nearest hit of shaft, cone, base disc and head annulus; normal back through the transpose.
// INTERPOLATED_DEPTH 0 writes the hit's depth (exact intersections, but llvmpipe 22.3 then tests
// depth after the shader: every covered pixel pays the ray cast); 1 leaves the vertex stage's
// approximation (the axis depth less the shaft radius; up to an arrow's length off where an arrow
// is seen end-on), so that hidden pixels of dense, front-to-back drawn sets are rejected before
// the shader.
inline constexpr const char* kImpostorFragment = R"(
#if !INTERPOLATED_DEPTH
// The hit is never nearer than the quad (in front of the glyph): a GPU may test depth early
// (llvmpipe 22.3 does not: writing depth makes it test after the shader).
layout(depth_greater) out float gl_FragDepth;
#endif
flat in vec3 v_base;
flat in vec3 v_ax0, v_ax1, v_ax2;
flat in vec4 v_color;
uniform float u_opacity;
const float kShaft = ARROW_SHAFT, kHead = ARROW_HEAD, kNeck = ARROW_NECK;
void main() {
  // The eye ray through this pixel's centre, from the window position (not from an interpolated
  // quad point: then the hit does not depend on the quad's shape, and there is no varying to set up).
  vec2 xy = (gl_FragCoord.xy / u_viewport * 2.0 - 1.0) * u_ndc_to_view;
  vec3 ro = u_ortho != 0 ? vec3(xy, 0.0) : vec3(0.0);
  vec3 rd = u_ortho != 0 ? vec3(0.0, 0.0, -1.0) : vec3(xy, -1.0);
  vec3 q = ro - v_base;
  vec3 o = vec3(dot(v_ax0, q), dot(v_ax1, q), dot(v_ax2, q));
  vec3 d = vec3(dot(v_ax0, rd), dot(v_ax1, rd), dot(v_ax2, rd));
  float t = 3.0e38;
  vec3 n = vec3(0.0, 0.0, -1.0);
  // Shaft: x^2 + y^2 = kShaft^2, 0 <= z <= kNeck (nearer root).
  float a = dot(d.xy, d.xy), b = dot(o.xy, d.xy), oo = dot(o.xy, o.xy);
  float disc = b * b - a * (oo - kShaft * kShaft);
  if (disc >= 0.0 && a > 0.0) {
    float th = (-b - sqrt(disc)) / a;
    float z = o.z + th * d.z;
    if (th > 0.0 && z >= 0.0 && z <= kNeck) { t = th; n = vec3(o.xy + th * d.xy, 0.0); }
  }
  // Caps facing -z: the shaft's base disc and the head's base annulus.
  if (d.z != 0.0) {
    float t0 = -o.z / d.z;
    vec2 p0 = o.xy + t0 * d.xy;
    if (t0 > 0.0 && t0 < t && dot(p0, p0) <= kShaft * kShaft) { t = t0; n = vec3(0.0, 0.0, -1.0); }
    float t1 = (kNeck - o.z) / d.z;
    vec2 p1 = o.xy + t1 * d.xy;
    float r1 = dot(p1, p1);
    if (t1 > 0.0 && t1 < t && r1 <= kHead * kHead) { t = t1; n = vec3(0.0, 0.0, -1.0); }
  }
  // Cone: x^2 + y^2 = k^2 (1 - z)^2 with k = kHead / (1 - kNeck), kNeck <= z <= 1.
  const float k2 = (kHead / (1.0 - kNeck)) * (kHead / (1.0 - kNeck));
  float ow = 1.0 - o.z, dw = -d.z;
  float ca = a - k2 * dw * dw, cb = b - k2 * ow * dw, cc = oo - k2 * ow * ow;
  float cd = cb * cb - ca * cc;
  if (cd >= 0.0) {
    float sq = sqrt(cd);
    float r0 = abs(ca) > 1e-12 ? (-cb - sq) / ca : -0.5 * cc / cb;
    float r1 = abs(ca) > 1e-12 ? (-cb + sq) / ca : r0;
    float z0 = o.z + r0 * d.z, z1 = o.z + r1 * d.z;
    if (r0 > 0.0 && r0 < t && z0 >= kNeck && z0 <= 1.0) { t = r0; vec3 h = o + r0 * d; n = vec3(h.xy, k2 * (1.0 - h.z)); }
    if (r1 > 0.0 && r1 < t && z1 >= kNeck && z1 <= 1.0) { t = r1; vec3 h = o + r1 * d; n = vec3(h.xy, k2 * (1.0 - h.z)); }
  }
  if (t > 1.0e38) discard;
  vec3 hit = ro + t * rd;
  vec3 normal = normalize(v_ax0 * n.x + v_ax1 * n.y + v_ax2 * n.z);
  float zn = u_ortho != 0 ? u_depth_coeffs.x * hit.z + u_depth_coeffs.y
                          : (u_depth_coeffs.x * hit.z + u_depth_coeffs.y) / -hit.z;
#if !INTERPOLATED_DEPTH
  gl_FragDepth = 0.5 * zn + 0.5;
#endif
  Emit(Shade(v_color.rgb, normal, ViewDir(hit)), v_color.a * u_opacity, hit.z);
}
)";


inline constexpr const char* kLineVertex = R"(
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_tangent;
layout(location = 2) in float a_scalar;
uniform mat4 u_view;
out vec3 g_pos;
out vec3 g_tangent;
out float g_scalar;
void main() {
  g_pos = (u_view * vec4(a_pos, 1.0)).xyz;
  g_tangent = mat3(u_view) * a_tangent;
  g_scalar = a_scalar;
}
)";

// Expands each segment to a screen-aligned quad `u_width_px` wide.
inline constexpr const char* kLineGeometry = R"(
layout(lines) in;
layout(triangle_strip, max_vertices = 4) out;
in vec3 g_pos[];
in vec3 g_tangent[];
in float g_scalar[];
uniform mat4 u_proj;
uniform vec2 u_viewport;
uniform float u_width_px;
out vec3 v_pos;
out vec3 v_tangent;
out float v_scalar;
out float v_across;
void main() {
  vec4 c0 = u_proj * vec4(g_pos[0], 1.0);
  vec4 c1 = u_proj * vec4(g_pos[1], 1.0);
  vec2 d = (c1.xy / c1.w - c0.xy / c0.w) * u_viewport;
  d = length(d) > 1e-6 ? normalize(d) : vec2(1.0, 0.0);
  vec2 off = vec2(-d.y, d.x) * u_width_px / u_viewport;
  for (int i = 0; i < 2; ++i) {
    vec4 c = i == 0 ? c0 : c1;
    for (int side = -1; side <= 1; side += 2) {
      v_pos = g_pos[i];
      v_tangent = g_tangent[i];
      v_scalar = g_scalar[i];
      v_across = float(side);
      gl_Position = vec4(c.xy + float(side) * off * c.w, c.zw);
      EmitVertex();
    }
  }
  EndPrimitive();
}
)";

// Illuminated lines (Zoeckler, Stalling & Hege 1996): with tangent T the diffuse term is
// sqrt(1 - (L.T)^2) and the specular one (sqrt(1-(L.T)^2) sqrt(1-(V.T)^2) - (L.T)(V.T))^n; a
// cross-band term fakes a round profile.
inline constexpr const char* kLineFragment = R"(
in vec3 v_pos;
in vec3 v_tangent;
in float v_scalar;
in float v_across;
uniform float u_opacity;
void main() {
  vec3 base = BaseColor(v_scalar);
  vec3 t = normalize(v_tangent);
  vec3 v = ViewDir(v_pos);
  float lt = dot(kKeyLight, t), vt = dot(v, t);
  float diff = sqrt(max(1.0 - lt * lt, 0.0));
  float spec = pow(max(diff * sqrt(max(1.0 - vt * vt, 0.0)) - lt * vt, 0.0), u_material.z);
  float round_profile = sqrt(max(1.0 - v_across * v_across, 0.0));
  vec3 rgb = base * (u_material.x + 0.75 * diff) * (0.5 + 0.5 * round_profile) +
             u_material.y * spec * round_profile;
  Emit(rgb, u_opacity * u_color.a, v_pos.z);
}
)";

// Full-screen triangle from gl_VertexID (needs an empty VAO bound).
inline constexpr const char* kFullscreenVertex = R"(#version 450 core
out vec2 v_uv;
void main() {
  vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
  v_uv = p;
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
)";

inline constexpr const char* kBackgroundFragment = R"(#version 450 core
in vec2 v_uv;
uniform vec4 u_top;
uniform vec4 u_bottom;
out vec4 o_color;
void main() { o_color = mix(u_bottom, u_top, clamp(v_uv.y, 0.0, 1.0)); }
)";

// Weighted blended OIT resolve: average colour = accum.rgb / accum.a, coverage = 1 - revealage.
inline constexpr const char* kCompositeFragment = R"(#version 450 core
layout(binding = 0) uniform sampler2D u_accum;
layout(binding = 1) uniform sampler2D u_reveal;
out vec4 o_color;
void main() {
  ivec2 px = ivec2(gl_FragCoord.xy);
  float reveal = texelFetch(u_reveal, px, 0).r;
  if (reveal >= 0.9999) discard;
  vec4 accum = texelFetch(u_accum, px, 0);
  if (any(isinf(accum))) accum.rgb = vec3(accum.a);
  o_color = vec4(accum.rgb / max(accum.a, 1e-5), 1.0 - reveal);
}
)";

// Silhouette / contour edges from depth discontinuities of the opaque pass: the largest relative
// jump in linear depth to the 4 neighbours at u_offset pixels.
inline constexpr const char* kEdgeFragment = R"(#version 450 core
layout(binding = 0) uniform sampler2D u_depth;
uniform vec2 u_depth_range;
uniform int u_ortho;
uniform int u_offset;
uniform float u_threshold;
uniform vec4 u_edge_color;
out vec4 o_color;
float Linear(float d) {
  float n = u_depth_range.x, f = u_depth_range.y;
  if (u_ortho != 0) return n + d * (f - n);
  float z = d * 2.0 - 1.0;
  return 2.0 * n * f / (f + n - z * (f - n));
}
void main() {
  ivec2 px = ivec2(gl_FragCoord.xy);
  ivec2 size = textureSize(u_depth, 0) - 1;
  float c = Linear(texelFetch(u_depth, px, 0).r);
  float m = 0.0;
  const ivec2 dirs[4] = ivec2[](ivec2(1, 0), ivec2(-1, 0), ivec2(0, 1), ivec2(0, -1));
  for (int i = 0; i < 4; ++i) {
    float d = Linear(texelFetch(u_depth, clamp(px + dirs[i] * u_offset, ivec2(0), size), 0).r);
    m = max(m, abs(d - c) / min(d, c));
  }
  float e = smoothstep(u_threshold, 2.0 * u_threshold, m);
  if (e <= 0.0) discard;
  o_color = vec4(u_edge_color.rgb, u_edge_color.a * e);
}
)";

}  // namespace clearflow::render::shaders
