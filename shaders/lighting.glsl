// Blinn-Phong with two lights, positional (w = 1) or directional (w = 0), and a local or
// infinite viewer (E5, E6). Everything is in eye space (the lights: from the evaluation stage).
uniform mat4 uView;
flat in vec4 vLightEye[2];  // eye space; w = 0: the light shines from this direction
// The lights' and the material's colours never change in relief: a program with the scene's
// state built in (RELIEF_FIXED 1, see surface_common.glsl) has them as constants too, which
// llvmpipe folds into the lighting.
#if RELIEF_FIXED
const vec3 uLightAmbient[2] = vec3[2](vec3(RELIEF_LIGHT_AMBIENT), vec3(RELIEF_LIGHT_AMBIENT));
const vec3 uLightDiffuse[2] = vec3[2](vec3(RELIEF_LIGHT_DIFFUSE), vec3(RELIEF_LIGHT_DIFFUSE));
const vec3 uLightSpecular[2] = vec3[2](vec3(RELIEF_LIGHT_SPECULAR), vec3(RELIEF_LIGHT_SPECULAR));
const vec3 uGlobalAmbient = vec3(RELIEF_GLOBAL_AMBIENT);
const vec3 uMatAmbient = vec3(RELIEF_MAT_AMBIENT);
const vec3 uMatSpecular = vec3(RELIEF_MAT_SPECULAR);
const float uMatShininess = RELIEF_MAT_SHININESS;
#else
uniform vec3 uLightAmbient[2];
uniform vec3 uLightDiffuse[2];
uniform vec3 uLightSpecular[2];
uniform vec3 uGlobalAmbient;
uniform vec3 uMatAmbient;
uniform vec3 uMatSpecular;
uniform float uMatShininess;
#endif
// uLocalViewer comes from surface_common.glsl

vec3 blinnPhong(vec3 posEye, vec3 normalEye, vec3 matDiffuse) {  // normalEye: unit length
    vec3 N = normalEye;
    if (dot(N, posEye) > 0.0) N = -N;  // two-sided: face the side being viewed
    vec3 toEye = normalize(-posEye);
    //@lab E6 The direction to the viewer: toEye with a local viewer (uLocalViewer, key w),
    //@lab E6 else the constant (0, 0, 1).
    vec3 V = uLocalViewer ? toEye : vec3(0.0, 0.0, 1.0);
    //@stub vec3 V = vec3(0.0, 0.0, 1.0);
    //@end

    //@lab E5 Blinn-Phong with both lights vLightEye[0..1] (w = 1 positional: from the light
    //@lab E5 to posEye; w = 0 directional), ambient + diffuse + specular with the half vector.
    vec3 color = uGlobalAmbient * uMatAmbient;
    for (int i = 0; i < 2; ++i) {
        vec4 light = vLightEye[i];
        vec3 L = normalize(light.w == 0.0 ? light.xyz : light.xyz - posEye);
        float NdotL = max(dot(N, L), 0.0);
        color += uLightAmbient[i] * uMatAmbient + uLightDiffuse[i] * matDiffuse * NdotL;
        if (NdotL > 0.0) {
            vec3 H = normalize(L + V);
            color += uLightSpecular[i] * uMatSpecular * pow(max(dot(N, H), 0.0), uMatShininess);
        }
    }
    return color;
    //@stub return uGlobalAmbient * uMatAmbient + 0.6 * matDiffuse;
    //@end
}
