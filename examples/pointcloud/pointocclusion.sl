/* pointocclusion: ambient occlusion read from a point cloud instead of rays: white where
   the hemisphere is open, dark where the cloud's discs cover it. */
surface
pointocclusion(string filename = ""; float maxsolidangle = 0.05; float microbufres = 10)
{
    normal Nn = normalize(N);
    float occ = 0;
    if (filename != "")
        occ = occlusion(P, Nn, 0, "pointbased", 1, "filename", filename,
                        "maxsolidangle", maxsolidangle, "microbufres", microbufres);
    Oi = Os;
    Ci = Os * Cs * (1 - occ);
}
