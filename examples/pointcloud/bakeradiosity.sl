/* bakeradiosity: a matte surface that bakes what it sends out (its emission and the
   direct light it reflects) into a point cloud, with each micropolygon's area: the
   first pass of point-based colour bleeding (PRMan 13's and Aqsis's recipe). */
surface
bakeradiosity(string filename = ""; float Kd = 1; color Cemit = 0)
{
    normal Nn = normalize(N);
    color radiosity = Cemit + Cs * Kd * diffuse(Nn);
    if (filename != "")
        bake3d(filename, "", P, Nn, "interpolate", 1,
               "_area", area(P), "_radiosity", radiosity);
    Oi = Os;
    Ci = Os * radiosity;
}
