    {
#if WORLD_SPACE
        float z = abs(dot(u_view_z, vec4(v_eye, 1.0)));  // OpenGL's fog distance: |eye z|
#else
        float z = abs(v_eye.z);  // OpenGL's fog distance approximation: |eye z|
#endif
#if FOG == 1
        float f = (u_fog.y - z) / (u_fog.y - u_fog.x);
#elif FOG == 2
        float f = exp(-u_fog.z * z);
#else
        float f = exp(-(u_fog.z * z) * (u_fog.z * z));
#endif
        f = clamp(f, 0.0, 1.0);
        c.rgb = mix(u_fog_color.rgb, c.rgb, f);
    }
