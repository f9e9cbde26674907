#pragma once
// GLSL 3.30 core sources of the renderer's two programs.
namespace marionette::shaders {

// Points and lines with per-vertex colour and point size: the grid, the bones, the joints and their axes.
extern const char* const kLinesVertex;
extern const char* const kLinesFragment;

// The skin: skinned on the CPU (vertices uploaded every frame) or here, by linear blend or dual quaternions
// from the joint palette, a texture buffer of kPaletteTexels RGBA32F texels per joint (Renderer fills it):
//   0-2  the rows of M_i = T_i B_i^-1 (3x4)
//   3-4  M_i's rigid part as a unit dual quaternion: real x y z w, dual x y z w
//   5-7  the rows of M_i's stretch S_i (3x3, identity for a rigid joint; w unused), read only where some
//        joint is not rigid (u_stretch)
//   8    the joint's colour for the weight view
// Transform feedback can capture v_position and v_normal, the skinned vertex in model space.
inline constexpr int kPaletteTexels = 9;
extern const char* const kSkinVertex;
extern const char* const kSkinFragment;

}  // namespace marionette::shaders
