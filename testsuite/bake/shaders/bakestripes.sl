/* bakestripes: the pattern of stripes (stripes.sl), shaded and handed to bake() at each
 * point's (s, t), PRMan's shadeop for texture baking. */
surface
bakestripes(string bakefile = "")
{
    color c = color(0.5 + 0.5 * sin(2 * PI * s), t, 0.5 + 0.5 * sin(12 * PI * s) * cos(8 * t));
    bake(bakefile, s, t, c);
    Ci = c;
    Oi = 1;
}
