/* bleeding: a matte surface lit directly and by the light the other surfaces send it,
   read from the point cloud the bake pass wrote (point-based colour bleeding). */
surface
bleeding(string filename = ""; float Kd = 1; float Ki = 1; color Cemit = 0;
         float maxsolidangle = 0.05; float microbufres = 10)
{
    normal Nn = normalize(N);
    color indirect = 0;
    if (filename != "")
        indirect = indirectdiffuse(P, Nn, 0, "pointbased", 1, "filename", filename,
                                   "maxsolidangle", maxsolidangle,
                                   "microbufres", microbufres);
    Oi = Os;
    Ci = Os * (Cemit + Cs * (Kd * diffuse(Nn) + Ki * indirect));
}
