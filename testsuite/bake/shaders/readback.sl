/* readback: how far the maps baked from this primitive stray from what it is: in red,
 * the distance between the baked position (object space) and the point; in green, the
 * largest difference between the baked colour and the pattern of stripes; in blue, the
 * angle's cosine between the baked normal and the surface's normal. */
surface
readback(string Pmap = ""; string Cmap = ""; string Nmap = "")
{
    color bp = color texture(Pmap, s, t, "blur", 0);
    point baked = point(comp(bp, 0), comp(bp, 1), comp(bp, 2));
    point here = transform("object", P);
    color c = color texture(Cmap, s, t, "blur", 0);
    color want = color(0.5 + 0.5 * sin(2 * PI * s), t, 0.5 + 0.5 * sin(12 * PI * s) * cos(8 * t));
    color d = c - want;
    color bn = color texture(Nmap, s, t, "blur", 0);
    normal n = normal(comp(bn, 0), comp(bn, 1), comp(bn, 2));
    normal m = normalize(ntransform("object", N));
    Ci = color(distance(baked, here),
               max(abs(comp(d, 0)), max(abs(comp(d, 1)), abs(comp(d, 2)))),
               normalize(n) . m);
    Oi = 1;
}
