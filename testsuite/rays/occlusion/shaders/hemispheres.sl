/* What occlusion() and indirectdiffuse() find over the hemisphere of each point's
 * normal (see ../scene.rib): with "indirect" 0, red the share hidden and green the share
 * open, the rays meeting the "sides" of surfaces asked for; with "indirect" 1, the light
 * the hemisphere brings. */
surface hemispheres(float samples = 256, indirect = 0; string sides = "both")
{
    normal Nf = faceforward(normalize(N), I);
    if (indirect == 0) {
        float hidden = occlusion(P, Nf, samples, "hitsides", sides);
        Ci = color(hidden, 1 - hidden, 0);
    } else {
        Ci = indirectdiffuse(P, Nf, samples);
    }
    Oi = 1;
}
