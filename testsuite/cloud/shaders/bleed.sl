/* bleed: the light the point cloud's discs send to each point (point-based
 * indirectdiffuse), and in alpha the share of the hemisphere they cover. */
surface
bleed(string filename = ""; float microbufres = 10; float maxsolidangle = 0.05)
{
    float covered = 0;
    Ci = indirectdiffuse(P, normalize(N), 0, "pointbased", 1, "filename", filename,
                         "microbufres", microbufres, "maxsolidangle", maxsolidangle,
                         "occlusion", covered);
    Oi = covered;
}
