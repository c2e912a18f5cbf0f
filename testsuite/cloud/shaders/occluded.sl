/* occluded: the occlusion at each point, in red from the point cloud (point-based) and in
 * green from rays (64 of them, no cache), so the two can be set side by side. */
surface
occluded(string filename = ""; float microbufres = 10; float maxsolidangle = 0.05;
         float samples = 256)
{
    normal Nn = normalize(N);
    float cloud = occlusion(P, Nn, 0, "pointbased", 1, "filename", filename,
                            "microbufres", microbufres, "maxsolidangle", maxsolidangle);
    float rays = occlusion(P, Nn, samples, "maxerror", 0);
    Ci = color(cloud, rays, 0);
    Oi = 1;
}
