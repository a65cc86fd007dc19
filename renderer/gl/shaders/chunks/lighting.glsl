// The fixed-function lighting model (OpenGL 2.1 spec, section 2.14.1), in eye coordinates:
//   c = e_cm + a_cm * a_cs + sum_i att_i * spot_i * (a_cm * a_cli + (n . VP_i) d_cm * d_cli
//                                                    + f_i (n . h_i)^s_rm s_cm * s_cli)
// u_lights packs 7 vec4 per light: position (eye space, homogeneous; a unit direction when
// w = 0), ambient, diffuse, specular, (spot direction xyz, cos cutoff or -2 for no spot),
// (k0, k1, k2, spot exponent), and the half vector of a directional light for the infinite
// viewer, which (as in fixed-function OpenGL) is the same for every vertex.  As Mesa's own
// fixed-function shaders do, the products of material and light colours that do not vary per
// vertex are made once on the CPU (features/lighting.py): the ambient, diffuse and specular
// rows are a_cm * a_cli, d_cm * d_cli and s_cm * s_cli, and u_base is e_cm + a_cm * a_cs with
// the diffuse alpha; with COLOR_MATERIAL the colour is a_cm = d_cm, so those rows hold the
// light's own ambient and diffuse and the colour multiplies their sums here.
#if LIGHTING
uniform vec4 u_base;            // e_cm + a_cm * a_cs, d_cm alpha (COLOR_MATERIAL: e_cm)
uniform vec4 u_global_ambient;  // a_cs (read with COLOR_MATERIAL)
uniform float u_shininess;
uniform vec3 u_eye_pos;  // the eye in the lighting frame (the origin in eye space)
uniform vec3 u_eye_dir;  // the infinite viewer's direction (0, 0, 1) in the lighting frame
  #if NUM_LIGHTS > 0
uniform vec4 u_lights[7 * NUM_LIGHTS];
  #endif
  #if TWO_SIDED
// the back material (glMaterial(GL_BACK)): its base, shininess and, per light, the rows
// a_cm * a_cli, d_cm * d_cli, s_cm * s_cli with the back material's reflectances
uniform vec4 u_back_base;
uniform float u_back_shininess;
    #if NUM_LIGHTS > 0
uniform vec4 u_back_lights[3 * NUM_LIGHTS];
    #endif
  #endif

// row r (1 ambient, 2 diffuse, 3 specular) of light k for the front or (two-sided) the back
vec3 light_row(int k, int r, bool back) {
  #if TWO_SIDED && NUM_LIGHTS > 0
    if (back) return u_back_lights[3 * k + r - 1].rgb;
  #endif
  #if NUM_LIGHTS > 0
    return u_lights[7 * k + r].rgb;
  #else
    return vec3(0.0);
  #endif
}

// the colour of the front (back false) or, with two-sided lighting, the back (back true,
// n already reversed) material
vec4 light_model(vec3 P, vec3 n, vec4 color, bool back) {
  #if TWO_SIDED
    vec4 base = back ? u_back_base : u_base;
    float shininess = back ? u_back_shininess : u_shininess;
  #else
    vec4 base = u_base;
    float shininess = u_shininess;
  #endif
    vec3 c = base.rgb;
  #if COLOR_MATERIAL
    vec3 amb = u_global_ambient.rgb;  // sums of the light reaching the surface, times the
    vec3 dif = vec3(0.0);             // colour (GL_AMBIENT_AND_DIFFUSE) at the end
    float alpha = color.a;
  #else
    float alpha = base.a;
  #endif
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
        vec3 spec = vec3(0.0);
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
            float f = shininess == 0.0 ? 1.0 : pow(s, shininess);
            spec = f * light_row(k, 3, back);
        }
        float w = att * sp;
  #if COLOR_MATERIAL
        amb += w * light_row(k, 1, back);
        dif += (w * ndl) * light_row(k, 2, back);
        c += w * spec;
  #else
        c += w * (light_row(k, 1, back) + ndl * light_row(k, 2, back) + spec);
  #endif
    }
  #endif
  #if COLOR_MATERIAL
    c += color.rgb * (amb + dif);
  #endif
    return vec4(clamp(c, 0.0, 1.0), alpha);
}
#endif
