/* envlight: light from all round, from an environment map (a lat-long HDR probe, its
 * light importance-sampled by the renderer) or a white sky where none is named, each
 * point's light darkened where the scene hides the sky from it (ambient occlusion). It
 * takes 3Delight's parameters ("samples", "envmap", "envspace", "Kenv", "Kocc", "maxdist",
 * "bias") and AIR's ("intensity", "lightcolor", "envname", "occlusionsamples"), as the
 * tutorial's section 4.5 uses both. It lights from along each point's normal, as a
 * diffuse surface's diffuse() takes it whole, and is not seen by specular(). Kocc mixes
 * between the open sky's mean and the sky seen: 1 is full occlusion, 0 none. */
light
envlight(float intensity = 1;
         color lightcolor = 1;
         string envmap = "";
         string envname = "";
         string envspace = "world";
         float Kenv = 1;
         float Kocc = 1;
         float samples = 64;
         float occlusionsamples = -1;
         float maxdist = 1e30;
         float bias = -1;
         output float __nonspecular = 1;)
{
    normal Ns = faceforward(normalize(N), Ps - E);
    string map = envmap != "" ? envmap : envname;
    float rays = occlusionsamples >= 0 ? occlusionsamples : samples;
    float hidden = 0;
    color seen = 0;
    if (bias >= 0) {
        hidden = occlusion(Ps, Ns, rays, "maxdist", maxdist, "bias", bias,
                           "environmentmap", map, "environmentspace", envspace,
                           "environmentcolor", seen);
    } else {
        hidden = occlusion(Ps, Ns, rays, "maxdist", maxdist,
                           "environmentmap", map, "environmentspace", envspace,
                           "environmentcolor", seen);
    }
    /* The sky's mean over the open directions, less Kocc of what is hidden. */
    color open = hidden < 1 ? seen / (1 - hidden) : 0;
    illuminate(Ps + Ns) {
        Cl = intensity * lightcolor * Kenv * open * (1 - Kocc * hidden);
    }
}
