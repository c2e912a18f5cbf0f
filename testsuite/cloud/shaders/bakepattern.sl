/* bakepattern: a smooth pattern of world-space position, baked into two point clouds:
 * one of micropolygon middles ("interpolate" 1) with their areas, one of the shaded
 * points themselves (radii of their own). */
surface
bakepattern(string middles = ""; string points = "")
{
    point Pw = transform("world", P);
    color c = color(0.5 + 0.5 * sin(3 * xcomp(Pw)), 0.5 + 0.5 * cos(2 * ycomp(Pw)),
                    0.5 + 0.25 * zcomp(Pw));
    normal Nn = normalize(N);
    bake3d(middles, "", P, Nn, "interpolate", 1, "_area", area(P), "pattern", c);
    bake3d(points, "pattern", P, Nn, "pattern", c, "ignored", 1);
    Ci = c;
    Oi = 1;
}
