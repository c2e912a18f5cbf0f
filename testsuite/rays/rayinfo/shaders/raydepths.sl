/* Colours a surface by the ray it is shaded for: red its depth, green its level, blue
 * whether a shadow ray, and a half more where the ray's label is "mirror". */
surface raydepths()
{
    float depth = -1;
    string label = "unasked";
    rayinfo("depth", depth);
    rayinfo("label", label);
    Ci = color(depth, raylevel(), isshadowray() + (label == "mirror" ? 0.5 : 0));
    Oi = 1;
}
