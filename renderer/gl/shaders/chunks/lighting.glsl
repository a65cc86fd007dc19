// The fixed-function lighting model (OpenGL 2.1 spec, section 2.14.1), in eye coordinates:
//   c = e_cm + a_cm * a_cs + sum_i att_i * spot_i * (a_cm * a_cli + (n . VP_i) d_cm * d_cli
//                                                    + f_i (n . h_i)^s_rm s_cm * s_cli)
// u_lights packs 7 vec4 per light: position (eye space, homogeneous; a unit direction when
// w = 0), ambient, diffuse, specular, (spot direction xyz, cos cutoff or -2 for no spot),
// (k0, k1, k2, spot exponent), and the half vector of a directional light for the infinite
// viewer, which (as in fixed-function OpenGL) is the same for every vertex.
#if LIGHTING
uniform vec4 u_material[5];  // ambient, diffuse, specular, emission, (shininess, 0, 0, 0)
uniform vec4 u_global_ambient;
uniform vec3 u_eye_pos;  // the eye in the lighting frame (the origin in eye space)
uniform vec3 u_eye_dir;  // the infinite viewer's direction (0, 0, 1) in the lighting frame
  #if NUM_LIGHTS > 0
uniform vec4 u_lights[7 * NUM_LIGHTS];
  #endif

vec4 light_model(vec3 P, vec3 n, vec4 color) {
  #if COLOR_MATERIAL
    vec4 a_cm = color;  // GL_AMBIENT_AND_DIFFUSE
    vec4 d_cm = color;
  #else
    vec4 a_cm = u_material[0];
    vec4 d_cm = u_material[1];
  #endif
    vec4 s_cm = u_material[2];
    float shin = u_material[4].x;
    vec3 c = u_material[3].rgb + a_cm.rgb * u_global_ambient.rgb;
  #if NUM_LIGHTS > 0
  #if LOCAL_VIEWER
    vec3 to_eye = normalize(u_eye_pos - P);
  #else
    vec3 to_eye = u_eye_dir;
  #endif
    for (int k = 0; k < NUM_LIGHTS; ++k) {
        vec4 lp = u_lights[7 * k];
        vec3 VP = lp.xyz;
        float att = 1.0;
  #if POSITIONAL
        vec4 att_exp = u_lights[7 * k + 5];
        bool positional = lp.w != 0.0;
        if (positional) {
            vec3 d = lp.xyz / lp.w - P;
            float dist = length(d);
            VP = d / dist;
            att = 1.0 / (att_exp.x + att_exp.y * dist + att_exp.z * dist * dist);
        }
  #endif
        float sp = 1.0;
  #if SPOTS
        vec4 spot = u_lights[7 * k + 4];
        if (spot.w > -1.5) {
            float cs = dot(-VP, spot.xyz);
            sp = cs < spot.w ? 0.0 : pow(max(cs, 0.0), u_lights[7 * k + 5].w);
        }
  #endif
        float ndl = max(dot(n, VP), 0.0);
        vec3 term = a_cm.rgb * u_lights[7 * k + 1].rgb + ndl * d_cm.rgb * u_lights[7 * k + 2].rgb;
        if (ndl > 0.0) {
  #if SPECULAR_PHONG
            float s = max(dot(reflect(-VP, n), to_eye), 0.0);
  #elif LOCAL_VIEWER
            float s = max(dot(n, normalize(VP + to_eye)), 0.0);
  #else
    #if POSITIONAL
            vec3 H = positional ? normalize(VP + to_eye) : u_lights[7 * k + 6].xyz;
    #else
            vec3 H = u_lights[7 * k + 6].xyz;
    #endif
            float s = max(dot(n, H), 0.0);
  #endif
            float f = shin == 0.0 ? 1.0 : pow(s, shin);
            term += f * s_cm.rgb * u_lights[7 * k + 3].rgb;
        }
        c += att * sp * term;
    }
  #endif
    return vec4(clamp(c, 0.0, 1.0), d_cm.a);
}
#endif
