// GLSL 330 core sources of the renderer's programs. The vertex layout is geometry.h's
// (0 position, 1 normal, 2 colour, 3 uv). Not on the replicated path.
#pragma once

namespace imc::render::shaders {

// Per-pixel Blinn-Phong, vertex colours, detail texture or four-material blending
// (thesis §3.5.6), and the cursor disk of thesis §2.3.4.
extern const char* const kLitVertex;
extern const char* const kLitFragment;
// "Shaders off" (thesis §3.3.2): per-vertex lighting of vertex colours, nothing else.
extern const char* const kSimpleVertex;
extern const char* const kSimpleFragment;
// Unlit colour, optionally times a texture (text, markers, shadows, info image, edges).
extern const char* const kUnlitVertex;
extern const char* const kUnlitFragment;
// The outdoor backdrop: sky gradient and a hill silhouette, by view direction.
extern const char* const kSkyVertex;
extern const char* const kSkyFragment;

}  // namespace imc::render::shaders
