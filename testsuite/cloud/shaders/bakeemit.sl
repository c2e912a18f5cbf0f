/* bakeemit: bakes each micropolygon with its area and the light it gives off, Cemit. */
surface
bakeemit(string filename = ""; color Cemit = 1)
{
    normal Nn = normalize(N);
    bake3d(filename, "", P, Nn, "interpolate", 1, "_area", area(P), "_radiosity", Cemit);
    Ci = Cemit;
    Oi = 1;
}
