// Texture coordinates: per vertex (glTexCoord) or generated (glTexGen), then the texture
// matrix, interpolated as (s, t, r, q) and divided by q per fragment, as OpenGL does.
uniform vec4 u_object_plane[4];  // GL_OBJECT_PLANE of s, t, r, q
uniform vec4 u_eye_plane[4];     // GL_EYE_PLANE of s, t, r, q, already times M^-1
uniform mat4 u_texture_matrix;   // GL_TEXTURE
#if TEX_ARRAY
layout(location = 12) in float i_layer;  // per instance: the layer of its texture in the array
flat out float v_layer;
#endif
#if TEX_PROJECTIVE
out vec4 v_texcoord;
#else
out vec2 v_texcoord;
#endif
