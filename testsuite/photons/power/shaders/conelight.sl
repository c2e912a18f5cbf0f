/* conelight: a point light at the shader's origin shining down its -y axis within a cone
 * of half-angle "angle" radians, with no falloff across it: its radiant intensity is
 * "intensity" within the cone and nothing outside, so its power is exactly
 * intensity * 2 pi (1 - cos angle). */
light
conelight(float intensity = 1; float angle = 0.3)
{
    illuminate(point "shader" (0, 0, 0), vector "shader" (0, -1, 0), angle) {
        Cl = intensity / (L . L);
    }
}
